// The synthetic rig checked against its own camera model and against OpenCV: depths of known
// planes, label masks of known shapes, where the colour cameras see things, and the ToF
// effects the generator promises.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

#include "core/synth/generator.h"
#include "core/synth/renderer.h"
#include "core/synth/synthetic_rig.h"

namespace tof::synth {
namespace {

using Eigen::Vector3d;

constexpr std::uint16_t kWallClass = 1, kShapeClass = 9;

Material flat(Vector3d rgb, double nir) {
  Material m;
  m.rgbA = m.rgbB = rgb;
  m.nirA = m.nirB = nir;
  return m;
}

/// An object of one part: `shape` placed at `pose` with `size`.
Object singlePart(std::uint16_t classId, Shape shape, const Eigen::Isometry3d& pose, const Vector3d& size, Material m) {
  Part p;
  p.shape = shape;
  p.worldFromLocal = pose;
  p.size = size;
  p.material = m;
  Object o;
  o.classId = classId;
  o.parts.push_back(p);
  finaliseBounds(o);
  return o;
}

/// A plane through `point` with normal `normal`, in a scene whose world frame is the ToF frame.
Object plane(const Vector3d& point, const Vector3d& normal, Material m) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::Quaterniond::FromTwoVectors(Vector3d::UnitZ(), normal).toRotationMatrix();
  pose.translation() = point;
  return singlePart(kWallClass, Shape::Plane, pose, Vector3d::Zero(), m);
}

Object sphere(const Vector3d& centre, double radius, Material m) {
  return singlePart(kShapeClass, Shape::Ellipsoid, Eigen::Isometry3d(Eigen::Translation3d(centre)),
                    Vector3d::Constant(radius), m);
}

Object box(const Vector3d& centre, const Vector3d& half, Material m) {
  return singlePart(kShapeClass, Shape::Box, Eigen::Isometry3d(Eigen::Translation3d(centre)), half, m);
}

ToFSimulation exact(int supersampling = 1) {
  ToFSimulation s;
  s.noise = false;
  s.supersampling = supersampling;
  return s;
}

cv::Mat K(const CameraModel& c) {
  const auto& k = c.intrinsics();
  return (cv::Mat_<double>(3, 3) << k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
}
cv::Mat D(const CameraModel& c) { return cv::Mat(1, 8, CV_64F, const_cast<double*>(c.distortion().coeffs.data())).clone(); }

/// Pixel rays computed by OpenCV (independent of our camera model), z = 1.
std::vector<Vector3d> openCvRays(const CameraModel& c) {
  std::vector<cv::Point2d> pix, norm;
  for (int y = 0; y < c.height(); ++y)
    for (int x = 0; x < c.width(); ++x) pix.emplace_back(x, y);
  cv::undistortPoints(pix, norm, K(c), D(c), cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-14));
  std::vector<Vector3d> rays;
  for (const auto& n : norm) rays.emplace_back(n.x, n.y, 1.0);
  return rays;
}

TEST(SynthToF, FrontoParallelPlaneGivesItsDistanceEverywhere) {
  Scene scene;
  scene.objects.push_back(plane({0, 0, 1.5}, {0, 0, -1}, flat({0.5, 0.5, 0.5}, 0.8)));
  for (int ss : {1, 3}) {
    const Renderer r(syntheticRig(), exact(ss));
    const ToFImages img = r.renderToF(scene, 1);
    double worst = 0;
    for (int y = 0; y < img.depth.rows; ++y)
      for (int x = 0; x < img.depth.cols; ++x) {
        const float d = img.depth.at<float>(y, x);
        ASSERT_TRUE(std::isfinite(d)) << "pixel " << x << "," << y;
        worst = std::max(worst, std::abs(d - 1.5));
      }
    // Sub-rays of one pixel see slightly different ranges; their phasor mean stays within 0.1 mm.
    EXPECT_LT(worst, ss == 1 ? 1e-5 : 1e-4) << "supersampling " << ss;
  }
}

TEST(SynthToF, TiltedPlaneMatchesTheRayIntersectionOfOpenCVsRays) {
  const Vector3d p0(0.1, -0.05, 1.2);
  const Vector3d n = (Eigen::AngleAxisd(0.5, Vector3d::UnitY()) * Eigen::AngleAxisd(-0.3, Vector3d::UnitX()) *
                      Vector3d(0, 0, -1)).normalized();
  Scene scene;
  scene.objects.push_back(plane(p0, n, flat({0.5, 0.5, 0.5}, 0.9)));
  const Rig rig = syntheticRig();
  const Renderer r(rig, exact(1));
  const ToFImages img = r.renderToF(scene, 1);
  const auto rays = openCvRays(rig.tof);
  double worst = 0;
  int valid = 0;
  for (int y = 0; y < img.depth.rows; ++y)
    for (int x = 0; x < img.depth.cols; ++x) {
      const Vector3d& ray = rays[static_cast<size_t>(y) * img.depth.cols + x];
      const double z = n.dot(p0) / n.dot(ray);
      const float d = img.depth.at<float>(y, x);
      if (!std::isfinite(d)) continue;
      ++valid;
      worst = std::max(worst, std::abs(d - z));
    }
  EXPECT_GT(valid, 176 * 144 * 9 / 10);
  EXPECT_LT(worst, 2e-5);  // float32 storage of ~1.5 m is good to 1e-7; undistortion differences to 1e-8 px
}

TEST(SynthToF, LabelMaskIsExactlyTheSpheresProjection) {
  const Vector3d c(0.05, -0.03, 1.0);
  const double radius = 0.1;
  Scene scene;
  scene.objects.push_back(plane({0, 0, 2.0}, {0, 0, -1}, flat({0.5, 0.5, 0.5}, 0.8)));
  scene.objects.push_back(sphere(c, radius, flat({1, 0, 0}, 0.8)));
  const Rig rig = syntheticRig();
  const Renderer r(rig, exact(3));
  const ToFImages img = r.renderToF(scene, 1);
  const auto rays = openCvRays(rig.tof);
  int inside = 0, mismatches = 0;
  for (int y = 0; y < img.labels.rows; ++y)
    for (int x = 0; x < img.labels.cols; ++x) {
      const Vector3d d = rays[static_cast<size_t>(y) * img.labels.cols + x].normalized();
      const double distToCentre = (c - d * d.dot(c)).norm();  // ray's distance from the centre
      if (std::abs(distToCentre - radius) < 1e-9) continue;    // grazing: either answer is right
      const bool hit = distToCentre < radius;
      inside += hit;
      mismatches += hit != (img.labels.at<std::uint16_t>(y, x) == kShapeClass);
    }
  EXPECT_GT(inside, 1000);  // radius 0.1 m at 1 m: about 22 px radius
  EXPECT_EQ(mismatches, 0);
}

TEST(SynthColour, CamerasSeeAPointWhereTheirPosesAndOpenCVSay) {
  const Rig rig = syntheticRig();
  const Renderer r(rig, exact());
  for (const Vector3d& target : {Vector3d(0.0, 0.0, 1.0), Vector3d(-0.2, 0.1, 1.4), Vector3d(0.25, -0.15, 0.9)}) {
    Scene scene;
    scene.objects.push_back(plane({0, 0, 2.5}, {0, 0, -1}, flat({0.05, 0.05, 0.05}, 0.5)));
    scene.objects.push_back(sphere(target, 0.012, flat({1, 1, 1}, 0.8)));
    for (size_t cam = 0; cam < rig.colour.size(); ++cam) {
      const cv::Mat img = r.renderColour(scene, cam, 1);
      // Centroid of the bright blob.
      double sx = 0, sy = 0, n = 0;
      for (int y = 0; y < img.rows; ++y)
        for (int x = 0; x < img.cols; ++x)
          if (img.at<cv::Vec3b>(y, x)[1] > 60) sx += x, sy += y, n += 1;
      ASSERT_GT(n, 20) << "camera " << cam << " does not see the sphere at " << target.transpose();
      // Where OpenCV projects the sphere's centre with the rig's pose.
      cv::Mat R, rvec, tvec;
      cv::eigen2cv(Eigen::Matrix3d(rig.colour[cam].colourFromTof.linear()), R);
      cv::Rodrigues(R, rvec);
      cv::eigen2cv(Vector3d(rig.colour[cam].colourFromTof.translation()), tvec);
      std::vector<cv::Point2d> px;
      cv::projectPoints(std::vector<cv::Point3d>{{target.x(), target.y(), target.z()}}, rvec, tvec, K(rig.colour[cam].camera),
                        D(rig.colour[cam].camera), px);
      // A sphere's image centroid sits within a small fraction of a pixel of its centre's image.
      EXPECT_NEAR(sx / n, px[0].x, 0.35) << "camera " << cam;
      EXPECT_NEAR(sy / n, px[0].y, 0.35) << "camera " << cam;
    }
  }
}

TEST(SynthColour, OcclusionDiffersBetweenTheTwoCameras) {
  // A post close to the rig hides different parts of the wall from the left and right cameras.
  Scene scene;
  Material wall = flat({0.9, 0.9, 0.9}, 0.8);
  scene.objects.push_back(plane({0, 0, 2.0}, {0, 0, -1}, wall));
  scene.objects.push_back(box({0, 0, 0.5}, {0.01, 0.5, 0.01}, flat({0.1, 0.1, 0.1}, 0.3)));
  const Renderer r(syntheticRig(), exact());
  const cv::Mat left = r.renderColour(scene, 0, 1), right = r.renderColour(scene, 1, 1);
  auto darkColumns = [](const cv::Mat& img) {
    std::vector<int> cols;
    for (int x = 0; x < img.cols; ++x)
      if (img.at<cv::Vec3b>(img.rows / 2, x)[0] < 60) cols.push_back(x);
    return cols;
  };
  const auto l = darkColumns(left), rr = darkColumns(right);
  ASSERT_FALSE(l.empty());
  ASSERT_FALSE(rr.empty());
  // The post is right of centre for the left camera and left of centre for the right one.
  EXPECT_GT(l.front(), 330);
  EXPECT_LT(rr.back(), 310);
}

TEST(SynthToF, AmplitudeFallsWithTheSquareOfDistance) {
  auto centreAmplitude = [](double z) {
    Scene scene;
    scene.objects.push_back(plane({0, 0, z}, {0, 0, -1}, flat({0.5, 0.5, 0.5}, 0.8)));
    const Renderer r(syntheticRig(), exact());
    const ToFImages img = r.renderToF(scene, 1);
    return cv::mean(img.amplitude(cv::Rect(78, 62, 20, 20)))[0];
  };
  EXPECT_NEAR(centreAmplitude(1.0) / centreAmplitude(2.0), 4.0, 0.04);
}

TEST(SynthToF, DepthNoiseIsAbout4mmAt1p3mAndGrowsAsAmplitudeFalls) {
  auto centreSigma = [](double nir) {
    Scene scene;
    scene.objects.push_back(plane({0, 0, 1.3}, {0, 0, -1}, flat({0.5, 0.5, 0.5}, nir)));
    const Renderer r(syntheticRig());
    const ToFImages img = r.renderToF(scene, 5);
    cv::Scalar mean, sd;
    cv::meanStdDev(img.depth(cv::Rect(68, 52, 40, 40)), mean, sd);
    return sd[0];
  };
  const double bright = centreSigma(0.8), dark = centreSigma(0.2);
  EXPECT_NEAR(bright, 0.004, 0.0006);  // SR4000: 4 mm at 1.3 m (1600 samples: +-2 % standard error)
  EXPECT_NEAR(dark / bright, 4.0, 0.4);  // a quarter of the light, four times the noise
}

TEST(SynthToF, DarkSurfacesGiveInvalidPixels) {
  Scene scene;
  scene.objects.push_back(plane({0, 0, 1.5}, {0, 0, -1}, flat({0.5, 0.5, 0.5}, 0.01)));
  scene.objects.push_back(box({0, 0, 1.0}, {0.1, 0.1, 0.01}, flat({0.9, 0.9, 0.9}, 0.9)));
  const Renderer r(syntheticRig());
  const ToFImages img = r.renderToF(scene, 2);
  EXPECT_TRUE(std::isnan(img.depth.at<float>(5, 5)));        // the black wall
  EXPECT_TRUE(std::isfinite(img.depth.at<float>(71, 88)));   // the white card
  EXPECT_LT(img.amplitude.at<std::uint16_t>(5, 5), 600);
}

TEST(SynthToF, DepthEdgesHaveMixedPixelsOnlyWhenPixelsSeeBothSurfaces) {
  Scene scene;
  scene.objects.push_back(plane({0, 0, 2.0}, {0, 0, -1}, flat({0.5, 0.5, 0.5}, 0.8)));
  // A card whose edge runs 10 degrees off the image's vertical, so the edge crosses pixels at
  // every sub-pixel offset.
  Object card = box({0, 0, 0.8}, {0.3, 1.0, 0.02}, flat({0.5, 0.5, 0.5}, 0.8));
  card.parts[0].worldFromLocal = Eigen::Translation3d(0, 0, 0.8) * Eigen::AngleAxisd(0.1745, Vector3d::UnitZ()) *
                                 Eigen::Translation3d(-0.3, 0, 0);
  finaliseBounds(card);
  scene.objects.push_back(card);
  auto mixedCount = [&](int ss) {
    const Renderer r(syntheticRig(), exact(ss));
    const ToFImages img = r.renderToF(scene, 1);
    int mixed = 0;
    for (int y = 0; y < img.depth.rows; ++y)
      for (int x = 0; x < img.depth.cols; ++x) {
        const float d = img.depth.at<float>(y, x);
        mixed += std::isfinite(d) && d > 0.85 && d < 1.95;
      }
    return mixed;
  };
  EXPECT_EQ(mixedCount(1), 0);
  EXPECT_GT(mixedCount(3), 40);  // the edge straddles sub-rays on 2 of 3 rows; most mix to mid depths
}

TEST(SynthGenerator, SameSeedSameFramesOtherSeedOtherFrames) {
  SynthSettings s;
  s.frames = 2;
  const Renderer r(syntheticRig(), s.tof);
  const io::Frame a = renderFrame(r, s, 1), b = renderFrame(r, s, 1);
  EXPECT_EQ(cv::norm(a.amplitude, b.amplitude, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(a.colour[1], b.colour[1], cv::NORM_INF), 0);
  SynthSettings other = s;
  other.seed = 2;
  EXPECT_GT(cv::norm(a.amplitude, renderFrame(r, other, 1).amplitude, cv::NORM_L1), 0);
}

TEST(SynthGenerator, ObjectViewsShowEachCategoryInTurnWithTheirLabels) {
  SynthSettings s;
  s.kind = SceneKind::ObjectViews;
  const Renderer r(syntheticRig(), s.tof);
  for (int k = 0; k < kCategoryCount; ++k) {
    const io::Frame f = renderFrame(r, s, k);
    const std::uint16_t id = classIdOf(static_cast<Category>(k));
    const int pixels = cv::countNonZero(f.groundTruth == id);
    EXPECT_GT(pixels, 40) << categoryName(static_cast<Category>(k)) << " hardly visible";
    EXPECT_EQ(cv::countNonZero(f.groundTruth == 0), 0);
    // Only background and this category appear.
    EXPECT_EQ(cv::countNonZero((f.groundTruth != id) & (f.groundTruth != kBackgroundClass)), 0);
  }
}

}  // namespace
}  // namespace tof::synth
