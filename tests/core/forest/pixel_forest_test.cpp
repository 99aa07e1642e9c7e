// The per-pixel forest end to end on frames of the synthetic rig (core/synth: tabletop scenes
// with ground truth): a forest trained on some frames segments held-out ones, predicting frame
// by frame equals the forest on the feature matrix, the model file round-trips bit for bit and
// rejects damage, and bad training input is refused before any work.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <opencv2/core.hpp>

#include "core/error/errors.h"
#include "core/evaluation/metrics.h"
#include "core/features/frame_features.h"
#include "core/forest/model_file.h"
#include "core/forest/pixel_forest.h"
#include "core/synth/generator.h"
#include "core/synth/objects.h"
#include "tests/core/features/object_mix_frames.h"
#include "tests/support/test_support.h"

namespace tof {
namespace {

using features::FeatureSpec;
using features::FrameFeatures;
using test::objectMix;
using test::objectMixTruth;
using test::prepareObjectMix;
using test::quickForest;

TEST(PixelForest, SegmentsHeldOutTabletopFramesWithTextureAndDepth) {
  FeatureSpec spec = features::presetSpec("texture-depth-0.1");
  spec.poolSize = 600;
  const auto train = prepareObjectMix(spec, 0, 7), test = prepareObjectMix(spec, 7, 10);
  const auto labels = objectMixTruth(0, 7), testLabels = objectMixTruth(7, 10);
  const forest::PixelModel model =
      forest::trainPixelModel(train, labels, objectMix().rig.colour.empty() ? labels::ClassTable{} : synth::tabletopClasses(), spec,
                              preprocess::PreprocessSettings{}, quickForest());
  EXPECT_GE(model.classCount(), 4);
  EXPECT_LE(static_cast<int>(model.functions.size()), spec.poolSize);

  evaluation::ConfusionMatrix trainCm(model.classes), testCm(model.classes);
  for (size_t i = 0; i < train.size(); ++i) trainCm.add(labels[i], forest::predictFrame(model, train[i]).label);
  for (size_t i = 0; i < test.size(); ++i) testCm.add(testLabels[i], forest::predictFrame(model, test[i]).label);
  const auto trainM = evaluation::computeMetrics(trainCm), testM = evaluation::computeMetrics(testCm);
  std::printf("%s\ntrain: global %.3f avg %.3f | held out: global %.3f avg %.3f, w/o bg %.3f %.3f\n",
              evaluation::formatMetrics(testCm, testM).c_str(), trainM.globalAccuracy, trainM.averageAccuracy,
              testM.globalAccuracy, testM.averageAccuracy, testM.globalAccuracyNoBackground,
              testM.averageAccuracyNoBackground);
  // The labelled pixels are mostly learnt, and unseen frames are segmented far above chance:
  // background (room and table) is about 96 % of the pixels, so "all background" would score
  // 0.96 with and 0 without it; guessing among the object classes ~1/6. Measured: 0.987, 0.72.
  EXPECT_GT(trainM.globalAccuracy, 0.99);
  EXPECT_GT(testM.globalAccuracy, 0.975);
  EXPECT_GT(testM.globalAccuracyNoBackground, 0.55);
}

TEST(PixelForest, FramePredictionEqualsTheForestOnTheFeatureMatrix) {
  // predictFrame walks the trees evaluating node functions on demand (each once per pixel);
  // the tabular route computes every function at every grid pixel first. Same posteriors.
  FeatureSpec spec = features::presetSpec("texture-depth-0.1");
  spec.poolSize = 300;
  const auto frames = prepareObjectMix(spec, 2, 5);
  const std::vector<FrameFeatures> train(frames.begin(), frames.begin() + 2), held(frames.begin() + 2, frames.end());
  forest::ForestSettings fs = quickForest();
  fs.maxDepth = 10;
  const auto model = forest::trainPixelModel(train, objectMixTruth(2, 4), synth::tabletopClasses(), spec, preprocess::PreprocessSettings{}, fs);
  const features::PixelSet pixels = features::gridPixels(held, spec.subsampling);
  const cv::Mat expected = model.forest.predict(features::featureMatrix(model.functions, held, pixels));
  const auto p = forest::predictFrame(model, held[0]);
  ASSERT_EQ(static_cast<size_t>(p.classified), pixels.size());
  const int C = model.classCount();
  for (size_t i = 0; i < pixels.size(); ++i) {
    const float* got = p.posterior.ptr<float>(pixels.y[i]) + C * pixels.x[i];
    for (int c = 0; c < C; ++c)
      ASSERT_NEAR(got[c], expected.at<float>(static_cast<int>(i), c), 1e-6f) << pixels.x[i] << "," << pixels.y[i] << " class " << c;
  }
}

TEST(PixelForest, PredictionPreparesOnlyWhatTheTreesReadWithTheSamePosteriors) {
  // A model of a preset with FPFH whose trees read no FPFH (trained without it, the spec then
  // naming it as the preset does): predictionSpec drops the group, the frame is prepared without
  // FPFH, and the posteriors are those of the frame prepared with the whole spec, bit for bit.
  FeatureSpec withFpfh = features::presetSpec("texture-depth-0.1");
  withFpfh.poolSize = 300;
  ASSERT_TRUE(withFpfh.uses(features::FeatureKind::Fpfh));
  FeatureSpec without = withFpfh;
  without.groups.erase(std::remove_if(without.groups.begin(), without.groups.end(),
                                      [](const features::FeatureGroup& g) { return g.kind == features::FeatureKind::Fpfh; }),
                       without.groups.end());
  const auto train = prepareObjectMix(without, 2, 4);
  forest::PixelModel model = forest::trainPixelModel(train, objectMixTruth(2, 4), synth::tabletopClasses(), without, preprocess::PreprocessSettings{}, quickForest());
  model.spec = withFpfh;
  const FeatureSpec read = forest::predictionSpec(model);
  EXPECT_FALSE(read.uses(features::FeatureKind::Fpfh));
  EXPECT_TRUE(read.uses(features::FeatureKind::Texture));
  const FrameFeatures lean = prepareObjectMix(read, 5, 6)[0], whole = prepareObjectMix(withFpfh, 5, 6)[0];
  EXPECT_TRUE(lean.fpfh.empty());
  EXPECT_FALSE(whole.fpfh.empty());
  const auto a = forest::predictFrame(model, lean), b = forest::predictFrame(model, whole);
  EXPECT_EQ(a.classified, b.classified);
  EXPECT_EQ(cv::norm(a.posterior, b.posterior, cv::NORM_INF), 0.0);
  // A model whose trees read every kind of its spec keeps it whole.
  forest::PixelModel all = model;
  all.spec = without;
  EXPECT_EQ(forest::predictionSpec(all).groups.size(), read.groups.size());
}

TEST(PixelForest, ModelFileRoundTripsAndRejectsDamage) {
  test::TempDir dir;
  FeatureSpec spec = features::presetSpec("texture-depth-0.025");
  spec.poolSize = 200;
  const auto frames = prepareObjectMix(spec, 0, 2);
  forest::ForestSettings fs = quickForest();
  fs.trees = 2;
  fs.maxDepth = 6;
  forest::PixelModel model = forest::trainPixelModel(frames, objectMixTruth(0, 2), synth::tabletopClasses(), spec, preprocess::PreprocessSettings{}, fs);
  model.provenance.sources = {"synthetic object-mix seed 3, frames 0-1"};
  const std::string path = dir.str("model.tofforest");
  forest::writePixelModel(model, path);
  const forest::PixelModel back = forest::readPixelModel(path);
  EXPECT_EQ(back.classes, model.classes);
  EXPECT_EQ(back.functions, model.functions);
  EXPECT_EQ(back.provenance.dataDigest, model.provenance.dataDigest);
  EXPECT_EQ(back.provenance.sources, model.provenance.sources);
  const auto a = forest::predictFrame(model, frames[1]), b = forest::predictFrame(back, frames[1]);
  EXPECT_EQ(cv::norm(a.posterior, b.posterior, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::countNonZero(a.label != b.label), 0);
  // Every pixel is written: classified (a pixel with depth whose grid pixel, the top left of its
  // cell, has depth too): a class of the table, a posterior summing to one and a finite entropy;
  // otherwise label 0, zero posterior and NaN entropy.
  const auto depthAt = [&](int x, int y) { return std::isfinite(frames[1].points.at<cv::Vec3f>(y, x)[2]); };
  const int step = spec.subsampling;
  int classifiedPixels = 0, grid = 0;
  for (int y = 0; y < a.label.rows; ++y)
    for (int x = 0; x < a.label.cols; ++x) {
      const bool classified = depthAt(x, y) && depthAt(x - x % step, y - y % step);
      const float* p = a.posterior.ptr<float>(y) + a.posterior.channels() * x;
      float sum = 0;
      for (int c = 0; c < a.posterior.channels(); ++c) sum += p[c];
      classifiedPixels += classified;
      grid += classified && x % step == 0 && y % step == 0;
      if (!classified) {
        ASSERT_EQ(a.label.at<std::uint16_t>(y, x), 0) << x << "," << y;
        ASSERT_EQ(sum, 0.0f) << x << "," << y;
        ASSERT_TRUE(std::isnan(a.entropy.at<float>(y, x))) << x << "," << y;
      } else {
        ASSERT_TRUE(model.classes.find(a.label.at<std::uint16_t>(y, x)) != nullptr) << x << "," << y;
        ASSERT_NEAR(sum, 1.0f, 1e-4f) << x << "," << y;
        ASSERT_GE(a.entropy.at<float>(y, x), 0.0f) << x << "," << y;
      }
    }
  EXPECT_GT(classifiedPixels, a.label.total() / 4);
  EXPECT_EQ(a.classified, grid);

  // Truncated: does not parse. Edited: the digest no longer matches.
  const std::string bytes = test::fileBytes(path);
  std::ofstream(dir.str("truncated.tofforest"), std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  EXPECT_THROW(forest::readPixelModel(dir.str("truncated.tofforest")), BadInputError);
  std::string edited = bytes;
  const size_t at = edited.find("\"threshold\": [");
  ASSERT_NE(at, std::string::npos);
  const size_t digit = edited.find_first_of("123456789", at + 14);
  edited[digit] = edited[digit] == '9' ? '8' : static_cast<char>(edited[digit] + 1);
  std::ofstream(dir.str("edited.tofforest"), std::ios::binary) << edited;
  try {
    forest::readPixelModel(dir.str("edited.tofforest"));
    FAIL() << "an edited model was accepted";
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find("digest"), std::string::npos) << e.what();
  }
  EXPECT_THROW(forest::readPixelModel(dir.str("missing.tofforest")), FileNotFoundError);
}

TEST(PixelForest, SameSeedSameModelAndCancelledTrainingThrows) {
  FeatureSpec spec = features::presetSpec("depth-0.07");
  spec.poolSize = 100;
  const auto frames = prepareObjectMix(spec, 0, 2);
  forest::ForestSettings fs = quickForest();
  fs.trees = 3;
  fs.maxDepth = 6;
  const auto a = forest::trainPixelModel(frames, objectMixTruth(0, 2), synth::tabletopClasses(), spec, preprocess::PreprocessSettings{}, fs);
  const auto b = forest::trainPixelModel(frames, objectMixTruth(0, 2), synth::tabletopClasses(), spec, preprocess::PreprocessSettings{}, fs);
  EXPECT_EQ(a.functions, b.functions);
  EXPECT_EQ(cv::norm(forest::predictFrame(a, frames[0]).posterior, forest::predictFrame(b, frames[0]).posterior, cv::NORM_INF), 0.0);
  CancelToken cancel;
  cancel.cancel();
  EXPECT_THROW(forest::trainPixelModel(frames, objectMixTruth(0, 2), synth::tabletopClasses(), spec, preprocess::PreprocessSettings{}, fs,
                                       JobControl{{}, &cancel}),
               CancelledError);
}

TEST(PixelForest, RefusesBadTrainingInputBeforeAnyWork) {
  FeatureSpec spec = features::presetSpec("depth-0.07");
  spec.poolSize = 50;
  const auto frames = prepareObjectMix(spec, 0, 1);
  const labels::ClassTable classes = synth::tabletopClasses();
  auto expectMessage = [&](const std::vector<cv::Mat>& labels, const forest::ForestSettings& fs, const std::string& part) {
    try {
      forest::trainPixelModel(frames, labels, classes, spec, preprocess::PreprocessSettings{}, fs);
      FAIL() << "accepted; expected: " << part;
    } catch (const InvalidArgumentError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  expectMessage({cv::Mat(10, 10, CV_16UC1, cv::Scalar(1))}, quickForest(), "does not match");
  expectMessage({cv::Mat(frames[0].height(), frames[0].width(), CV_16UC1, cv::Scalar(1))}, quickForest(), "at least two classes");
  expectMessage({cv::Mat(frames[0].height(), frames[0].width(), CV_16UC1, cv::Scalar(77))}, quickForest(), "not in the class table");
  forest::ForestSettings bad = quickForest();
  bad.maxDepth = 0;
  expectMessage(objectMixTruth(0, 1), bad, "depth");
  bad = quickForest();
  bad.sampleFraction = 1.5;
  expectMessage(objectMixTruth(0, 1), bad, "fraction");
  spec.surface.radius = 0;
  expectMessage(objectMixTruth(0, 1), quickForest(), "radius");
  // A radius too small to reach any neighbour is refused while the frame is prepared.
  FeatureSpec tiny = features::presetSpec("depth-0.07");
  tiny.surface.radius = 0.001;
  try {
    features::prepareFrame(objectMix().frames[0], objectMix().rig, tiny, preprocess::PreprocessSettings{});
    FAIL() << "a 1 mm surface radius was accepted";
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("neighbours"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tof
