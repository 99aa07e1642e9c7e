#pragma once
// A tabletop scene ray-cast in closed form at any resolution, for the large-frame tests: a tilted
// table plane with three balls and a box standing on it, about a metre from a pinhole camera of a
// Kinect's field of view (f = 570 px at 640x480, scaled with the width), depth noise of a
// structured-light sensor (1.5 mm at 1 m, growing with z^2, fixed seed), a colour pattern in
// metres on the surfaces, and ground truth (1 table, 2 balls, 3 box). Nothing from core/synth, so
// that the figures do not move when the renderer does.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <random>

#include "core/camera/rig.h"
#include "core/io/frame.h"

namespace tof::test {

inline CameraModel analyticCamera(int width, int height) {
  const double f = 570.0 * width / 640.0;
  return CameraModel("analytic", width, height, {f, f, (width - 1) / 2.0, (height - 1) / 2.0}, {});
}

/// The scene's frame seen by `camera` (no colour camera: the colour image is on the depth grid).
inline io::Frame analyticFrame(const CameraModel& camera, unsigned seed = 7) {
  const int W = camera.width(), H = camera.height();
  io::Frame f;
  f.depth.create(H, W, CV_32FC1);
  f.amplitude.create(H, W, CV_16UC1);
  f.groundTruth.create(H, W, CV_16UC1);
  f.colour.push_back(cv::Mat(H, W, CV_8UC3));
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0, 1);
  // The table: n . X = d, n towards the camera, tilted 35 degrees.
  const Eigen::Vector3d n = Eigen::Vector3d(0, -std::sin(0.6), -std::cos(0.6));
  const Eigen::Vector3d onTable(0, 0.05, 1.1);
  const double d = n.dot(onTable);
  const Eigen::Vector3d up = -n;  // away from the table, towards the camera
  struct Ball {
    Eigen::Vector3d c;
    double r;
  };
  const Ball balls[3] = {{onTable + Eigen::Vector3d(-0.18, 0, 0) - 0.06 * up, 0.06},
                         {onTable + Eigen::Vector3d(0.05, -0.08, 0.05) - 0.04 * up, 0.04},
                         {onTable + Eigen::Vector3d(0.2, 0.1, -0.05) - 0.09 * up, 0.09}};
  // An axis-aligned box in the table's frame: centre, half sizes along (x, table-y, up).
  const Eigen::Vector3d ex(1, 0, 0), ey = up.cross(ex).normalized();
  const Eigen::Vector3d boxC = onTable + Eigen::Vector3d(-0.05, 0.15, -0.1) - 0.05 * up;
  const double half[3] = {0.06, 0.04, 0.05};
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const Eigen::Vector3d ray((x - camera.intrinsics().cx) / camera.intrinsics().fx, (y - camera.intrinsics().cy) / camera.intrinsics().fy, 1);
      double t = d / n.dot(ray);
      int label = t > 0 ? 1 : 0;
      if (!(t > 0)) t = INFINITY;
      for (const Ball& b : balls) {
        // |t ray - c|^2 = r^2
        const double A = ray.squaredNorm(), B = -2 * ray.dot(b.c), C = b.c.squaredNorm() - b.r * b.r, disc = B * B - 4 * A * C;
        if (disc < 0) continue;
        const double tb = (-B - std::sqrt(disc)) / (2 * A);
        if (tb > 0 && tb < t) t = tb, label = 2;
      }
      {  // slab test in the box's frame
        const Eigen::Vector3d axes[3] = {ex, ey, up};
        double t0 = 0, t1 = INFINITY;
        bool hit = true;
        for (int k = 0; k < 3 && hit; ++k) {
          const double o = -axes[k].dot(boxC), v = axes[k].dot(ray);
          if (std::abs(v) < 1e-12) {
            hit = std::abs(o) <= half[k];
            continue;
          }
          double a = (-half[k] - o) / v, b = (half[k] - o) / v;
          if (a > b) std::swap(a, b);
          t0 = std::max(t0, a), t1 = std::min(t1, b);
          hit = t0 <= t1;
        }
        if (hit && t0 > 0 && t0 < t) t = t0, label = 3;
      }
      const Eigen::Vector3d p = t * ray;
      const bool valid = std::isfinite(t) && p.z() < 4;
      const double z = p.z() + (valid ? 0.0015 * p.z() * p.z() * noise(rng) : 0);
      f.depth.at<float>(y, x) = valid ? static_cast<float>(z) : NAN;
      f.amplitude.at<std::uint16_t>(y, x) = valid ? 2000 : 0;
      f.groundTruth.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>(valid ? label : 0);
      // Stripes and checks of a few centimetres, a different hue per surface.
      const int check = (static_cast<int>(std::floor(p.x() / 0.03)) + static_cast<int>(std::floor(p.y() / 0.03))) & 1;
      const unsigned char v = static_cast<unsigned char>(valid ? 80 + 120 * check : 0);
      f.colour[0].at<cv::Vec3b>(y, x) = label == 1 ? cv::Vec3b(v, 120, 60) : label == 2 ? cv::Vec3b(40, 60, v) : cv::Vec3b(60, v, 200);
    }
  return f;
}

/// The rig of analyticFrame: the ToF camera alone (colour registered onto it).
inline Rig analyticRig(const CameraModel& camera) {
  Rig rig;
  rig.tof = camera;
  return rig;
}

}  // namespace tof::test
