#pragma once
// PCL's own normal estimators on the same organized clouds, as the reference (and the peer in
// benchmarks) for computeSurface: kd-tree radius search with PCA (NormalEstimationOMP) and
// integral-image normals (IntegralImageNormalEstimation, average 3D gradient).
#include <opencv2/core/mat.hpp>

namespace tof::geometry {

enum class PclNormalMethod { KdTreeRadius, IntegralImage };

/// Normals (CV_32FC3, towards the viewpoint, NaN where PCL gives none) of an organized cloud.
/// `radius` is metres for KdTreeRadius; IntegralImage uses a fixed `windowPixels` smoothing size.
cv::Mat pclNormals(const cv::Mat& points, PclNormalMethod method, double radius, float windowPixels = 10.0f);

}  // namespace tof::geometry
