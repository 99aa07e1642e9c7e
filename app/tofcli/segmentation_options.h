#pragma once
// The segmentation options of tofcli objects segment | predict | describe | train | crossval
// (core/objects/segmentation.h): one set of flags, one meaning, in every command that segments.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

#include "core/objects/segmentation.h"

namespace tofcli {

struct SegmentationArgs {
  std::string plane = "ransac", components = "plane-grid";
  double bandMin = -1, bandMax = -1, tray = -1, tolerance = -1, cell = -1, minSize = -1, maxSize = -1;  ///< < 0: the default
  int minPoints = -1;
  std::uint64_t seed = 1;
};

/// --plane, --components, --band-min, --band-max, --tray, --tolerance, --cell, --min-points and,
/// when `withSeed`, --seed (the plane sampling seed; commands with a seed of their own pass it on).
void addSegmentationOptions(CLI::App* command, SegmentationArgs& args, bool withSeed);

/// The settings the flags give (defaults where a flag was not given), validated
/// (InvalidArgumentError naming the setting).
tof::objects::SegmentationSettings segmentationSettings(const SegmentationArgs& args);

}  // namespace tofcli
