#include "core/objects/segmentation.h"

#include <cmath>
#include <cstdio>

#include "core/error/errors.h"
#include "core/geometry/point_cloud.h"
#include "core/objects/components.h"
#include "core/objects/object_builder.h"
#include "core/objects/pcl_segmentation.h"
#include "core/objects/plane_fit.h"
#include "core/objects/table_region.h"

namespace tof::objects {

std::string planeMethodName(PlaneMethod m) {
  switch (m) {
    case PlaneMethod::Ransac: return "ransac";
    case PlaneMethod::Rhough: return "rht";
    case PlaneMethod::PclRansac: return "pcl-ransac";
  }
  return "?";
}

PlaneMethod parsePlaneMethod(const std::string& s) {
  if (s == "ransac") return PlaneMethod::Ransac;
  if (s == "rht" || s == "3drht") return PlaneMethod::Rhough;
  if (s == "pcl-ransac") return PlaneMethod::PclRansac;
  throw InvalidArgumentError("unknown plane method '" + s + "' (ransac, rht or pcl-ransac)");
}

std::string componentMethodName(ComponentMethod m) {
  switch (m) {
    case ComponentMethod::PlaneGrid: return "plane-grid";
    case ComponentMethod::OrganizedComponents: return "organized";
    case ComponentMethod::ClosestPoint: return "closest-point";
  }
  return "?";
}

ComponentMethod parseComponentMethod(const std::string& s) {
  for (ComponentMethod m : {ComponentMethod::PlaneGrid, ComponentMethod::OrganizedComponents, ComponentMethod::ClosestPoint})
    if (componentMethodName(m) == s) return m;
  throw InvalidArgumentError("unknown component method '" + s + "' (plane-grid, organized or closest-point)");
}

void SegmentationSettings::validate() const {
  auto range = [](const char* name, double v, double lo, double hi, const char* unit) {
    if (!(v >= lo && v <= hi)) {
      char buf[256];
      std::snprintf(buf, sizeof buf, "segmentation setting %s is %g; it must lie within %g..%g%s", name, v, lo, hi, unit);
      throw InvalidArgumentError(buf);
    }
  };
  range("planeTolerance", planeTolerance, 0.0005, 0.2, " m");
  range("planeIterations", planeIterations, 10, 100000, "");
  range("planeSampleStep", planeSampleStep, 1, 32, " pixels");
  range("minPlaneFraction", minPlaneFraction, 0.001, 1, "");
  range("maxPlanes", maxPlanes, 1, 10, "");
  if (!upHint.allFinite()) throw InvalidArgumentError("segmentation setting upHint must be finite (zero: no hint)");
  range("bandMin", bandMin, 0, 5, " m");
  range("bandMax", bandMax, 0.001, 5, " m");
  if (!(bandMax > bandMin))
    throw InvalidArgumentError("segmentation setting bandMax (" + std::to_string(bandMax) + " m) must be above bandMin (" +
                               std::to_string(bandMin) + " m)");
  range("minObjectSize", minObjectSize, 0, 100, " m");
  range("maxObjectSize", maxObjectSize, 0, 100, " m (0: no limit)");
  if (maxObjectSize > 0 && !(maxObjectSize > minObjectSize))
    throw InvalidArgumentError("segmentation setting maxObjectSize (" + std::to_string(maxObjectSize) + " m) must be above minObjectSize (" +
                               std::to_string(minObjectSize) + " m), or 0 for no limit");
  range("cellSize", cellSize, 0.001, 0.5, " m");
  range("neighbourDistance", neighbourDistance, 0.0005, 1, " m");
  range("foregroundBand", foregroundBand, 0.001, 5, " m");
  range("trayDistance", trayDistance, 0.002, 20, " m");
  if (!(trayDistance > foregroundBand))
    throw InvalidArgumentError("segmentation setting trayDistance (" + std::to_string(trayDistance) +
                               " m) must be beyond foregroundBand (" + std::to_string(foregroundBand) + " m)");
  range("minPoints", minPoints, 3, 1e7, " points");
  range("mergedSolidity", mergedSolidity, 0, 1, "");
  range("colourCamera", colourCamera, 0, 16, "");
  range("colourMargin", colourMargin, 0, 1000, " pixels");
}

FrameObjects segmentCloud(const cv::Mat& points, const io::Frame& frame, const Rig& rig, const SegmentationSettings& st,
                          const JobControl& job) {
  st.validate();
  if (points.type() != CV_32FC3 || points.empty())
    throw InvalidArgumentError("segmentation needs an organized CV_32FC3 cloud");
  job.checkCancelled();
  FrameObjects out;
  cv::Mat labels;
  if (st.components == ComponentMethod::ClosestPoint) {
    closestPointComponents(points, st, labels, out.note);
  } else {
    std::string why;
    Plane plane = st.plane == PlaneMethod::PclRansac ? pclRansacPlane(points, st, why) : fitPlane(points, st, why);
    job.checkCancelled();
    if (!plane.found()) {
      out.note = why;
      out.labels = cv::Mat::zeros(points.size(), CV_16UC1);
      return out;
    }
    const TableRegion region = findTableRegion(points, plane, st);
    plane.inliers = region.inliers;
    plane.rmsResidual = region.rmsResidual;
    out.plane = plane;
    if (region.candidates == 0) {
      char buf[240];
      std::snprintf(buf, sizeof buf, "nothing on the table: no point %.3f..%.3f m above the plane over the table (%d in the band elsewhere)",
                    st.bandMin, st.bandMax, region.inBand);
      out.note = buf;
      out.labels = cv::Mat::zeros(points.size(), CV_16UC1);
      return out;
    }
    if (st.components == ComponentMethod::PlaneGrid)
      planeGridComponents(region, labels);
    else
      organizedComponents(points, region.candidate, st.neighbourDistance, labels);
  }
  job.checkCancelled();
  buildObjects(points, labels, frame, rig, st, out);
  if (out.objects.empty() && out.note.empty()) out.note = "no object found";
  return out;
}

FrameObjects segmentObjects(const io::Frame& frame, const Rig& rig, const SegmentationSettings& st, const JobControl& job) {
  st.validate();
  if (frame.depth.empty()) throw InvalidArgumentError("segmentation: the frame has no depth image");
  if (frame.depth.type() != CV_32FC1)
    throw InvalidArgumentError("segmentation: the frame's depth must be CV_32FC1 metres");
  if (frame.depth.cols != rig.tof.width() || frame.depth.rows != rig.tof.height())
    throw InvalidArgumentError("segmentation: the depth image is " + std::to_string(frame.depth.cols) + "x" +
                               std::to_string(frame.depth.rows) + " but the rig's depth camera '" + rig.tof.name() + "' is " +
                               std::to_string(rig.tof.width()) + "x" + std::to_string(rig.tof.height()));
  return segmentCloud(geometry::backProject(frame.depth, rig.tof), frame, rig, st, job);
}

}  // namespace tof::objects
