#pragma once
// The evidence of a calibration, for people and tools: a JSON report with every camera's
// parameters and uncertainties, per-view and per-corner errors, outliers, coverage and the
// colour cameras' poses.
#include <string>

#include "core/calib/calibration.h"

namespace tof::calib {

/// Versioned JSON ("tofworkbench.calibration-report", version 1), written atomically.
void writeCalibrationReport(const RigCalibration& c, const CheckerboardSpec& spec, const std::string& path);

/// A few lines per camera for a terminal: parameters with one-sigma uncertainties, RMS error,
/// views found / used / flagged, coverage, and each colour camera's pose.
std::string summariseCalibration(const RigCalibration& c);

}  // namespace tof::calib
