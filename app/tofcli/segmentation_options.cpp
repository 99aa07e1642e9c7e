#include "app/tofcli/segmentation_options.h"

namespace tofcli {

void addSegmentationOptions(CLI::App* c, SegmentationArgs& a, bool withSeed) {
  const tof::objects::SegmentationSettings defaults;
  c->add_option("--plane", a.plane, "Table plane: ransac, rht (seed 001's 3D randomized Hough transform) or pcl-ransac (PCL's SACSegmentation)")
      ->check(CLI::IsMember({"ransac", "rht", "pcl-ransac"}))
      ->capture_default_str();
  c->add_option("--components", a.components,
                "plane-grid (seed 001: connected cells of the table plane), organized (connected depth pixels, 3D distance) or "
                "closest-point (seed 002: nearest depth + tray distance markers, watershed)")
      ->check(CLI::IsMember({"plane-grid", "organized", "closest-point"}))
      ->capture_default_str();
  c->add_option("--band-min", a.bandMin, "Lowest object point above the plane, metres (default " + std::to_string(defaults.bandMin) + ")");
  c->add_option("--band-max", a.bandMax, "Highest object point above the plane, metres (default " + std::to_string(defaults.bandMax) + ")");
  c->add_option("--tray", a.tray, "closest-point: the tray distance T beyond the nearest depth, metres (default " +
                                      std::to_string(defaults.trayDistance) + ")");
  c->add_option("--tolerance", a.tolerance, "Plane inlier distance, metres (default " + std::to_string(defaults.planeTolerance) + ")");
  c->add_option("--cell", a.cell, "plane-grid: cell size, metres (default " + std::to_string(defaults.cellSize) + ")");
  c->add_option("--min-points", a.minPoints, "Smallest object, depth pixels (default " + std::to_string(defaults.minPoints) + ")");
  c->add_option("--min-size", a.minSize, "Smallest object across (the oriented box's longest side), metres (default " +
                                           std::to_string(defaults.minObjectSize) + ": no limit)");
  c->add_option("--max-size", a.maxSize, "Largest object across, metres; larger components (the wall behind the table, a window "
                                           "sill) are dropped (default " + std::to_string(defaults.maxObjectSize) + "; 0: no limit)");
  if (withSeed) c->add_option("--seed", a.seed, "Plane sampling seed (same seed, same output)")->capture_default_str();
}

tof::objects::SegmentationSettings segmentationSettings(const SegmentationArgs& a) {
  tof::objects::SegmentationSettings s;
  s.plane = tof::objects::parsePlaneMethod(a.plane);
  s.components = tof::objects::parseComponentMethod(a.components);
  if (a.bandMin >= 0) s.bandMin = a.bandMin;
  if (a.bandMax >= 0) s.bandMax = a.bandMax;
  if (a.tray >= 0) s.trayDistance = a.tray;
  if (a.minSize >= 0) s.minObjectSize = a.minSize;
  if (a.maxSize >= 0) s.maxObjectSize = a.maxSize;
  if (a.tolerance >= 0) s.planeTolerance = a.tolerance;
  if (a.cell >= 0) s.cellSize = a.cell;
  if (a.minPoints >= 0) s.minPoints = a.minPoints;
  s.seed = a.seed;
  s.validate();
  return s;
}

}  // namespace tofcli
