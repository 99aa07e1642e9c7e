#include "core/geometry/point_cloud.h"

#include <cmath>
#include <map>
#include <mutex>
#include <tuple>

#include "core/error/errors.h"

namespace tof::geometry {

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

namespace {

/// Ray maps of the cameras seen so far: every pixel's ray needs an iterative undistortion, and a
/// recording's frames share one camera. Keyed by everything that shapes the rays.
const cv::Mat& cachedRays(const CameraModel& camera) {
  using Key = std::tuple<int, int, double, double, double, double, std::array<double, 8>>;
  static std::mutex mutex;
  static std::map<Key, cv::Mat> cache;
  const auto& k = camera.intrinsics();
  const Key key{camera.width(), camera.height(), k.fx, k.fy, k.cx, k.cy, camera.distortion().coeffs};
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(key);
  if (it == cache.end()) {
    if (cache.size() > 16) cache.clear();  // a long session with many cameras: start over
    it = cache.emplace(key, rayMap(camera)).first;
  }
  return it->second;
}

}  // namespace

cv::Mat backProject(const cv::Mat& depth, const CameraModel& camera) {
  if (depth.type() != CV_32FC1) throw InvalidArgumentError("backProject needs CV_32FC1 depth in metres");
  if (depth.cols != camera.width() || depth.rows != camera.height())
    throw InvalidArgumentError("depth image is " + std::to_string(depth.cols) + "x" + std::to_string(depth.rows) +
                               " but camera '" + camera.name() + "' is " + std::to_string(camera.width()) + "x" +
                               std::to_string(camera.height()));
  const cv::Mat rays = cachedRays(camera);  // shared, never modified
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

}  // namespace tof::geometry
