#pragma once
// A pinhole camera with OpenCV's distortion model: the model every camera of a rig uses.
#include <Eigen/Core>
#include <array>
#include <string>

namespace tof {

/// Intrinsics in pixels, OpenCV conventions (pixel centres at integer coordinates).
struct Intrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  bool operator==(const Intrinsics& o) const { return fx == o.fx && fy == o.fy && cx == o.cx && cy == o.cy; }
};

/// OpenCV's distortion coefficients in OpenCV's order: k1 k2 p1 p2 k3 k4 k5 k6.
/// k4..k6 are zero for the 5-coefficient model; nonzero they make it the rational model.
struct Distortion {
  std::array<double, 8> coeffs{};  ///< k1 k2 p1 p2 k3 k4 k5 k6
  bool isRational() const { return coeffs[5] != 0 || coeffs[6] != 0 || coeffs[7] != 0; }
  bool isZero() const;
  bool operator==(const Distortion& o) const { return coeffs == o.coeffs; }
};

class CameraModel {
 public:
  CameraModel() = default;
  CameraModel(std::string name, int width, int height, Intrinsics k, Distortion d = {});

  const std::string& name() const { return name_; }
  int width() const { return width_; }
  int height() const { return height_; }
  const Intrinsics& intrinsics() const { return k_; }
  const Distortion& distortion() const { return d_; }

  /// Horizontal and vertical field of view in degrees (of the undistorted pinhole).
  double horizontalFovDeg() const;
  double verticalFovDeg() const;

  /// Applies distortion to normalised image coordinates (x/z, y/z).
  Eigen::Vector2d distortNormalised(const Eigen::Vector2d& xn) const;
  /// Inverse of distortNormalised, by fixed-point iteration as cv::undistortPoints does.
  Eigen::Vector2d undistortNormalised(const Eigen::Vector2d& xd) const;

  /// Projects a point in this camera's frame (z forward, metres) to pixel coordinates.
  /// Returns false for points at or behind the camera.
  bool project(const Eigen::Vector3d& p, Eigen::Vector2d& pixel) const;
  /// Direction (z = 1) of the ray through a pixel, distortion removed.
  Eigen::Vector3d ray(const Eigen::Vector2d& pixel) const;
  /// The 3D point at a pixel with the given depth (z, metres) along its ray.
  Eigen::Vector3d unproject(const Eigen::Vector2d& pixel, double depth) const {
    return ray(pixel) * depth;
  }
  bool contains(const Eigen::Vector2d& pixel) const {
    return pixel.x() >= -0.5 && pixel.y() >= -0.5 && pixel.x() < width_ - 0.5 &&
           pixel.y() < height_ - 0.5;
  }

  /// Checks that size and focal lengths make sense; throws InvalidArgumentError naming `where`.
  void validate(const std::string& where) const;

  /// The same camera to the bit: name, size, intrinsics and distortion.
  bool operator==(const CameraModel& o) const {
    return name_ == o.name_ && width_ == o.width_ && height_ == o.height_ && k_ == o.k_ && d_ == o.d_;
  }

 private:
  std::string name_;
  int width_ = 0, height_ = 0;
  Intrinsics k_;
  Distortion d_;
};

}  // namespace tof
