#pragma once
// Core-internal: the interface between tof_core and its PCL peers module (libtof_pcl_peers.so,
// built from pcl_peers_module.cpp). PCL's features, search and kd-tree libraries cost every
// program start about as much again as the rest of core together, and only the reference
// computations (tests, tofcli bench) use them, so they live in a module that is loaded with
// dlopen on the first call. Inputs are checked by the callers in core; the module only computes.
#include <opencv2/core/mat.hpp>

namespace tof::geometry::detail {

/// PCL's organized segmentation pipeline, as its organized_segmentation_demo runs it.
struct PclOrganizedParams {
  float normalSmoothing = 20.0f, maxDepthChange = 0.01f;  ///< IntegralImageNormalEstimation (COVARIANCE_MATRIX)
  unsigned minPlaneInliers = 10000;                       ///< OrganizedMultiPlaneSegmentation
  double angularThresholdDeg = 3.0, planeDistance = 0.02;
  float clusterDistance = 0.01f;                          ///< EuclideanClusterComparator, not depth dependent
  unsigned minClusterPoints = 1000;
};

struct PclOrganizedOutput {
  cv::Mat labels;        ///< CV_32SC1, 1..clusters, 0 elsewhere
  int clusters = 0;
  float plane[4] = {0, 0, 0, 0};  ///< the largest plane's a b c d (a x + b y + c z + d = 0), zeros if none
  int planeInliers = 0, planes = 0;
  double normalsMs = 0, planesMs = 0, clustersMs = 0;
};

struct PclPeers {
  static constexpr int kVersion = 2;
  int version = kVersion;
  /// PCL's FPFHEstimationOMP on the grid's valid points; `out` is pre-filled (NaN rows).
  void (*fpfh)(const cv::Mat& points, const cv::Mat& normals, double radius, int step, unsigned threads, cv::Mat& out) = nullptr;
  /// PCL's normals: method 0 = NormalEstimationOMP (kd-tree radius), 1 = integral images.
  void (*normals)(const cv::Mat& points, int method, double radius, float windowPixels, unsigned threads, cv::Mat& out) = nullptr;
  /// PCL's SACSegmentation (SACMODEL_PLANE, SAC_RANSAC, coefficients optimised) on every `step`-th
  /// pixel's valid point: a b c d and the inlier count (0: none found).
  void (*sacPlane)(const cv::Mat& points, int step, double tolerance, int iterations, float coeffs[4], int& inliers) = nullptr;
  /// OrganizedMultiPlaneSegmentation + OrganizedConnectedComponentSegmentation (EuclideanClusterComparator
  /// with the planes' labels excluded) on the organized cloud.
  void (*organizedSegmentation)(const cv::Mat& points, const PclOrganizedParams& params, PclOrganizedOutput& out) = nullptr;
};

/// The module's table, loaded on first use. Throws tof::Error saying where it looked.
const PclPeers& pclPeers();

}  // namespace tof::geometry::detail

/// The module's one exported symbol.
extern "C" const tof::geometry::detail::PclPeers* tof_pcl_peers_v1();
