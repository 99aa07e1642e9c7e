#pragma once
// Core-internal: the camera model and poses in OpenCV's calib3d terms, written once for the
// calibration, joint refinement and depth check.
#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>
#include <vector>

#include "core/calib/checkerboard.h"
#include "core/camera/camera_model.h"

namespace tof::calib::detail {

cv::Mat cameraMatrix(const CameraModel& c);
/// 5 coefficients, or 8 for a rational model (OpenCV's order).
cv::Mat distCoeffs(const CameraModel& c);
/// A pose from OpenCV's Rodrigues vector and translation.
Eigen::Isometry3d poseFromRodrigues(const cv::Mat& rvec, const cv::Mat& tvec);
/// The board's pose in the camera frame from its detected corners (solvePnP); false if it fails.
bool boardPose(const std::vector<cv::Point2f>& corners, const CameraModel& camera, const CheckerboardSpec& spec,
               Eigen::Isometry3d& cameraFromBoard);

}  // namespace tof::calib::detail
