#include "core/objects/pcl_segmentation.h"

#include <cmath>

#include "core/error/errors.h"
#include "core/geometry/detail/pcl_peers.h"

namespace tof::objects {
namespace {

Plane planeFromCoefficients(const float c[4], int inliers) {
  Plane p;
  const Eigen::Vector3f n(c[0], c[1], c[2]);
  const float len = n.norm();
  if (!(len > 0) || !std::isfinite(c[3]) || inliers <= 0) return p;
  p.normal = n / len;
  p.d = c[3] / len;
  if (p.d < 0) p.normal = -p.normal, p.d = -p.d;
  p.inliers = inliers;
  return p;
}

void checkCloud(const cv::Mat& points) {
  if (points.type() != CV_32FC3 || points.empty()) throw InvalidArgumentError("PCL segmentation needs an organized CV_32FC3 cloud");
}

}  // namespace

Plane pclRansacPlane(const cv::Mat& points, const SegmentationSettings& st, std::string& why) {
  checkCloud(points);
  float c[4] = {0, 0, 0, 0};
  int inliers = 0;
  geometry::detail::pclPeers().sacPlane(points, st.planeSampleStep, st.planeTolerance, st.planeIterations, c, inliers);
  Plane p = planeFromCoefficients(c, inliers);
  if (!p.found()) why = "no plane found: PCL's SACSegmentation returned no model";
  return p;
}

PclOrganizedResult pclOrganizedSegmentation(const cv::Mat& points, const PclOrganizedSettings& s) {
  checkCloud(points);
  geometry::detail::PclOrganizedParams prm;
  prm.normalSmoothing = s.normalSmoothing;
  prm.maxDepthChange = s.maxDepthChange;
  prm.minPlaneInliers = s.minPlaneInliers;
  prm.angularThresholdDeg = s.angularThresholdDeg;
  prm.planeDistance = s.planeDistance;
  prm.clusterDistance = s.clusterDistance;
  prm.minClusterPoints = s.minClusterPoints;
  geometry::detail::PclOrganizedOutput out;
  geometry::detail::pclPeers().organizedSegmentation(points, prm, out);
  PclOrganizedResult r;
  r.plane = planeFromCoefficients(out.plane, out.planeInliers);
  r.planes = out.planes;
  r.labels = out.labels;
  r.clusters = out.clusters;
  r.normalsMs = out.normalsMs, r.planesMs = out.planesMs, r.clustersMs = out.clustersMs;
  return r;
}

}  // namespace tof::objects
