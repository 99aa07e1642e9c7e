#include "core/calib/detail/opencv_camera.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

namespace tof::calib::detail {

cv::Mat cameraMatrix(const CameraModel& c) {
  const auto& k = c.intrinsics();
  return (cv::Mat_<double>(3, 3) << k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
}

cv::Mat distCoeffs(const CameraModel& c) {
  const size_t n = c.distortion().isRational() ? 8 : 5;
  cv::Mat d(1, static_cast<int>(n), CV_64F);
  for (size_t i = 0; i < n; ++i) d.at<double>(0, static_cast<int>(i)) = c.distortion().coeffs[i];
  return d;
}

Eigen::Isometry3d poseFromRodrigues(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  Eigen::Matrix3d Re;
  Eigen::Vector3d te;
  cv::cv2eigen(R, Re);
  cv::cv2eigen(tvec.reshape(1, 3), te);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Re;
  T.translation() = te;
  return T;
}

bool boardPose(const std::vector<cv::Point2f>& corners, const CameraModel& camera, const CheckerboardSpec& spec,
               Eigen::Isometry3d& cameraFromBoard) {
  cv::Mat rvec, tvec;
  if (!cv::solvePnP(spec.objectPoints(), corners, cameraMatrix(camera), distCoeffs(camera), rvec, tvec)) return false;
  cameraFromBoard = poseFromRodrigues(rvec, tvec);
  return true;
}

}  // namespace tof::calib::detail
