#pragma once
// Core-internal: the interface between tof_core and its PCL peers module (libtof_pcl_peers.so,
// built from pcl_peers_module.cpp). PCL's features, search and kd-tree libraries cost every
// program start about as much again as the rest of core together, and only the reference
// computations (tests, tofcli bench) use them, so they live in a module that is loaded with
// dlopen on the first call. Inputs are checked by the callers in core; the module only computes.
#include <opencv2/core/mat.hpp>

namespace tof::detail {

struct PclPeers {
  static constexpr int kVersion = 1;
  int version = kVersion;
  /// PCL's FPFHEstimationOMP on the grid's valid points; `out` is pre-filled (NaN rows).
  void (*fpfh)(const cv::Mat& points, const cv::Mat& normals, double radius, int step, unsigned threads, cv::Mat& out) = nullptr;
  /// PCL's normals: method 0 = NormalEstimationOMP (kd-tree radius), 1 = integral images.
  void (*normals)(const cv::Mat& points, int method, double radius, float windowPixels, unsigned threads, cv::Mat& out) = nullptr;
};

/// The module's table, loaded on first use. Throws tof::Error saying where it looked.
const PclPeers& pclPeers();

}  // namespace tof::detail

/// The module's one exported symbol.
extern "C" const tof::detail::PclPeers* tof_pcl_peers_v1();
