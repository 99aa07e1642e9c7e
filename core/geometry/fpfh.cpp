#include "core/geometry/fpfh.h"

#include <pcl/features/fpfh_omp.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <Eigen/Core>

#include <cmath>
#include <string>
#include <vector>

#include "core/error/errors.h"
#include "core/geometry/surface.h"

namespace tof {

cv::Mat computeFpfhPcl(const cv::Mat& points, const cv::Mat& normals, double radius, int step, const JobControl& job) {
  if (points.type() != CV_32FC3 || normals.type() != CV_32FC3 || points.size() != normals.size())
    throw InvalidArgumentError("FPFH needs an organized cloud and normals (CV_32FC3) of one size");
  if (!(radius > 0)) throw InvalidArgumentError("the FPFH radius must be positive");
  if (step < 1) throw InvalidArgumentError("the FPFH grid step must be at least 1");
  const int gw = (points.cols + step - 1) / step, gh = (points.rows + step - 1) / step;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::PointCloud<pcl::Normal>::Ptr cloudNormals(new pcl::PointCloud<pcl::Normal>);
  std::vector<int> gridIndex;  // grid cell of each cloud point
  for (int gy = 0; gy < gh; ++gy)
    for (int gx = 0; gx < gw; ++gx) {
      const cv::Vec3f p = points.at<cv::Vec3f>(gy * step, gx * step);
      const cv::Vec3f n = normals.at<cv::Vec3f>(gy * step, gx * step);
      if (!std::isfinite(p[2]) || !std::isfinite(n[0])) continue;
      cloud->push_back(pcl::PointXYZ(p[0], p[1], p[2]));
      pcl::Normal pn;
      pn.normal_x = n[0], pn.normal_y = n[1], pn.normal_z = n[2];
      cloudNormals->push_back(pn);
      gridIndex.push_back(gy * gw + gx);
    }
  cv::Mat out(gh * gw, kFpfhBins, CV_32FC1, cv::Scalar(NAN));
  if (cloud->empty()) return out;
  job.checkCancelled();
  pcl::FPFHEstimationOMP<pcl::PointXYZ, pcl::Normal, pcl::FPFHSignature33> fpfh(
      static_cast<unsigned>(tbb::info::default_concurrency()));
  fpfh.setInputCloud(cloud);
  fpfh.setInputNormals(cloudNormals);
  fpfh.setSearchMethod(pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>));
  fpfh.setRadiusSearch(radius);
  pcl::PointCloud<pcl::FPFHSignature33> hist;
  fpfh.compute(hist);
  for (size_t i = 0; i < hist.size(); ++i) {
    float* row = out.ptr<float>(gridIndex[i]);
    bool finite = true;
    for (int k = 0; k < kFpfhBins; ++k) finite = finite && std::isfinite(hist[i].histogram[k]);
    if (finite)
      for (int k = 0; k < kFpfhBins; ++k) row[k] = hist[i].histogram[k];
  }
  return out;
}

namespace {

constexpr int kBins = 11;

/// PCL's pcl::computePairFeatures (features/src/pfh.cpp), in float as PCL computes it.
bool pairFeatures(const Eigen::Vector3f& p1, const Eigen::Vector3f& n1, const Eigen::Vector3f& p2, const Eigen::Vector3f& n2,
                  float& f1, float& f2, float& f3) {
  Eigen::Vector3f dp2p1 = p2 - p1;
  const float f4 = dp2p1.norm();
  if (f4 == 0.0f) return false;
  Eigen::Vector3f a = n1, b = n2;
  const float angle1 = a.dot(dp2p1) / f4, angle2 = b.dot(dp2p1) / f4;
  if (std::acos(std::abs(angle1)) > std::acos(std::abs(angle2))) {
    a = n2, b = n1;
    dp2p1 *= -1;
    f3 = -angle2;
  } else {
    f3 = angle1;
  }
  Eigen::Vector3f v = dp2p1.cross(a);
  const float vn = v.norm();
  if (vn == 0.0f) return false;
  v /= vn;
  const Eigen::Vector3f w = a.cross(v);
  f2 = v.dot(b);
  f1 = std::atan2(w.dot(b), a.dot(b));
  return true;
}

inline int bin(float v) { return std::clamp(static_cast<int>(std::floor(static_cast<float>(kBins) * v)), 0, kBins - 1); }

}  // namespace

cv::Mat computeFpfh(const cv::Mat& points, const cv::Mat& normals, const CameraModel& camera, double radius, int step,
                    const JobControl& job) {
  if (points.type() != CV_32FC3 || normals.type() != CV_32FC3 || points.size() != normals.size())
    throw InvalidArgumentError("FPFH needs an organized cloud and normals (CV_32FC3) of one size");
  if (!(radius > 0)) throw InvalidArgumentError("the FPFH radius must be positive");
  if (step < 1) throw InvalidArgumentError("the FPFH grid step must be at least 1");
  const int gw = (points.cols + step - 1) / step, gh = (points.rows + step - 1) / step, n = gw * gh;
  // The grid's points and normals, NaN rows where either is missing.
  std::vector<Eigen::Vector3f> p(static_cast<size_t>(n)), nn(static_cast<size_t>(n));
  std::vector<char> ok(static_cast<size_t>(n), 0);
  for (int gy = 0; gy < gh; ++gy)
    for (int gx = 0; gx < gw; ++gx) {
      const cv::Vec3f a = points.at<cv::Vec3f>(gy * step, gx * step), b = normals.at<cv::Vec3f>(gy * step, gx * step);
      const size_t i = static_cast<size_t>(gy * gw + gx);
      p[i] = Eigen::Vector3f(a[0], a[1], a[2]);
      nn[i] = Eigen::Vector3f(b[0], b[1], b[2]);
      ok[i] = std::isfinite(a[2]) && std::isfinite(b[0]);
    }
  const float r2 = static_cast<float>(radius * radius);
  const double fxGrid = camera.intrinsics().fx / step, fyGrid = camera.intrinsics().fy / step;
  // Radius neighbours of every grid point (itself included, as PCL's search returns it).
  std::vector<std::vector<int>> neighbours(static_cast<size_t>(n));
  std::vector<std::vector<float>> dist2(static_cast<size_t>(n));
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 64), [&](const tbb::blocked_range<int>& range) {
    for (int i = range.begin(); i != range.end(); ++i) {
      if (!ok[static_cast<size_t>(i)]) continue;
      const int gx = i % gw, gy = i / gw;
      int hx = 1, hy = 1;
      const Eigen::Vector3f& q = p[static_cast<size_t>(i)];
      sphereWindow(radius, fxGrid, fyGrid, q.x(), q.y(), q.z(), 64, hx, hy);
      auto& nb = neighbours[static_cast<size_t>(i)];
      auto& d2 = dist2[static_cast<size_t>(i)];
      for (int y = std::max(0, gy - hy); y <= std::min(gh - 1, gy + hy); ++y)
        for (int x = std::max(0, gx - hx); x <= std::min(gw - 1, gx + hx); ++x) {
          const int j = y * gw + x;
          if (!ok[static_cast<size_t>(j)]) continue;
          const float d = (p[static_cast<size_t>(j)] - p[static_cast<size_t>(i)]).squaredNorm();
          if (d <= r2) nb.push_back(j), d2.push_back(d);
        }
    }
  });
  job.checkCancelled();
  // SPFH of every point: its three angle histograms over pairs with its neighbours.
  std::vector<float> spfh(static_cast<size_t>(n) * 3 * kBins, 0.0f);
  constexpr float kInvTwoPi = static_cast<float>(1.0 / (2.0 * M_PI));
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 64), [&](const tbb::blocked_range<int>& range) {
    for (int i = range.begin(); i != range.end(); ++i) {
      const auto& nb = neighbours[static_cast<size_t>(i)];
      if (nb.size() < 2) continue;
      float* h = &spfh[static_cast<size_t>(i) * 3 * kBins];
      const float incr = 100.0f / static_cast<float>(nb.size() - 1);
      for (int j : nb) {
        if (j == i) continue;
        float f1, f2, f3;
        if (!pairFeatures(p[static_cast<size_t>(i)], nn[static_cast<size_t>(i)], p[static_cast<size_t>(j)], nn[static_cast<size_t>(j)], f1, f2, f3))
          continue;
        h[bin((f1 + static_cast<float>(M_PI)) * kInvTwoPi)] += incr;
        h[kBins + bin((f2 + 1.0f) * 0.5f)] += incr;
        h[2 * kBins + bin((f3 + 1.0f) * 0.5f)] += incr;
      }
    }
  });
  job.checkCancelled();
  // FPFH: the neighbours' SPFHs weighted by 1 / squared distance (the point itself, at distance
  // 0, is skipped as in PCL), each angle's histogram normalised to sum 100.
  cv::Mat out(n, kFpfhBins, CV_32FC1, cv::Scalar(NAN));
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 64), [&](const tbb::blocked_range<int>& range) {
    for (int i = range.begin(); i != range.end(); ++i) {
      if (!ok[static_cast<size_t>(i)]) continue;
      const auto& nb = neighbours[static_cast<size_t>(i)];
      const auto& d2 = dist2[static_cast<size_t>(i)];
      float acc[kFpfhBins] = {};
      float sum[3] = {0, 0, 0};
      for (size_t k = 0; k < nb.size(); ++k) {
        if (d2[k] == 0.0f) continue;
        const float w = 1.0f / d2[k];
        const float* h = &spfh[static_cast<size_t>(nb[k]) * 3 * kBins];
        for (int b = 0; b < kFpfhBins; ++b) {
          const float v = h[b] * w;
          sum[b / kBins] += v;
          acc[b] += v;
        }
      }
      float* row = out.ptr<float>(i);
      for (int b = 0; b < kFpfhBins; ++b) row[b] = sum[b / kBins] != 0.0f ? acc[b] * (100.0f / sum[b / kBins]) : 0.0f;
    }
  });
  return out;
}

}  // namespace tof
