#pragma once
// Whole objects in one frame (seeds 001 and 002): the table plane (RANSAC or the first seed's 3D
// randomized Hough transform), the points in a height band above it, split into objects by
// connected components on a grid of the plane (seed 001) or on the depth grid (PCL's organized
// connected components, Euclidean distance between neighbours); or the second seed's closest
// point method (depth threshold from the nearest valid point, tray distance, marker-controlled
// watershed on depth). Each object gets its mask, cloud, principal axes, oriented box and its
// crop of the full-resolution colour image through the rig's calibration.
#include <cstdint>
#include <string>

#include "core/camera/rig.h"
#include "core/io/frame.h"
#include "core/objects/object.h"
#include "core/task/progress.h"

namespace tof::objects {

enum class PlaneMethod {
  Ransac,  ///< random three-point hypotheses scored by inlier count, the best refined by least squares
  Rhough,  ///< seed 001's 3DRHT: three random points vote in a (theta, phi, rho) accumulator, the peak refined
  PclRansac,  ///< PCL's SACSegmentation (RANSAC, SACMODEL_PLANE) through the PCL module, the peer
};

enum class ComponentMethod {
  PlaneGrid,            ///< seed 001: points above the table projected onto it, 8-connected cells of a plane grid
  OrganizedComponents,  ///< 4-connected depth pixels whose 3D points are closer than `neighbourDistance`
  ClosestPoint,         ///< seed 002: nearest valid depth + foreground band / tray distance markers, watershed on depth
};

std::string planeMethodName(PlaneMethod m);          ///< "ransac", "rht", "pcl-ransac"
PlaneMethod parsePlaneMethod(const std::string& s);  ///< throws InvalidArgumentError naming the choices
std::string componentMethodName(ComponentMethod m);  ///< "plane-grid", "organized", "closest-point"
ComponentMethod parseComponentMethod(const std::string& s);

struct SegmentationSettings {
  PlaneMethod plane = PlaneMethod::Ransac;
  /// Inlier distance of the plane fit and of the table's points (metres).
  double planeTolerance = 0.012;
  int planeIterations = 300;        ///< RANSAC hypotheses / 3DRHT triples are 20x this at most
  int planeSampleStep = 4;          ///< the fit looks at every n-th pixel of every n-th row
  double minPlaneFraction = 0.10;   ///< of the sampled valid points: less is "no plane found"
  /// Up to this many planes are fitted one after the other (each to what the earlier left); the
  /// table is the largest of those whose normal lies within 20 degrees of the most up-facing
  /// one's, "up" being `upHint` in the depth camera's frame (y points down in an upright camera).
  /// A zero hint: the largest plane.
  int maxPlanes = 3;
  Eigen::Vector3f upHint{0.0f, -1.0f, 0.0f};
  /// Objects: points at heights [bandMin, bandMax] above the plane (metres), whose foot lies on
  /// the table (inside the convex hull of the table's points on the plane).
  double bandMin = 0.012, bandMax = 0.50;
  /// Objects larger than maxObjectSize or smaller than minObjectSize across (metres: the longest
  /// side of the oriented box, 2 x the largest halfExtent) are dropped: a table-top object fits in
  /// the height band's 50 cm, the wall behind the table or its window sill does not (0: no limit).
  double minObjectSize = 0.0, maxObjectSize = 0.50;
  ComponentMethod components = ComponentMethod::PlaneGrid;
  double cellSize = 0.01;           ///< PlaneGrid: the plane grid's cell (metres)
  double neighbourDistance = 0.02;  ///< OrganizedComponents: largest 3D step between 4-neighbours (metres)
  /// ClosestPoint: foreground = depth within `foregroundBand` of the nearest valid depth,
  /// background = farther than nearest + `trayDistance` (or invalid), the rest unknown.
  double foregroundBand = 0.03, trayDistance = 0.25;
  int minPoints = 50;               ///< smaller components are dropped
  /// An object is flagged merged when its points split, by 3D distance between depth-grid
  /// neighbours (neighbourDistance), into two parts of at least max(minPoints, 10%) points each,
  /// or when its mask fills less than `mergedSolidity` of its convex hull.
  double mergedSolidity = 0.70;
  bool colourCrops = true;          ///< fill colourBox / colourCrop / colourMask
  int colourCamera = 0;             ///< which of the rig's colour cameras
  int colourMargin = 4;             ///< colour pixels added around the projected points' box
  std::uint64_t seed = 1;           ///< RANSAC / 3DRHT sampling (same seed, same result)

  /// Throws InvalidArgumentError naming the setting and its allowed range.
  void validate() const;
};

/// The objects of one frame, over the organized cloud of its depth (rig.tof). Nothing found is an
/// outcome (FrameObjects::note says why), never an exception; bad settings or a depth image that
/// does not match the rig throw InvalidArgumentError.
FrameObjects segmentObjects(const io::Frame& frame, const Rig& rig, const SegmentationSettings& settings,
                            const JobControl& job = {});

/// The same on an organized cloud (CV_32FC3, NaN invalid) already made from the frame's depth.
FrameObjects segmentCloud(const cv::Mat& points, const io::Frame& frame, const Rig& rig, const SegmentationSettings& settings,
                          const JobControl& job = {});

}  // namespace tof::objects
