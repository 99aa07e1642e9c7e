#include "core/geometry/surface.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <string>
#include <vector>

#include "core/error/errors.h"

namespace tof {

void SurfaceSettings::validate() const {
  if (!(radius > 0.0005 && radius < 2))
    throw InvalidArgumentError("the surface radius must be between 0.0005 and 2 m, not " + std::to_string(radius));
  if (minNeighbours < 3) throw InvalidArgumentError("a normal needs at least 3 neighbours");
  if (maxWindowHalf < 1) throw InvalidArgumentError("the maximum window half size must be at least 1 pixel");
}

void rotationOntoSurface(const float n[3], float R[9]) {
  const Eigen::Vector3d from(0, 0, -1), to(n[0], n[1], n[2]);
  const Eigen::Matrix3d m = Eigen::Quaterniond::FromTwoVectors(from, to).toRotationMatrix();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R[r * 3 + c] = static_cast<float>(m(r, c));
}

namespace {

/// Moments of a neighbourhood: count, sums, sums of products (relative to a reference point
/// to keep the arithmetic well conditioned).
struct Moments {
  double n = 0, x = 0, y = 0, z = 0, xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
  void add(double px, double py, double pz) {
    n += 1;
    x += px, y += py, z += pz;
    xx += px * px, xy += px * py, xz += px * pz, yy += py * py, yz += py * pz, zz += pz * pz;
  }
};

void writeGeometry(const Moments& m, const cv::Vec3f& p, int minNeighbours, cv::Vec3f& normal, cv::Vec4f& shape,
                   float* R, int& missing) {
  const float nan = NAN;
  if (m.n < minNeighbours) {
    normal = cv::Vec3f(nan, nan, nan);
    shape = cv::Vec4f(nan, nan, nan, nan);
    std::fill(R, R + 9, nan);
    ++missing;
    return;
  }
  const double mx = m.x / m.n, my = m.y / m.n, mz = m.z / m.n;
  Eigen::Matrix3d C;
  C(0, 0) = m.xx / m.n - mx * mx;
  C(1, 1) = m.yy / m.n - my * my;
  C(2, 2) = m.zz / m.n - mz * mz;
  C(0, 1) = C(1, 0) = m.xy / m.n - mx * my;
  C(0, 2) = C(2, 0) = m.xz / m.n - mx * mz;
  C(1, 2) = C(2, 1) = m.yz / m.n - my * mz;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(C);
  const Eigen::Vector3d ev = es.eigenvalues().cwiseMax(0.0);  // ascending
  Eigen::Vector3d nv = es.eigenvectors().col(0).normalized();
  if (nv.dot(Eigen::Vector3d(p[0], p[1], p[2])) > 0) nv = -nv;  // towards the viewpoint (origin)
  normal = cv::Vec3f(static_cast<float>(nv.x()), static_cast<float>(nv.y()), static_cast<float>(nv.z()));
  const double sum = ev.sum();
  const double c200 = C(0, 0), c020 = C(1, 1), c002 = C(2, 2), c110 = C(0, 1), c101 = C(0, 2), c011 = C(1, 2);
  const double i1 = c200 + c020 + c002;
  const double i2 = c200 * c020 + c020 * c002 + c002 * c200 - c011 * c011 - c101 * c101 - c110 * c110;
  const double i3 = c200 * c020 * c002 + 2 * c011 * c101 * c110 - c011 * c011 * c200 - c101 * c101 * c020 -
                    c110 * c110 * c002;
  shape = cv::Vec4f(static_cast<float>(sum > 0 ? std::abs(ev[0] / sum) : 0.0), static_cast<float>(i1),
                    static_cast<float>(i2), static_cast<float>(i3));
  rotationOntoSurface(normal.val, R);
}

}  // namespace

void sphereWindow(double radius, double fx, double fy, double X, double Y, double Z, int cap, int& halfX, int& halfY) {
  if (!(Z > radius)) {
    halfX = halfY = cap;
    return;
  }
  const double k = radius / (Z - radius);
  halfX = std::clamp(static_cast<int>(std::ceil(fx * k * std::sqrt(1 + (X / Z) * (X / Z)))), 1, cap);
  halfY = std::clamp(static_cast<int>(std::ceil(fy * k * std::sqrt(1 + (Y / Z) * (Y / Z)))), 1, cap);
}

SurfaceGeometry computeSurface(const cv::Mat& points, const CameraModel& camera, const SurfaceSettings& s) {
  s.validate();
  if (points.type() != CV_32FC3) throw InvalidArgumentError("surface geometry needs an organized CV_32FC3 cloud");
  if (points.cols != camera.width() || points.rows != camera.height())
    throw InvalidArgumentError("the cloud (" + std::to_string(points.cols) + "x" + std::to_string(points.rows) +
                               ") does not match camera '" + camera.name() + "'");
  const int W = points.cols, H = points.rows;
  SurfaceGeometry g;
  g.normals.create(H, W, CV_32FC3);
  g.shape.create(H, W, CV_32FC4);
  g.rotation.create(H, W, CV_32FC(9));
  for (cv::Mat* m : {&g.normals, &g.shape, &g.rotation}) m->reshape(1).setTo(NAN);
  const double fx = camera.intrinsics().fx, fy = camera.intrinsics().fy;
  const double r2 = s.radius * s.radius;

  // Integral images of the moments, relative to the cloud's mean point.
  std::vector<std::array<double, 10>> integral;
  cv::Vec3d ref(0, 0, 0);
  {
    int n = 0;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const cv::Vec3f p = points.at<cv::Vec3f>(y, x);
        if (std::isfinite(p[2])) ref += cv::Vec3d(p[0], p[1], p[2]), ++n;
      }
    if (n > 0) ref /= n;
  }
  if (s.neighbourhood == Neighbourhood::IntegralImage) {
    integral.assign(static_cast<size_t>((W + 1) * (H + 1)), {});
    for (int y = 0; y < H; ++y) {
      std::array<double, 10> rowSum{};
      for (int x = 0; x < W; ++x) {
        const cv::Vec3f p = points.at<cv::Vec3f>(y, x);
        if (std::isfinite(p[2])) {
          const double px = p[0] - ref[0], py = p[1] - ref[1], pz = p[2] - ref[2];
          const double v[10] = {1, px, py, pz, px * px, px * py, px * pz, py * py, py * pz, pz * pz};
          for (int k = 0; k < 10; ++k) rowSum[static_cast<size_t>(k)] += v[k];
        }
        auto& cell = integral[static_cast<size_t>((y + 1) * (W + 1) + x + 1)];
        const auto& above = integral[static_cast<size_t>(y * (W + 1) + x + 1)];
        for (size_t k = 0; k < 10; ++k) cell[k] = above[k] + rowSum[k];
      }
    }
  }

  std::atomic<int> missing{0};
  tbb::parallel_for(tbb::blocked_range<int>(0, H, 4), [&](const tbb::blocked_range<int>& rows) {
    int localMissing = 0;
    for (int y = rows.begin(); y != rows.end(); ++y)
      for (int x = 0; x < W; ++x) {
        const cv::Vec3f p = points.at<cv::Vec3f>(y, x);
        if (!std::isfinite(p[2])) continue;
        int hx = 1, hy = 1;
        sphereWindow(s.radius, fx, fy, p[0], p[1], p[2], s.maxWindowHalf, hx, hy);
        const int x0 = std::max(0, x - hx), x1 = std::min(W - 1, x + hx), y0 = std::max(0, y - hy), y1 = std::min(H - 1, y + hy);
        Moments m;
        if (s.neighbourhood == Neighbourhood::IntegralImage) {
          const auto& a = integral[static_cast<size_t>(y0 * (W + 1) + x0)];
          const auto& b = integral[static_cast<size_t>(y0 * (W + 1) + x1 + 1)];
          const auto& c = integral[static_cast<size_t>((y1 + 1) * (W + 1) + x0)];
          const auto& d = integral[static_cast<size_t>((y1 + 1) * (W + 1) + x1 + 1)];
          double v[10];
          for (size_t k = 0; k < 10; ++k) v[k] = d[k] - b[k] - c[k] + a[k];
          m = Moments{v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9]};
        } else {
          for (int yy = y0; yy <= y1; ++yy) {
            const auto* row = points.ptr<cv::Vec3f>(yy);
            for (int xx = x0; xx <= x1; ++xx) {
              const cv::Vec3f q = row[xx];
              const float dx = q[0] - p[0], dy = q[1] - p[1], dz = q[2] - p[2];
              if (dx * dx + dy * dy + dz * dz < r2)  // false for NaN
                m.add(q[0] - ref[0], q[1] - ref[1], q[2] - ref[2]);
            }
          }
        }
        writeGeometry(m, p, s.minNeighbours, g.normals.at<cv::Vec3f>(y, x), g.shape.at<cv::Vec4f>(y, x),
                      g.rotation.ptr<float>(y) + 9 * x, localMissing);
      }
    missing += localMissing;
  });
  g.withoutNormal = missing;
  return g;
}

double medianNormalAngleDeg(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != CV_32FC3 || b.type() != CV_32FC3)
    throw InvalidArgumentError("normal maps to compare must both be CV_32FC3 of one size");
  std::vector<double> angles;
  for (int y = 0; y < a.rows; ++y)
    for (int x = 0; x < a.cols; ++x) {
      const cv::Vec3f u = a.at<cv::Vec3f>(y, x), v = b.at<cv::Vec3f>(y, x);
      if (!std::isfinite(u[0]) || !std::isfinite(v[0])) continue;
      angles.push_back(std::acos(std::clamp(static_cast<double>(u.dot(v)), -1.0, 1.0)) * 180.0 / M_PI);
    }
  if (angles.empty()) throw InvalidArgumentError("no pixel has a normal in both maps");
  auto mid = angles.begin() + static_cast<std::ptrdiff_t>(angles.size() / 2);
  std::nth_element(angles.begin(), mid, angles.end());
  return *mid;
}

}  // namespace tof
