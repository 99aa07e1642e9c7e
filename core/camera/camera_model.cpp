#include "core/camera/camera_model.h"

#include <Eigen/LU>

#include <cmath>
#include <utility>

#include "core/error/errors.h"

namespace tof {

bool Distortion::isZero() const {
  for (double c : coeffs)
    if (c != 0) return false;
  return true;
}

CameraModel::CameraModel(std::string name, int width, int height, Intrinsics k, Distortion d)
    : name_(std::move(name)), width_(width), height_(height), k_(k), d_(d) {}

double CameraModel::horizontalFovDeg() const {
  return 2.0 * std::atan(0.5 * width_ / k_.fx) * 180.0 / M_PI;
}

double CameraModel::verticalFovDeg() const {
  return 2.0 * std::atan(0.5 * height_ / k_.fy) * 180.0 / M_PI;
}

Eigen::Vector2d CameraModel::distortNormalised(const Eigen::Vector2d& xn) const {
  const auto& c = d_.coeffs;
  const double x = xn.x(), y = xn.y();
  const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
  const double radial = (1 + c[0] * r2 + c[1] * r4 + c[4] * r6) / (1 + c[5] * r2 + c[6] * r4 + c[7] * r6);
  const double xd = x * radial + 2 * c[2] * x * y + c[3] * (r2 + 2 * x * x);
  const double yd = y * radial + c[2] * (r2 + 2 * y * y) + 2 * c[3] * x * y;
  return {xd, yd};
}

Eigen::Vector2d CameraModel::undistortNormalised(const Eigen::Vector2d& xd) const {
  if (d_.isZero()) return xd;
  // Newton's method on distort(x) = xd, with a numerical Jacobian and step halving. Plain
  // fixed-point iteration (cv::undistortPoints' scheme) converges slowly for strong rational
  // models such as the Azure Kinect's; Newton reaches 1e-12 in a handful of steps.
  Eigen::Vector2d x = xd;
  Eigen::Vector2d r = distortNormalised(x) - xd;
  for (int i = 0; i < 30 && r.squaredNorm() > 1e-26; ++i) {
    constexpr double h = 1e-7;
    Eigen::Matrix2d J;
    J.col(0) = (distortNormalised(x + Eigen::Vector2d(h, 0)) - distortNormalised(x - Eigen::Vector2d(h, 0))) / (2 * h);
    J.col(1) = (distortNormalised(x + Eigen::Vector2d(0, h)) - distortNormalised(x - Eigen::Vector2d(0, h))) / (2 * h);
    if (std::abs(J.determinant()) < 1e-12) break;
    Eigen::Vector2d step = J.inverse() * r;
    bool improved = false;
    for (int k = 0; k < 20 && !improved; ++k, step *= 0.5) {
      const Eigen::Vector2d next = x - step;
      const Eigen::Vector2d rn = distortNormalised(next) - xd;
      if (rn.squaredNorm() < r.squaredNorm()) {
        x = next;
        r = rn;
        improved = true;
      }
    }
    if (!improved) break;  // at the precision limit
  }
  return x;
}

bool CameraModel::project(const Eigen::Vector3d& p, Eigen::Vector2d& pixel) const {
  if (p.z() <= 1e-9) return false;
  const Eigen::Vector2d xd = distortNormalised({p.x() / p.z(), p.y() / p.z()});
  pixel = {k_.fx * xd.x() + k_.cx, k_.fy * xd.y() + k_.cy};
  return true;
}

Eigen::Vector3d CameraModel::ray(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d xd((pixel.x() - k_.cx) / k_.fx, (pixel.y() - k_.cy) / k_.fy);
  const Eigen::Vector2d xn = undistortNormalised(xd);
  return {xn.x(), xn.y(), 1.0};
}

void CameraModel::validate(const std::string& where) const {
  if (width_ <= 0 || height_ <= 0 || width_ > 16384 || height_ > 16384)
    throw InvalidArgumentError(where + ": camera '" + name_ + "' has an invalid image size " +
                               std::to_string(width_) + "x" + std::to_string(height_));
  if (!(k_.fx > 0) || !(k_.fy > 0) || !std::isfinite(k_.fx) || !std::isfinite(k_.fy))
    throw InvalidArgumentError(where + ": camera '" + name_ + "' has non-positive focal lengths");
  if (!std::isfinite(k_.cx) || !std::isfinite(k_.cy))
    throw InvalidArgumentError(where + ": camera '" + name_ + "' has a non-finite principal point");
  for (double c : d_.coeffs)
    if (!std::isfinite(c))
      throw InvalidArgumentError(where + ": camera '" + name_ + "' has non-finite distortion");
}

}  // namespace tof
