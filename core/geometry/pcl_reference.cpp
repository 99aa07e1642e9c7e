#include "core/geometry/pcl_reference.h"

#include <tbb/info.h>

#include <limits>

#include "core/error/errors.h"
#include "core/geometry/detail/pcl_peers.h"

namespace tof::geometry {

cv::Mat pclNormals(const cv::Mat& points, PclNormalMethod method, double radius, float windowPixels) {
  if (points.type() != CV_32FC3) throw InvalidArgumentError("PCL normals need an organized CV_32FC3 cloud");
  cv::Mat out(points.size(), CV_32FC3, cv::Scalar::all(std::numeric_limits<float>::quiet_NaN()));
  detail::pclPeers().normals(points, method == PclNormalMethod::KdTreeRadius ? 0 : 1, radius, windowPixels,
                             static_cast<unsigned>(tbb::info::default_concurrency()), out);
  return out;
}

}  // namespace tof::geometry
