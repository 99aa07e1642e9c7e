#pragma once
// The rig: the ToF camera (the reference frame) plus one or two colour cameras.
#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "core/camera/camera_model.h"

namespace tof {

struct ColourCamera {
  CameraModel camera;
  /// Maps points from the ToF camera frame into this colour camera's frame (x_c = T * x_tof).
  Eigen::Isometry3d colourFromTof = Eigen::Isometry3d::Identity();

  bool operator==(const ColourCamera& o) const { return camera == o.camera && colourFromTof.matrix() == o.colourFromTof.matrix(); }
};

struct Rig {
  std::string name;
  CameraModel tof;
  std::vector<ColourCamera> colour;
  /// Distance-dependent ToF depth correction c0 + c1 z + c2 z^2 ... (metres, z = measured
  /// depth) subtracted from every depth; empty: none. See calib/depth_check.h.
  std::vector<double> tofDepthCorrection;

  /// Throws InvalidArgumentError (naming `where`) if any camera or pose is unusable.
  void validate(const std::string& where) const;

  /// The same rig to the bit (as two readers of one calibration file read it): cameras, poses,
  /// depth correction and name. A calibration replaced since (applyRigToRecording) differs.
  bool operator==(const Rig& o) const {
    return name == o.name && tof == o.tof && colour == o.colour && tofDepthCorrection == o.tofDepthCorrection;
  }
  bool operator!=(const Rig& o) const { return !(*this == o); }
};

/// The correction c0 + c1 z + c2 z^2 ... at measured depth z (metres).
double depthCorrectionAt(const std::vector<double>& correction, double z);
/// Subtracts the rig's depth correction from a CV_32FC1 depth image in place.
void applyDepthCorrection(cv::Mat& depth, const std::vector<double>& correction);

/// Rig calibration file (JSON, versioned). Writes atomically.
Rig readRig(const std::string& path);
void writeRig(const Rig& rig, const std::string& path);

}  // namespace tof
