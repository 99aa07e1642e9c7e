// Checkerboard scenes: OpenCV finds the board in the rendered colour images, at the corners the
// generator's ground-truth pose projects to.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

#include "core/synth/generator.h"
#include "core/synth/synthetic_rig.h"

namespace tof::synth {
namespace {

TEST(SynthCheckerboard, OpenCVFindsTheCornersWhereTheGroundTruthProjectsThem) {
  SynthSettings s;
  s.kind = SceneKind::Checkerboard;
  s.board = BoardSpec{9, 6, 0.04, 0.03};
  const Rig rig = syntheticRig();
  const Renderer renderer(rig, s.tof);
  std::vector<cv::Point3d> object;
  for (int r = 0; r < s.board.innerRows; ++r)
    for (int c = 0; c < s.board.innerCols; ++c) object.emplace_back(c * s.board.square, r * s.board.square, 0);

  int detected = 0;
  double worst = 0;
  for (int frame = 0; frame < 6; ++frame) {
    const io::Frame f = renderFrame(renderer, s, frame);
    for (size_t cam = 0; cam < rig.colour.size(); ++cam) {
      cv::Mat grey;
      cv::cvtColor(f.colour[cam], grey, cv::COLOR_BGR2GRAY);
      std::vector<cv::Point2f> corners;
      if (!cv::findChessboardCorners(grey, cv::Size(s.board.innerCols, s.board.innerRows), corners)) continue;
      cv::cornerSubPix(grey, corners, cv::Size(5, 5), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 40, 0.001));
      ++detected;
      const Eigen::Isometry3d colourFromBoard = rig.colour[cam].colourFromTof * tofFromBoard(s, frame);
      cv::Mat R, rvec, tvec;
      cv::eigen2cv(Eigen::Matrix3d(colourFromBoard.linear()), R);
      cv::Rodrigues(R, rvec);
      cv::eigen2cv(Eigen::Vector3d(colourFromBoard.translation()), tvec);
      const auto& k = rig.colour[cam].camera.intrinsics();
      const cv::Mat K = (cv::Mat_<double>(3, 3) << k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
      const cv::Mat D(1, 8, CV_64F, const_cast<double*>(rig.colour[cam].camera.distortion().coeffs.data()));
      std::vector<cv::Point2d> truth;
      cv::projectPoints(object, rvec, tvec, K, D, truth);
      // OpenCV may start from either end of a symmetric board; take the better order.
      double fwd = 0, rev = 0;
      for (size_t i = 0; i < truth.size(); ++i) {
        fwd = std::max(fwd, cv::norm(cv::Point2d(corners[i]) - truth[i]));
        rev = std::max(rev, cv::norm(cv::Point2d(corners[truth.size() - 1 - i]) - truth[i]));
      }
      worst = std::max(worst, std::min(fwd, rev));
    }
  }
  EXPECT_GE(detected, 8) << "of 12 views";
  // Sub-pixel corners on an aliased, noisy render: within half a pixel of the truth.
  EXPECT_LT(worst, 0.5);
}

}  // namespace
}  // namespace tof::synth
