#include "core/geometry/point_cloud.h"

#include <cmath>

#include "core/error/errors.h"

namespace tof {

cv::Mat rayMap(const CameraModel& camera) {
  cv::Mat rays(camera.height(), camera.width(), CV_32FC3);
  for (int y = 0; y < rays.rows; ++y) {
    auto* row = rays.ptr<cv::Vec3f>(y);
    for (int x = 0; x < rays.cols; ++x) {
      const Eigen::Vector3d r = camera.ray(Eigen::Vector2d(x, y));
      row[x] = cv::Vec3f(static_cast<float>(r.x()), static_cast<float>(r.y()), 1.0f);
    }
  }
  return rays;
}

cv::Mat backProject(const cv::Mat& depth, const CameraModel& camera) {
  if (depth.type() != CV_32FC1) throw InvalidArgumentError("backProject needs CV_32FC1 depth in metres");
  if (depth.cols != camera.width() || depth.rows != camera.height())
    throw InvalidArgumentError("depth image is " + std::to_string(depth.cols) + "x" + std::to_string(depth.rows) +
                               " but camera '" + camera.name() + "' is " + std::to_string(camera.width()) + "x" +
                               std::to_string(camera.height()));
  const cv::Mat rays = rayMap(camera);
  cv::Mat points(depth.size(), CV_32FC3);
  for (int y = 0; y < depth.rows; ++y) {
    const float* d = depth.ptr<float>(y);
    const auto* r = rays.ptr<cv::Vec3f>(y);
    auto* p = points.ptr<cv::Vec3f>(y);
    for (int x = 0; x < depth.cols; ++x)
      p[x] = std::isfinite(d[x]) ? r[x] * d[x] : cv::Vec3f(NAN, NAN, NAN);
  }
  return points;
}

}  // namespace tof
