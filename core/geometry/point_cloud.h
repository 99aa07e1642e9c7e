#pragma once
// Back-projecting depth images to organized point clouds in the ToF camera frame.
#include <opencv2/core/mat.hpp>

#include "core/camera/camera_model.h"

namespace tof::geometry {

/// CV_32FC3 (x, y, z in metres, ToF frame) of the depth image's size, NaN where depth is
/// invalid. Lens distortion is removed: each pixel's point lies on its true ray.
cv::Mat backProject(const cv::Mat& depth, const CameraModel& camera);

/// Ray directions (z = 1) of every pixel of a camera, CV_32FC3; backProject multiplies by depth.
cv::Mat rayMap(const CameraModel& camera);

}  // namespace tof::geometry
