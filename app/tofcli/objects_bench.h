#pragma once
// tofcli bench objects (see objects_bench.cpp).
#include <string>

namespace tofcli {

/// Plane + components per frame, ours beside PCL's organized pipeline; `uwFolder`: UW RGB-D
/// Scenes table_1 (empty or missing: synthetic frames only).
void benchObjects(int repeats, const std::string& uwFolder);

/// Tracking (core/objects/tracking.h) per frame at 640x480 (synthetic object-track, and the UW
/// scene when `uwFolder` has it) beside segmentation and, with `modelFile`, segmentation +
/// recognition per frame: what a re-detection costs.
void benchTracking(int repeats, const std::string& uwFolder, const std::string& modelFile);

}  // namespace tofcli
