// Real images: OpenCV's sample stereo chessboard pairs in ../shared/data/opencv_stereo_chessboard_9x6
// (left01..left14.jpg, right01..right14.jpg; no. 10 absent), against OpenCV's own result in
// left_intrinsics.yml from the same images: flags FIX_ASPECT_RATIO, 9x6 corners, 25 mm squares.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "core/calib/calibration.h"
#include "core/error/errors.h"
#include "tests/support/test_support.h"

namespace tof::calib {
namespace {

const int kViews[] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 12, 13, 14};

struct Side {
  std::vector<BoardDetection> detections;
  std::vector<std::string> names;
};

Side detect(const std::string& dir, const char* side, const DetectionOptions& options) {
  Side s;
  for (int v : kViews) {
    char name[32];
    std::snprintf(name, sizeof name, "%s%02d.jpg", side, v);
    const cv::Mat img = cv::imread((std::filesystem::path(dir) / name).string(), cv::IMREAD_GRAYSCALE);
    s.detections.push_back(detectCheckerboard(img, CheckerboardSpec{9, 6, 0.025}, options));
    s.names.push_back(name);
  }
  return s;
}

TEST(OpenCVSampleChessboard, LeftIntrinsicsAgreeWithOpenCVsOwnCalibration) {
  std::string dir;
  TOF_REQUIRE_SHARED_DATA("opencv_stereo_chessboard_9x6/left01.jpg", dir);
  dir = std::filesystem::path(dir).parent_path().string();
  // Like OpenCV's sample: classic detector, 11x11 cornerSubPix, fixed aspect ratio.
  DetectionOptions classic;
  classic.sectorBased = false;
  classic.lowPercentile = 0;
  classic.highPercentile = 100;
  const Side left = detect(dir, "left", classic);
  for (size_t i = 0; i < left.detections.size(); ++i) ASSERT_TRUE(left.detections[i].found) << left.names[i];
  IntrinsicsOptions opt;
  opt.fixAspectRatio = true;
  const IntrinsicsResult r = calibrateIntrinsics("left", left.detections, left.names, CheckerboardSpec{9, 6, 0.025}, opt);
  const auto& k = r.camera.intrinsics();
  std::printf("left: RMS %.4f px (OpenCV 0.39259), f %.3f (535.916), c %.3f %.3f (342.283 235.571)\n", r.rmsError, k.fx,
              k.cx, k.cy);
  // The data's README: the same computation in python3-opencv gave RMS 0.4088, f 536.109,
  // c (342.374, 235.595); corner refinement moves RMS within 0.39..0.41 and f by ~0.2 px.
  EXPECT_NEAR(r.rmsError, 0.40, 0.02);
  EXPECT_NEAR(k.fx, 535.916, 1.0);
  EXPECT_DOUBLE_EQ(k.fx, k.fy);
  EXPECT_NEAR(k.cx, 342.283, 1.0);
  EXPECT_NEAR(k.cy, 235.571, 1.0);
  // left02 is the outlier view (1.18 px in OpenCV's per-view errors), and the only one.
  for (const auto& v : r.views) EXPECT_EQ(v.outlier, v.name == "left02.jpg") << v.name << " " << v.rmsError;
}

TEST(OpenCVSampleChessboard, StereoCalibrationOfThePairsSucceeds) {
  std::string dir;
  TOF_REQUIRE_SHARED_DATA("opencv_stereo_chessboard_9x6/right01.jpg", dir);
  dir = std::filesystem::path(dir).parent_path().string();
  const CheckerboardSpec spec{9, 6, 0.025};
  const Side left = detect(dir, "left", {}), right = detect(dir, "right", {});
  IntrinsicsOptions opt;
  opt.fixAspectRatio = true;
  const IntrinsicsResult l = calibrateIntrinsics("left", left.detections, left.names, spec, opt);
  const IntrinsicsResult r = calibrateIntrinsics("right", right.detections, right.names, spec, opt);
  const StereoResult s = calibrateStereo(left.detections, right.detections, l.camera, r.camera, spec);
  const Eigen::Vector3d t = s.colourFromTof.translation();
  const double angle = Eigen::AngleAxisd(s.colourFromTof.linear()).angle() * 180 / M_PI;
  std::printf("stereo: %d pairs, RMS %.3f px, T = (%.2f, %.2f, %.2f) mm, rotation %.2f deg\n", s.viewsUsed, s.rmsError,
              1000 * t.x(), 1000 * t.y(), 1000 * t.z(), angle);
  EXPECT_EQ(s.viewsUsed, 13);
  EXPECT_LT(s.rmsError, 1.0);
  // The README's stereo_calib imitation: T = (-3.343, 0.047, 0.004) squares = (-83.6, 1.2, 0.1) mm,
  // R within 0.7 degrees of identity (other flags, so a few mm of slack).
  EXPECT_NEAR(1000 * t.x(), -83.6, 3.0);
  EXPECT_NEAR(1000 * t.y(), 1.2, 3.0);
  EXPECT_LT(angle, 1.5);
}

// The same pairs as image lists, the way the workbench calibrates from image folders: left is
// the reference camera, right gets its pose. With the sector-based detector (the default) the
// corners are tighter than the classic detector's (RMS 0.25 against 0.40 px) and left02 is no
// longer an outlier (0.25 px): its classic corners were the problem, not the view.
TEST(OpenCVSampleChessboard, ImageListsCalibrateTheStereoPairAsARig) {
  std::string dir;
  TOF_REQUIRE_SHARED_DATA("opencv_stereo_chessboard_9x6/right01.jpg", dir);
  dir = std::filesystem::path(dir).parent_path().string();
  std::vector<std::vector<std::string>> images(2);
  for (int v : kViews) {
    char l[32], r[32];
    std::snprintf(l, sizeof l, "left%02d.jpg", v);
    std::snprintf(r, sizeof r, "right%02d.jpg", v);
    images[0].push_back((std::filesystem::path(dir) / l).string());
    images[1].push_back((std::filesystem::path(dir) / r).string());
  }
  const CheckerboardSpec spec{9, 6, 0.025};
  const RigDetections d = detectBoardsInImages(images, spec);
  EXPECT_EQ(d.rig.tof.name(), "left");
  ASSERT_EQ(d.rig.colour.size(), 1u);
  EXPECT_EQ(d.rig.colour[0].camera.name(), "right");
  EXPECT_EQ(d.viewNames[1], "left02.jpg");
  IntrinsicsOptions opt;
  opt.fixAspectRatio = true;
  const RigCalibration c = calibrateFromDetections(d, spec, opt);
  std::printf("image lists, sector-based corners: left fx %.3f cx %.3f cy %.3f RMS %.3f px\n", c.tof.camera.intrinsics().fx,
              c.tof.camera.intrinsics().cx, c.tof.camera.intrinsics().cy, c.tof.rmsError);
  EXPECT_LT(c.tof.rmsError, 0.35);
  // OpenCV's left_intrinsics.yml (classic corners): fx = fy = 535.92, cx 342.28, cy 235.57.
  // Measured here with sector-based corners: 532.1, 341.9, 233.2: within 1 % in f, 3 px in c.
  EXPECT_NEAR(c.tof.camera.intrinsics().fx, 535.9, 0.01 * 535.9);
  EXPECT_NEAR(c.tof.camera.intrinsics().cx, 342.3, 3.0);
  EXPECT_NEAR(c.tof.camera.intrinsics().cy, 235.6, 3.0);
  const Eigen::Vector3d t = c.rig.colour[0].colourFromTof.translation();
  EXPECT_NEAR(1000 * t.x(), -83.6, 3.0);

  // Unequal lists and a wrongly sized image are refused with what to do and which file.
  auto shorter = images;
  shorter[1].pop_back();
  EXPECT_THROW(detectBoardsInImages(shorter, spec), InvalidArgumentError);
  test::TempDir tmp;
  const cv::Mat small = cv::imread(images[0][3], cv::IMREAD_GRAYSCALE)(cv::Rect(0, 0, 320, 240)).clone();
  cv::imwrite(tmp.str("left05.png"), small);
  auto mixed = images;
  mixed[0][3] = tmp.str("left05.png");
  try {
    detectBoardsInImages(mixed, spec);
    FAIL() << "a 320x240 image among 640x480 ones";
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find("left05.png"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tof::calib
