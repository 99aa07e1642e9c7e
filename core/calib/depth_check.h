#pragma once
// Checking ToF depth against a calibrated rig: in every checkerboard view the colour camera's
// corners fix the board's plane; the ToF depths inside the board should lie on it. The
// residuals are shown per pixel and per distance, and a low-order polynomial of the measured
// depth is fitted as a correction the rig (and so every recording with it) can apply.
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "core/calib/checkerboard.h"
#include "core/camera/rig.h"
#include "core/task/progress.h"

namespace tof::calib {

struct DepthBin {
  double distance = 0;    ///< bin centre, metres (measured depth)
  double meanOffset = 0;  ///< weighted mean of measured - board depth, metres
  double rms = 0;         ///< weighted
  long samples = 0;
};

struct DepthCheckResult {
  cv::Mat meanResidual;  ///< CV_32FC1 on the ToF grid, metres, NaN where no view covered it
  std::vector<DepthBin> bins;
  std::vector<double> correction;  ///< c0 + c1 z + ... (z measured), to subtract from depth
  /// Over all samples, each weighted by amplitude squared (depth noise goes as 1 / amplitude).
  double rmsBefore = 0, rmsAfter = 0;
  double meanBefore = 0, meanAfter = 0;
  long samples = 0;
  int views = 0;
};

/// Measures ToF depth against the board planes seen by colour camera `colourCamera` of `rig`
/// in a checkerboard recording. Throws CalibrationError when fewer than 2 views are usable.
DepthCheckResult checkToFDepth(const std::string& recordingFolder, const Rig& rig, const CheckerboardSpec& spec,
                               int degree = 2, size_t colourCamera = 0, const JobControl& job = {});

}  // namespace tof::calib
