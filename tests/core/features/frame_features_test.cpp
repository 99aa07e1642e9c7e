// Feature channels on frames of the synthetic rig (core/synth: tabletop scenes with ground truth):
// node functions evaluate where they should, the feature cache serves the same rows, and large
// frames are computed as chosen (the forest over these features: tests/core/forest/pixel_forest_test.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <filesystem>
#include <fstream>

#include "core/error/errors.h"
#include "core/evaluation/metrics.h"
#include "core/forest/sharded_training.h"
#include "core/features/feature_cache.h"
#include "core/features/frame_features.h"
#include "core/forest/model_file.h"
#include "core/forest/pixel_forest.h"
#include "core/forest/pixel_predict.h"
#include "core/geometry/fpfh.h"
#include "core/synth/generator.h"
#include "core/synth/synthetic_rig.h"
#include "tests/support/test_support.h"
#include "tests/core/features/object_mix_frames.h"
#include "tests/core/geometry/analytic_scene.h"
#include "core/geometry/point_cloud.h"
#include "core/serial/json_file.h"
#include "core/importers/import_plan.h"
#include <nlohmann/json.hpp>

namespace tof {
namespace {

using features::FeatureSpec;
using features::FrameFeatures;
using features::PixelGeometry;
using features::LargeFrameGeometry;
using test::objectMix;
using test::objectMixTruth;
using test::prepareObjectMix;
using test::quickForest;


TEST(NodeFunctions, TextureAtZeroOffsetIsTheColourWhereThePixelLands) {
  FeatureSpec spec = features::presetSpec("texture-0.1");
  const FrameFeatures ff = prepareObjectMix(spec, 0, 1)[0];
  features::NodeFunction f;
  f.kind = features::FeatureKind::Texture;
  f.fn = features::Function::Value;
  int checked = 0;
  for (int y = 10; y < ff.height(); y += 13)
    for (int x = 10; x < ff.width(); x += 13) {
      const cv::Vec2f c = ff.texturePixel.at<cv::Vec2f>(y, x);
      if (!std::isfinite(c[0]) || !std::isfinite(ff.surface.rotation.ptr<float>(y)[9 * x])) continue;
      // The colour pixel the point lands in, through OpenCV's own conversion of that pixel:
      // L in 0..100, a and b around 0.
      const cv::Mat& image = objectMix().frames[0].colour[static_cast<size_t>(spec.textureCamera)];
      const cv::Mat pixel(1, 1, CV_8UC3, cv::Scalar(image.at<cv::Vec3b>(static_cast<int>(std::lround(c[1])), static_cast<int>(std::lround(c[0])))));
      cv::Mat lab8;
      cv::cvtColor(pixel, lab8, cv::COLOR_BGR2Lab);
      const cv::Vec3b lab = lab8.at<cv::Vec3b>(0, 0);
      const float expected[3] = {lab[0] * 100.0f / 255.0f, lab[1] - 128.0f, lab[2] - 128.0f};
      for (int ch = 0; ch < 3; ++ch) {
        f.channel = static_cast<std::uint8_t>(ch);
        EXPECT_NEAR(features::evaluate(f, ff, x, y), expected[ch], 1e-4f);
      }
      ++checked;
    }
  EXPECT_GT(checked, 50);
  // A query far off the surface lands outside the colour image: NaN, never a made-up value.
  f.p[0] = 50.0f;
  EXPECT_TRUE(std::isnan(features::evaluate(f, ff, ff.width() / 2, ff.height() / 2)));
}

TEST(NodeFunctions, ShapeAtZeroOffsetIsThePixelsOwnCurvature) {
  FeatureSpec spec = features::presetSpec("depth-0.07");
  const FrameFeatures ff = prepareObjectMix(spec, 0, 1)[0];
  features::NodeFunction f;
  f.kind = features::FeatureKind::Shape;
  int checked = 0;
  for (int y = 5; y < ff.height(); y += 11)
    for (int x = 5; x < ff.width(); x += 11) {
      if (!std::isfinite(ff.surface.rotation.ptr<float>(y)[9 * x])) continue;
      EXPECT_FLOAT_EQ(features::evaluate(f, ff, x, y), ff.surface.shape.at<cv::Vec4f>(y, x)[0]);
      ++checked;
    }
  EXPECT_GT(checked, 100);
}

/// Queries of `kind` from every third pixel with a normal, four random offsets each (up to 0.4 m:
/// many land off the image or off the objects), against the definition written out plainly here
/// (the search in core is packed and vectorised): the query point (pixel + offset rotated onto
/// the surface) projected into the ToF image, its nearest cell of the grid of every `step`-th
/// pixel, and of the 3 x 3 cells around that the one whose pixel's point is nearest in 3D (the
/// first in row order on a tie); `valueAt(cx, cy, channel)` what that cell reads, NaN for none.
/// NaN off the image (more than two grid steps) or where all nine have no depth.
template <class ValueAt>
void expectNearestCellQueries(const FrameFeatures& ff, features::FeatureKind kind, int step, int channels, std::uint64_t seed,
                              ValueAt&& valueAt) {
  const int W = ff.width(), H = ff.height(), gw = (W + step - 1) / step, gh = (H + step - 1) / step;
  cv::RNG rng(seed);
  features::NodeFunction f;
  f.kind = kind;
  int checked = 0, found = 0, offImage = 0;
  for (int y = 0; y < H; y += 3)
    for (int x = 0; x < W; x += 3) {
      const PixelGeometry& g = ff.geometry[static_cast<size_t>(y * W + x)];
      if (!std::isfinite(g.R[0])) continue;
      for (int k = 0; k < 4; ++k) {
        for (float& o : f.p) o = static_cast<float>(rng.uniform(-0.4, 0.4));
        f.channel = static_cast<std::uint8_t>(rng.uniform(0, channels));
        const float* R = g.R;
        const float* o = f.p;
        const float qx = g.P[0] + R[0] * o[0] + R[1] * o[1] + R[2] * o[2];
        const float qy = g.P[1] + R[3] * o[0] + R[4] * o[1] + R[5] * o[2];
        const float qz = g.P[2] + R[6] * o[0] + R[7] * o[1] + R[8] * o[2];
        float u = NAN, v = NAN, expected = NAN;
        if (ff.tofProjector.project(qx, qy, qz, u, v) && u > -2 * step && v > -2 * step && u < W + 2 * step && v < H + 2 * step) {
          const int gx = static_cast<int>(std::floor(u / step + 0.5f)), gy = static_cast<int>(std::floor(v / step + 0.5f));
          float best = INFINITY;
          for (int cy = gy - 1; cy <= gy + 1; ++cy)
            for (int cx = gx - 1; cx <= gx + 1; ++cx) {
              if (cx < 0 || cy < 0 || cx >= gw || cy >= gh) continue;
              const cv::Vec3f p = ff.points.at<cv::Vec3f>(cy * step, cx * step);
              const float ex = p[0] - qx, ey = p[1] - qy, ez = p[2] - qz;
              const float d = ex * ex + ey * ey + ez * ez;
              if (d < best) best = d, expected = valueAt(cx, cy, f.channel);
            }
        }
        offImage += !(u > 0 && v > 0 && u < W - 1 && v < H - 1);
        const float got = features::evaluate(f, ff, x, y);
        if (std::isnan(expected)) {
          ASSERT_TRUE(std::isnan(got)) << x << "," << y << " query " << u << "," << v;
        } else {
          ASSERT_EQ(got, expected) << x << "," << y << " query " << u << "," << v;
          ++found;
        }
        ++checked;
      }
    }
  EXPECT_GT(checked, 4000);
  EXPECT_GT(found, checked / 2);
  EXPECT_GT(offImage, 100);  // the border cases were exercised
}

TEST(NodeFunctions, ShapeQueryReadsTheNearestIn3DOfTheNinePixelsAroundItsProjection) {
  // On the pixels themselves (step 1): the shape channel of the nearest pixel.
  FeatureSpec spec = features::presetSpec("depth-0.07");
  const FrameFeatures ff = prepareObjectMix(spec, 1, 2)[0];
  expectNearestCellQueries(ff, features::FeatureKind::Shape, 1, 4, 7,
                           [&](int cx, int cy, int channel) { return ff.surface.shape.at<cv::Vec4f>(cy, cx)[channel]; });
}

TEST(NodeFunctions, FpfhQueryReadsTheNearestIn3DOfTheNineGridCellsAroundItsProjection) {
  // On the FPFH grid (every subsampling-th pixel, here 3): the histogram bin of the nearest cell,
  // NaN where that cell has no histogram.
  FeatureSpec spec = features::presetSpec("depth-0.07");
  spec.subsampling = 3;
  ASSERT_TRUE(spec.uses(features::FeatureKind::Fpfh));
  const FrameFeatures ff = prepareObjectMix(spec, 2, 3)[0];
  const int step = 3, gw = (ff.width() + step - 1) / step, gh = (ff.height() + step - 1) / step;
  ASSERT_EQ(ff.fpfh.rows, gw * gh);
  expectNearestCellQueries(ff, features::FeatureKind::Fpfh, step, tof::geometry::kFpfhBins, 11, [&](int cx, int cy, int channel) {
    const float* h = ff.fpfh.ptr<float>(cy * gw + cx);
    return std::isfinite(h[0]) ? h[channel] : NAN;
  });
}

TEST(NodeFunctions, FastProjectionAgreesWithTheCameraModel) {
  // The node functions' float projection against CameraModel::project in double, for a pinhole,
  // the synthetic rig's colour camera (radial + tangential) and a rational model with strong
  // tangential terms, over a wide field of view (|x/z| up to 1).
  Distortion rational;
  rational.coeffs = {0.12, -0.31, 0.004, -0.003, 0.09, 0.05, -0.02, 0.01};
  const Intrinsics k{525.5, 523.25, 319.75, 241.5};
  const std::vector<CameraModel> cameras = {CameraModel("pinhole", 640, 480, k), synth::syntheticRig().colour[0].camera,
                                            CameraModel("rational", 640, 480, k, rational)};
  cv::RNG rng(11);
  for (const CameraModel& camera : cameras) {
    const features::FastProjector fast = features::FastProjector::of(camera);
    int projected = 0;
    for (int i = 0; i < 20000; ++i) {
      const float Z = static_cast<float>(rng.uniform(-0.2, 4.0));
      const float X = static_cast<float>(rng.uniform(-1.0, 1.0)) * std::fabs(Z), Y = static_cast<float>(rng.uniform(-0.8, 0.8)) * std::fabs(Z);
      float u = NAN, v = NAN;
      Eigen::Vector2d px;
      const bool ok = fast.project(X, Y, Z, u, v);
      ASSERT_EQ(ok, camera.project(Eigen::Vector3d(X, Y, Z), px)) << camera.name() << " " << X << "," << Y << "," << Z;
      if (!ok) continue;
      ++projected;
      // Float against double: a few float ulps of the pixel coordinate (up to ~10^3 px).
      ASSERT_NEAR(u, px.x(), 2e-3 * std::max(1.0, std::fabs(px.x()) / 100)) << camera.name();
      ASSERT_NEAR(v, px.y(), 2e-3 * std::max(1.0, std::fabs(px.y()) / 100)) << camera.name();
    }
    EXPECT_GT(projected, 18000) << camera.name();
  }
  const features::FastProjector fast = features::FastProjector::of(cameras[2]);
  float u = 0, v = 0;
  EXPECT_FALSE(fast.project(0.1f, 0.1f, NAN, u, v));
  EXPECT_FALSE(fast.project(0.1f, 0.1f, 0.0f, u, v));
}

TEST(FeatureCache, ServesTheSameRowsAndComputesOnlyNewPixels) {
  FeatureSpec spec = features::presetSpec("texture-depth-0.1");
  spec.poolSize = 40;
  const auto frames = prepareObjectMix(spec, 0, 2);
  const auto labels = objectMixTruth(0, 2);
  features::PixelSet some = features::gridPixels(frames, 2, &labels), fewer;
  for (size_t i = 0; i < some.size(); i += 3) fewer.add(some.frame[i], some.x[i], some.y[i]);
  features::FeatureCache cache(spec);
  const cv::Mat first = cache.rows(frames, fewer);
  EXPECT_EQ(cache.cachedPixels(), fewer.size());
  const cv::Mat direct = features::featureMatrix(cache.pool(), frames, some);
  const cv::Mat all = cache.rows(frames, some);  // two thirds new
  EXPECT_EQ(cache.cachedPixels(), some.size());
  // Byte for byte what a fresh evaluation gives (NaN included).
  ASSERT_EQ(all.size(), direct.size());
  EXPECT_EQ(std::memcmp(all.data, direct.data, all.total() * sizeof(float)), 0);
  // The first request (every pixel new) is answered with the evaluated rows themselves; the
  // store keeps its own copy, so what the caller does to them changes nothing later.
  const cv::Mat directFewer = features::featureMatrix(cache.pool(), frames, fewer);
  ASSERT_EQ(first.size(), directFewer.size());
  EXPECT_EQ(std::memcmp(first.data, directFewer.data, first.total() * sizeof(float)), 0);
  cv::Mat(first).setTo(0);
  const cv::Mat fewerAgain = cache.rows(frames, fewer);
  EXPECT_EQ(std::memcmp(fewerAgain.data, directFewer.data, fewerAgain.total() * sizeof(float)), 0);
  // A dropped frame is recomputed on demand, to the same values.
  cache.dropFrame(1);
  EXPECT_LT(cache.cachedPixels(), some.size());
  const cv::Mat again = cache.rows(frames, some);
  EXPECT_EQ(std::memcmp(again.data, direct.data, again.total() * sizeof(float)), 0);
  // Training through the cache gives the model training without it gives.
  forest::ForestSettings fs = quickForest();
  fs.trees = 2;
  fs.maxDepth = 5;
  fs.candidateFeatures = 20;
  const auto viaCache = forest::trainPixelModel(frames, labels, synth::tabletopClasses(), spec, preprocess::PreprocessSettings{}, fs, {}, &cache);
  const auto plain = forest::trainPixelModel(frames, labels, synth::tabletopClasses(), spec, preprocess::PreprocessSettings{}, fs);
  EXPECT_EQ(viaCache.functions, plain.functions);
  EXPECT_EQ(viaCache.provenance.dataDigest, plain.provenance.dataDigest);
  // Per frame, then over the frames (what processes holding different frames compute together).
  EXPECT_EQ(plain.provenance.dataDigest.rfind(forest::kFrameDataDigestPrefix, 0), 0u) << plain.provenance.dataDigest;
  EXPECT_EQ(plain.provenance.dataDigest.size(), std::string(forest::kFrameDataDigestPrefix).size() + 16u);
  // One pixel relabelled (to another class of the frame): another digest.
  std::vector<cv::Mat> relabelled = labels;
  relabelled[0] = labels[0].clone();
  cv::Mat& l = relabelled[0];
  double lo = 0, hi = 0;
  cv::minMaxLoc(l, &lo, &hi, nullptr, nullptr, l > 0);
  ASSERT_LT(lo, hi);
  for (int i = 0; i < static_cast<int>(l.total()); ++i)
    if (l.at<std::uint16_t>(i) == lo) {
      l.at<std::uint16_t>(i) = static_cast<std::uint16_t>(hi);
      break;
    }
  EXPECT_NE(forest::trainPixelModel(frames, relabelled, synth::tabletopClasses(), spec, preprocess::PreprocessSettings{}, fs).provenance.dataDigest,
            plain.provenance.dataDigest);
  FeatureSpec other = spec;
  other.seed = 99;
  EXPECT_THROW(forest::trainPixelModel(frames, labels, synth::tabletopClasses(), other, preprocess::PreprocessSettings{}, fs, {}, &cache),
               InvalidArgumentError);
}

// ---- Large frames (issue 19): the evaluation chosen by resolution ----

bool sameMat(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  for (int y = 0; y < a.rows; ++y)
    if (std::memcmp(a.ptr(y), b.ptr(y), a.cols * a.elemSize()) != 0) return false;
  return true;
}

cv::Mat allPixelFeatures(const FeatureSpec& spec, const std::vector<FrameFeatures>& frames) {
  return features::featureMatrix(features::drawPool(spec), frames, features::gridPixels(frames, spec.subsampling));
}

TEST(LargeFrames, SmallFramesAreComputedAsBeforeBitForBit) {
  // 176x144 (the SR4000's grid) is under the default threshold: the default spec's features are
  // those of a spec without the large-frame choice, byte for byte.
  FeatureSpec spec = features::presetSpec("texture-depth-0.1");
  spec.poolSize = 300;
  spec.largeFrames.abovePixels = 50000;
  FeatureSpec old = spec;
  old.largeFrames.abovePixels = 0;
  const auto a = prepareObjectMix(spec, 0, 1), b = prepareObjectMix(old, 0, 1);
  EXPECT_FALSE(a[0].largeFrame);
  EXPECT_EQ(a[0].queryStep, 1);
  EXPECT_EQ(a[0].fpfhStep, spec.subsampling);
  EXPECT_TRUE(sameMat(allPixelFeatures(spec, a), allPixelFeatures(old, b)));
}

/// The analytic tabletop (tests/core/geometry/analytic_scene.h) at width x height, prepared.
FrameFeatures analyticFeatures(const FeatureSpec& spec, int width, int height, unsigned seed = 7) {
  const CameraModel cam = test::analyticCamera(width, height);
  return features::prepareFrame(test::analyticFrame(cam, seed), test::analyticRig(cam), spec, preprocess::PreprocessSettings{});
}

TEST(LargeFrames, WithoutTheChoiceALargeFrameIsComputedTheOldWay) {
  // abovePixels = 0 (what a model file without the field reads as): the exact sphere at every
  // pixel, FPFH on the subsampling grid, shape queries on the full-resolution cloud; exactly the
  // calls the code made before the choice existed.
  FeatureSpec old = features::presetSpec("texture-depth-0.1");
  old.largeFrames.abovePixels = 0;
  const FrameFeatures ff = analyticFeatures(old, 320, 240);  // 76,800 pixels: large
  EXPECT_FALSE(ff.largeFrame);
  EXPECT_EQ(ff.queryStep, 1);
  EXPECT_EQ(ff.fpfhStep, old.subsampling);
  const geometry::SurfaceGeometry g = geometry::computeSurface(ff.points, ff.tof, old.surface);
  EXPECT_TRUE(sameMat(g.normals, ff.surface.normals) && sameMat(g.shape, ff.surface.shape) && sameMat(g.rotation, ff.surface.rotation));
  EXPECT_TRUE(sameMat(geometry::computeFpfh(ff.points, g.normals, ff.tof, old.fpfhRadius, old.subsampling), ff.fpfh));
  EXPECT_EQ(ff.queryCloud.size(), static_cast<size_t>((320 + 2 * features::kQueryPad) * (240 + 2 * features::kQueryPad)));
}

TEST(LargeFrames, ShapeQueriesReadTheNearestPointOfTheClassifiedGrid) {
  FeatureSpec spec = features::presetSpec("depth-0.07");
  spec.largeFrames.abovePixels = 50000;
  const FrameFeatures ff = analyticFeatures(spec, 640, 480);
  ASSERT_TRUE(ff.largeFrame);
  ASSERT_EQ(ff.queryStep, 2);
  const int step = 2;
  expectNearestCellQueries(ff, features::FeatureKind::Shape, step, 4, 5,
                           [&](int cx, int cy, int channel) { return ff.surface.shape.at<cv::Vec4f>(cy * step, cx * step)[channel]; });
  // FPFH rows on the classified grid too (their neighbours from a lattice), read as on any grid.
  const int k = ff.fpfhStep, gw = (ff.width() + k - 1) / k;
  ASSERT_EQ(k, step);
  expectNearestCellQueries(ff, features::FeatureKind::Fpfh, k, tof::geometry::kFpfhBins, 9, [&](int cx, int cy, int channel) {
    const float* h = ff.fpfh.ptr<float>(cy * gw + cx);
    return std::isfinite(h[0]) ? h[channel] : NAN;
  });
}

TEST(LargeFrames, ModelFilesKeepTheChoiceAndOldFilesReadWithoutIt) {
  test::TempDir dir;
  FeatureSpec spec = features::presetSpec("texture-depth-0.1");
  spec.poolSize = 120;
  spec.largeFrames.abovePixels = 50000;
  spec.largeFrames.surfaceSpacing = 0.012;  // not the default, so that the file must carry it
  spec.largeFrames.fpfhSpacing = 0.02, spec.largeFrames.fpfhSpfhSites = true;
  const std::vector<FrameFeatures> frames = {analyticFeatures(spec, 320, 240, 1), analyticFeatures(spec, 320, 240, 2)};
  const CameraModel cam = test::analyticCamera(320, 240);
  ASSERT_TRUE(frames[0].largeFrame);
  const std::vector<cv::Mat> labels = {test::analyticFrame(cam, 1).groundTruth, test::analyticFrame(cam, 2).groundTruth};
  labels::ClassTable classes;
  classes.add("table", labels::Rgb{200, 200, 200});
  classes.add("ball", labels::Rgb{200, 0, 0});
  classes.add("box", labels::Rgb{0, 0, 200});
  forest::ForestSettings fs = quickForest();
  fs.trees = 2;
  fs.maxDepth = 6;
  const forest::PixelModel model = forest::trainPixelModel(frames, labels, classes, spec, preprocess::PreprocessSettings{}, fs);
  const std::string path = dir.str("new.tofforest");
  forest::writePixelModel(model, path);
  const forest::PixelModel back = forest::readPixelModel(path);
  EXPECT_TRUE(back.spec.largeFrames == spec.largeFrames);
  // A file of 2026-12-16 to 2026-12-22: largeFrames without fpfhSpfhSites (its fpfh part was the
  // lattice as search surface) reads as that, not as today's default.
  {
    nlohmann::json week = nlohmann::json::parse(test::fileBytes(path));
    week["content"]["features"]["largeFrames"].erase("fpfhSpfhSites");
    week["digest"] = serial::contentDigest(week["content"]);
    const std::string weekPath = dir.str("week.tofforest");
    std::ofstream(weekPath) << week.dump();
    const forest::PixelModel w = forest::readPixelModel(weekPath);
    EXPECT_FALSE(w.spec.largeFrames.fpfhSpfhSites);
    EXPECT_DOUBLE_EQ(w.spec.largeFrames.fpfhSpacing, 0.02);
  }
  // The walk: a new model walks a large frame coarse to fine; a file of 2026-12-23 (largeFrames
  // without coarseToFine) every grid pixel, as it did.
  ASSERT_TRUE(back.spec.largeFrames.coarseToFine);
  {
    const FrameFeatures large = analyticFeatures(spec, 320, 240, 3);
    int walksFull = 0, walksCoarse = 0;
    const auto full = forest::predictFrame(back, large, {}, &walksFull);
    const auto coarse = forest::predictFrame(back, large, {true}, &walksCoarse);
    ASSERT_LT(walksCoarse, walksFull);
    EXPECT_TRUE(sameMat(forest::predictFrame(back, large).posterior, coarse.posterior));
    nlohmann::json before = nlohmann::json::parse(test::fileBytes(path));
    before["content"]["features"]["largeFrames"].erase("coarseToFine");
    before["digest"] = serial::contentDigest(before["content"]);
    const std::string beforePath = dir.str("before-coarse.tofforest");
    std::ofstream(beforePath) << before.dump();
    const forest::PixelModel b = forest::readPixelModel(beforePath);
    EXPECT_FALSE(b.spec.largeFrames.coarseToFine);
    EXPECT_TRUE(sameMat(forest::predictFrame(b, large).posterior, full.posterior));
    // A small frame (176x144, under abovePixels) is walked at every grid pixel by either model.
    const FrameFeatures sr = analyticFeatures(spec, 176, 144, 3);
    ASSERT_FALSE(sr.largeFrame);
    EXPECT_TRUE(sameMat(forest::predictFrame(back, sr).posterior, forest::predictFrame(back, sr, {}).posterior));
  }
  // The same file as an old one: no largeFrames field (and the digest of that content).
  nlohmann::json doc = nlohmann::json::parse(test::fileBytes(path));
  ASSERT_TRUE(doc["content"]["features"].contains("largeFrames"));
  doc["content"]["features"].erase("largeFrames");
  doc["digest"] = serial::contentDigest(doc["content"]);
  const std::string oldPath = dir.str("old.tofforest");
  std::ofstream(oldPath) << doc.dump();
  const forest::PixelModel old = forest::readPixelModel(oldPath);
  EXPECT_EQ(old.spec.largeFrames.abovePixels, 0);
  // It predicts a large frame as the old code did: its frames prepared the old way.
  const FrameFeatures ff = features::prepareFrame(test::analyticFrame(cam, 3), test::analyticRig(cam), old.spec, old.preprocess);
  EXPECT_FALSE(ff.largeFrame);
  FeatureSpec exact = spec;
  exact.largeFrames.abovePixels = 0;
  const FrameFeatures ref = analyticFeatures(exact, 320, 240, 3);
  const auto a = forest::predictFrame(old, ff), b = forest::predictFrame(old, ref);
  EXPECT_TRUE(sameMat(a.posterior, b.posterior));
}

TEST(LargeFrames, UsersNameTheChoiceByItsPartsAndBadPartsAreRefusedByName) {
  EXPECT_EQ(features::largeFramesFromParts("off").abovePixels, 0);
  const LargeFrameGeometry on = features::largeFramesFromParts("on");
  EXPECT_EQ(on.abovePixels, features::kLargeFrameAbovePixels);
  EXPECT_TRUE(on == LargeFrameGeometry{});  // new specs have the choice on
  EXPECT_TRUE(on.surfaceSpacing > 0 && on.fpfhSpacing > 0 && on.fpfhSpfhSites && on.depthOnGrid && on.coarseToFine);
  EXPECT_EQ(features::largeFrameParts(on), "surface=0.01,fpfh-sites=0.01,grid,coarse");
  EXPECT_TRUE(features::largeFramesFromParts("coarse").coarseToFine);
  EXPECT_EQ(features::largeFrameParts(features::largeFramesFromParts("grid,coarse")), "grid,coarse");
  EXPECT_DOUBLE_EQ(features::largeFramesFromParts("fpfh").fpfhSpacing, features::kFpfhLatticeSpacing);
  const LargeFrameGeometry some = features::largeFramesFromParts("surface=0.02,grid");
  EXPECT_DOUBLE_EQ(some.surfaceSpacing, 0.02);
  EXPECT_EQ(some.fpfhSpacing, 0);  // not named: FPFH as on small frames
  EXPECT_TRUE(some.depthOnGrid);
  EXPECT_EQ(features::largeFrameParts(some), "surface=0.02,grid");
  EXPECT_EQ(features::largeFrameParts(features::largeFramesFromParts(features::largeFrameParts(on))), features::largeFrameParts(on));
  const LargeFrameGeometry sites = features::largeFramesFromParts("surface,grid,fpfh-sites=0.015");
  EXPECT_TRUE(sites.fpfhSpfhSites);
  EXPECT_DOUBLE_EQ(sites.fpfhSpacing, 0.015);
  EXPECT_FALSE(features::largeFramesFromParts("fpfh").fpfhSpfhSites);
  EXPECT_FALSE(sites.coarseToFine);  // not named: every grid pixel walked
  EXPECT_EQ(features::largeFrameParts(sites), "surface=0.01,fpfh-sites=0.015,grid");
  EXPECT_FALSE(sites == features::largeFramesFromParts("surface,grid,fpfh=0.015"));
  for (const char* bad : {"", "surface=", "surface=abc", "surface=2", "fpfh=-1", "fpfh-sites=0", "grid=1", "coarse=2", "normals", "surface,,grid"}) {
    try {
      features::largeFramesFromParts(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InvalidArgumentError& e) {
      EXPECT_NE(std::string(e.what()).find("large-frame"), std::string::npos) << e.what();
    }
  }
}

/// FNV-1a 64 of the matrix's bytes, row by row (the float32 values as numpy stores them).
std::uint64_t fnv1a(const cv::Mat& m) {
  std::uint64_t h = 1469598103934665603ull;
  for (int y = 0; y < m.rows; ++y) {
    const auto* p = m.ptr<unsigned char>(y);
    for (size_t i = 0; i < m.cols * m.elemSize(); ++i) h = (h ^ p[i]) * 1099511628211ull;
  }
  return h;
}

TEST(LargeFrames, AnOldModelsFeaturesOfARealKinectFrameAreThoseOfTheCodeBeforeTheChoice) {
  // The feature matrix of the UW RGB-D frame apple_1_1_1 (640x480) for a spec as an old model file
  // reads it (no largeFrames: abovePixels 0), all grid pixels, pool 60 of texture-depth-0.1:
  // its FNV-1a digest written by the code before the choice (tofcli features of commit 5dacef5 on
  // the imported frame, features.npy's data).
  std::string folder;
  TOF_REQUIRE_SHARED_DATA("washington_rgbd_samples/rgbd-uncropped-dataset/apple/apple_1", folder);
  importers::ImportOptions o;
  o.format = "washington";
  const importers::ImportPlan plan = importers::planImport(folder, o);
  FeatureSpec old = features::presetSpec("texture-depth-0.1");
  old.poolSize = 60;
  old.largeFrames.abovePixels = 0;
  const std::vector<FrameFeatures> frames = {features::prepareFrame(importers::loadImportedFrame(plan, 0), plan.info.rig, old, preprocess::PreprocessSettings{})};
  const cv::Mat m = allPixelFeatures(old, frames);
  EXPECT_EQ(m.rows, 60372);
  EXPECT_EQ(fnv1a(m), 18120278749865517047ull);
}

}  // namespace
}  // namespace tof
