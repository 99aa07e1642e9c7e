// What calibration says when it cannot be done: each message names the problem and what to do.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "core/calib/calibration.h"
#include "core/error/errors.h"
#include "core/synth/generator.h"
#include "core/synth/synthetic_rig.h"
#include "tests/support/test_support.h"

namespace tof::calib {
namespace {

/// Corners of a 9x6 board seen by a pinhole camera (f 500, 640x480) at the given poses.
std::vector<BoardDetection> projectedViews(const std::vector<std::pair<cv::Vec3d, cv::Vec3d>>& poses) {
  const CheckerboardSpec spec{9, 6, 0.03};
  const cv::Mat K = (cv::Mat_<double>(3, 3) << 500, 0, 320, 0, 500, 240, 0, 0, 1);
  std::vector<BoardDetection> out;
  for (const auto& [rvec, tvec] : poses) {
    BoardDetection d;
    d.found = true;
    d.imageSize = cv::Size(640, 480);
    cv::projectPoints(spec.objectPoints(), rvec, tvec, K, cv::noArray(), d.corners);
    out.push_back(d);
  }
  return out;
}

std::vector<std::string> names(size_t n) {
  std::vector<std::string> v;
  for (size_t i = 0; i < n; ++i) v.push_back("view " + std::to_string(i));
  return v;
}

template <typename F>
std::string messageOf(F f) {
  try {
    f();
  } catch (const CalibrationError& e) {
    return e.what();
  }
  return "(no CalibrationError)";
}

TEST(CalibrationBadInput, AllViewsParallelSaysTiltTheBoard) {
  std::vector<std::pair<cv::Vec3d, cv::Vec3d>> poses;
  for (int i = 0; i < 9; ++i) poses.push_back({cv::Vec3d(0, 0, 0.02 * i), cv::Vec3d(-0.12 + 0.01 * i, -0.07, 0.6 + 0.05 * i)});
  const auto views = projectedViews(poses);
  const std::string m = messageOf([&] { calibrateIntrinsics("cam", views, names(views.size()), {9, 6, 0.03}, {}); });
  EXPECT_NE(m.find("tilt the board more"), std::string::npos) << m;
  EXPECT_NE(m.find("all 9 views"), std::string::npos) << m;
}

TEST(CalibrationBadInput, TooFewViewsSaysHowManyAndWhy) {
  auto views = projectedViews({{cv::Vec3d(0.3, 0, 0), cv::Vec3d(-0.1, -0.07, 0.7)}, {cv::Vec3d(0, 0.3, 0), cv::Vec3d(-0.1, -0.07, 0.7)}});
  BoardDetection missing;
  missing.failure = "no 9x6 board found";
  views.push_back(missing);
  const std::string m = messageOf([&] { calibrateIntrinsics("cam", views, names(views.size()), {9, 6, 0.03}, {}); });
  EXPECT_NE(m.find("found in 2 of 3 views"), std::string::npos) << m;
  EXPECT_NE(m.find("view 2: no 9x6 board found"), std::string::npos) << m;
}

TEST(CalibrationBadInput, ImagesOfDifferingSizesAreRefused) {
  auto views = projectedViews({{cv::Vec3d(0.3, 0, 0), cv::Vec3d(-0.1, -0.07, 0.7)},
                               {cv::Vec3d(0, 0.3, 0), cv::Vec3d(-0.1, -0.07, 0.7)},
                               {cv::Vec3d(-0.3, 0, 0), cv::Vec3d(-0.1, -0.07, 0.7)},
                               {cv::Vec3d(0, -0.3, 0), cv::Vec3d(-0.1, -0.07, 0.7)}});
  views[2].imageSize = cv::Size(1280, 960);
  const std::string m = messageOf([&] { calibrateIntrinsics("cam", views, names(views.size()), {9, 6, 0.03}, {}); });
  EXPECT_NE(m.find("view 2 is 1280x960 but the others are 640x480"), std::string::npos) << m;
}

TEST(CalibrationBadInput, BoardSpecThatDoesNotMatchTheImagesFindsNothing) {
  // A 9x6 recording calibrated as if the board were 7x5: every view fails, and the message
  // says to check the board size.
  test::TempDir dir;
  synth::SynthSettings s;
  s.kind = synth::SceneKind::Checkerboard;
  s.frames = 4;
  synth::writeSyntheticRecording(s, dir.str("boards"));
  const std::string m = messageOf([&] { calibrateRig(dir.str("boards"), {7, 5, 0.04}, {}); });
  EXPECT_NE(m.find("found in 0 of 4 views"), std::string::npos) << m;
  EXPECT_NE(m.find("Check the board size"), std::string::npos) << m;
}

TEST(CalibrationBadInput, APartOfABiggerBoardIsNotTakenForTheBoard) {
  // A 12x9 board rendered by the synthetic rig, looked for as 9x6: a detector may lock onto a
  // part of it (or a sub-lattice of its corners); no such view may pass as a 9x6 board.
  synth::SynthSettings s;
  s.kind = synth::SceneKind::Checkerboard;
  s.board = synth::BoardSpec{12, 9, 0.03, 0.03};
  const synth::Renderer renderer(synth::syntheticRig(), s.tof);
  int right = 0;
  for (int frame = 0; frame < 4; ++frame) {
    const io::Frame f = synth::renderFrame(renderer, s, frame);
    for (const auto& img : f.colour) {
      const BoardDetection wrong = detectCheckerboard(img, {9, 6, 0.03});
      EXPECT_FALSE(wrong.found) << "frame " << frame;
      right += detectCheckerboard(img, {12, 9, 0.03}).found;
    }
  }
  EXPECT_GE(right, 6);  // and the true board is found
}

TEST(CalibrationBadInput, BoardDetectionExplainsAFailure) {
  const BoardDetection d = detectCheckerboard(cv::Mat(144, 176, CV_16UC1, cv::Scalar(1000)), {9, 6, 0.04});
  EXPECT_FALSE(d.found);
  EXPECT_NE(d.failure.find("no 9x6 board found"), std::string::npos) << d.failure;
}

}  // namespace
}  // namespace tof::calib
