// libtof_pcl_peers.so: PCL itself, as the reference for core's FPFH and normals. Loaded by
// core/geometry/detail/pcl_peers_loader.cpp on demand (see pcl_peers.h).
#include <pcl/features/fpfh_omp.h>
#include <pcl/features/integral_image_normal.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <cmath>
#include <vector>

#include "core/geometry/detail/pcl_peers.h"

namespace {

constexpr int kBins = 33;

void fpfh(const cv::Mat& points, const cv::Mat& normals, double radius, int step, unsigned threads, cv::Mat& out) {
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
  if (cloud->empty()) return;
  pcl::FPFHEstimationOMP<pcl::PointXYZ, pcl::Normal, pcl::FPFHSignature33> est(threads);
  est.setInputCloud(cloud);
  est.setInputNormals(cloudNormals);
  est.setSearchMethod(pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>));
  est.setRadiusSearch(radius);
  pcl::PointCloud<pcl::FPFHSignature33> hist;
  est.compute(hist);
  for (size_t i = 0; i < hist.size(); ++i) {
    float* row = out.ptr<float>(gridIndex[i]);
    bool finite = true;
    for (int k = 0; k < kBins; ++k) finite = finite && std::isfinite(hist[i].histogram[k]);
    if (finite)
      for (int k = 0; k < kBins; ++k) row[k] = hist[i].histogram[k];
  }
}

void normals(const cv::Mat& points, int method, double radius, float windowPixels, unsigned threads, cv::Mat& out) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->width = static_cast<std::uint32_t>(points.cols);
  cloud->height = static_cast<std::uint32_t>(points.rows);
  cloud->is_dense = false;
  cloud->resize(static_cast<size_t>(points.cols) * static_cast<size_t>(points.rows));
  for (int y = 0; y < points.rows; ++y)
    for (int x = 0; x < points.cols; ++x) {
      const cv::Vec3f p = points.at<cv::Vec3f>(y, x);
      (*cloud)[static_cast<size_t>(y * points.cols + x)] = pcl::PointXYZ(p[0], p[1], p[2]);
    }
  pcl::PointCloud<pcl::Normal> result;
  if (method == 0) {
    pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> ne(threads);
    ne.setInputCloud(cloud);
    ne.setSearchMethod(pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>));
    ne.setRadiusSearch(radius);
    ne.setViewPoint(0, 0, 0);
    ne.compute(result);
  } else {
    pcl::IntegralImageNormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
    ne.setNormalEstimationMethod(ne.AVERAGE_3D_GRADIENT);
    ne.setNormalSmoothingSize(windowPixels);
    ne.setMaxDepthChangeFactor(0.02f);
    ne.setInputCloud(cloud);
    ne.compute(result);
  }
  for (int y = 0; y < points.rows; ++y)
    for (int x = 0; x < points.cols; ++x) {
      const pcl::Normal& n = result[static_cast<size_t>(y * points.cols + x)];
      if (!std::isfinite(n.normal_x) || !std::isfinite(points.at<cv::Vec3f>(y, x)[2])) continue;
      cv::Vec3f v(n.normal_x, n.normal_y, n.normal_z);
      if (v.dot(points.at<cv::Vec3f>(y, x)) > 0) v = -v;
      out.at<cv::Vec3f>(y, x) = v;
    }
}

}  // namespace

extern "C" __attribute__((visibility("default"))) const tof::detail::PclPeers* tof_pcl_peers_v1() {
  static const tof::detail::PclPeers peers = [] {
    tof::detail::PclPeers p;
    p.fpfh = fpfh;
    p.normals = normals;
    return p;
  }();
  return &peers;
}
