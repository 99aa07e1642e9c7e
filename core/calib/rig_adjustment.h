#pragma once
// Joint refinement of a whole rig (a bundle adjustment over all cameras and board poses):
// every camera's intrinsics and distortion, each colour camera's pose relative to the ToF
// camera, and the board's pose in every view, fitted to all detected corners at once. The
// small ToF camera gains most: the colour cameras pin down the board poses it sees.
#include <vector>

#include "core/calib/checkerboard.h"
#include "core/camera/rig.h"

namespace tof::calib {

struct RigAdjustmentResult {
  Rig rig;
  double rmsError = 0;               ///< over all corners of all cameras, pixels
  std::vector<double> cameraRms;     ///< ToF first, then each colour camera
  int iterations = 0;
};

/// `detections[c][v]`: camera c (0 = ToF, then colour cameras in rig order), view v.
/// `excluded[c][v]` leaves a detection out. Starts from `initial` (individual calibrations and
/// stereo poses); throws CalibrationError if no view is seen by the ToF or linked to it.
RigAdjustmentResult adjustRig(const Rig& initial, const std::vector<std::vector<BoardDetection>>& detections,
                              const std::vector<std::vector<bool>>& excluded, const CheckerboardSpec& spec,
                              bool rational = false);

}  // namespace tof::calib
