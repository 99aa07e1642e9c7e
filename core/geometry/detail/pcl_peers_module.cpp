// libtof_pcl_peers.so: PCL itself, as the reference for core's FPFH, normals and object segmentation. Loaded by
// core/geometry/detail/pcl_peers_loader.cpp on demand (see pcl_peers.h).
#include <pcl/features/fpfh_omp.h>
#include <pcl/features/integral_image_normal.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/euclidean_cluster_comparator.h>
#include <pcl/segmentation/organized_connected_component_segmentation.h>
#include <pcl/segmentation/organized_multi_plane_segmentation.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <chrono>
#include <set>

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

pcl::PointCloud<pcl::PointXYZ>::Ptr organizedCloud(const cv::Mat& points) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->width = static_cast<std::uint32_t>(points.cols);
  cloud->height = static_cast<std::uint32_t>(points.rows);
  cloud->is_dense = false;
  cloud->resize(static_cast<size_t>(points.cols) * static_cast<size_t>(points.rows));
  for (int y = 0; y < points.rows; ++y) {
    const auto* row = points.ptr<cv::Vec3f>(y);
    for (int x = 0; x < points.cols; ++x) (*cloud)[static_cast<size_t>(y * points.cols + x)] = pcl::PointXYZ(row[x][0], row[x][1], row[x][2]);
  }
  return cloud;
}

void sacPlane(const cv::Mat& points, int step, double tolerance, int iterations, float coeffs[4], int& inliers) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (int y = 0; y < points.rows; y += step) {
    const auto* row = points.ptr<cv::Vec3f>(y);
    for (int x = 0; x < points.cols; x += step)
      if (std::isfinite(row[x][2])) cloud->push_back(pcl::PointXYZ(row[x][0], row[x][1], row[x][2]));
  }
  inliers = 0;
  if (cloud->size() < 3) return;
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setOptimizeCoefficients(true);
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(tolerance);
  seg.setMaxIterations(iterations);
  seg.setInputCloud(cloud);
  pcl::PointIndices indices;
  pcl::ModelCoefficients model;
  seg.segment(indices, model);
  if (model.values.size() != 4) return;
  for (int k = 0; k < 4; ++k) coeffs[k] = model.values[static_cast<size_t>(k)];
  inliers = static_cast<int>(indices.indices.size());
}

double msSince(std::chrono::steady_clock::time_point t0) {
  return 1000 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void organizedSegmentation(const cv::Mat& points, const tof::geometry::detail::PclOrganizedParams& prm, tof::geometry::detail::PclOrganizedOutput& out) {
  const pcl::PointCloud<pcl::PointXYZ>::Ptr cloud = organizedCloud(points);
  auto t0 = std::chrono::steady_clock::now();
  pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
  pcl::IntegralImageNormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setNormalEstimationMethod(ne.COVARIANCE_MATRIX);
  ne.setMaxDepthChangeFactor(prm.maxDepthChange);
  ne.setNormalSmoothingSize(prm.normalSmoothing);
  ne.setInputCloud(cloud);
  ne.compute(*normals);
  out.normalsMs = msSince(t0);

  t0 = std::chrono::steady_clock::now();
  pcl::OrganizedMultiPlaneSegmentation<pcl::PointXYZ, pcl::Normal, pcl::Label> mps;
  mps.setMinInliers(prm.minPlaneInliers);
  mps.setAngularThreshold(prm.angularThresholdDeg * M_PI / 180.0);
  mps.setDistanceThreshold(prm.planeDistance);
  mps.setInputNormals(normals);
  mps.setInputCloud(cloud);
  std::vector<pcl::PlanarRegion<pcl::PointXYZ>, Eigen::aligned_allocator<pcl::PlanarRegion<pcl::PointXYZ>>> regions;
  std::vector<pcl::ModelCoefficients> coefficients;
  std::vector<pcl::PointIndices> inlierIndices, labelIndices, boundaryIndices;
  pcl::PointCloud<pcl::Label>::Ptr labels(new pcl::PointCloud<pcl::Label>);
  mps.segmentAndRefine(regions, coefficients, inlierIndices, labels, labelIndices, boundaryIndices);
  out.planesMs = msSince(t0);
  out.planes = static_cast<int>(coefficients.size());
  for (size_t i = 0; i < coefficients.size() && i < inlierIndices.size(); ++i)
    if (static_cast<int>(inlierIndices[i].indices.size()) > out.planeInliers && coefficients[i].values.size() == 4) {
      out.planeInliers = static_cast<int>(inlierIndices[i].indices.size());
      for (int k = 0; k < 4; ++k) out.plane[k] = coefficients[i].values[static_cast<size_t>(k)];
    }

  t0 = std::chrono::steady_clock::now();
  out.labels = cv::Mat::zeros(points.size(), CV_32SC1);
  if (!regions.empty()) {
    // As the demo: the planes' labels (regions of more than minPlaneInliers) are excluded, the
    // rest clustered by Euclidean distance between grid neighbours.
    pcl::EuclideanClusterComparator<pcl::PointXYZ, pcl::Label>::ExcludeLabelSetPtr planeLabels(
        new pcl::EuclideanClusterComparator<pcl::PointXYZ, pcl::Label>::ExcludeLabelSet);
    for (size_t i = 0; i < labelIndices.size(); ++i)
      if (labelIndices[i].indices.size() > prm.minPlaneInliers) planeLabels->insert(static_cast<std::uint32_t>(i));
    pcl::EuclideanClusterComparator<pcl::PointXYZ, pcl::Label>::Ptr comparator(new pcl::EuclideanClusterComparator<pcl::PointXYZ, pcl::Label>);
    comparator->setInputCloud(cloud);
    comparator->setLabels(labels);
    comparator->setExcludeLabels(planeLabels);
    comparator->setDistanceThreshold(prm.clusterDistance, false);
    pcl::PointCloud<pcl::Label> clusterLabels;
    std::vector<pcl::PointIndices> clusterIndices;
    pcl::OrganizedConnectedComponentSegmentation<pcl::PointXYZ, pcl::Label> segmentation(comparator);
    segmentation.setInputCloud(cloud);
    segmentation.segment(clusterLabels, clusterIndices);
    for (const auto& c : clusterIndices) {
      if (c.indices.size() < prm.minClusterPoints) continue;
      ++out.clusters;
      for (int i : c.indices) out.labels.at<int>(i / points.cols, i % points.cols) = out.clusters;
    }
  }
  out.clustersMs = msSince(t0);
}

}  // namespace

extern "C" __attribute__((visibility("default"))) const tof::geometry::detail::PclPeers* tof_pcl_peers_v1() {
  static const tof::geometry::detail::PclPeers peers = [] {
    tof::geometry::detail::PclPeers p;
    p.fpfh = fpfh;
    p.normals = normals;
    p.sacPlane = sacPlane;
    p.organizedSegmentation = organizedSegmentation;
    return p;
  }();
  return &peers;
}
