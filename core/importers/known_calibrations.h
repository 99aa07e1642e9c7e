#pragma once
// Core-internal: the cameras of an import, from what is known about them - the user's
// intrinsics, a calibration file beside the frames (Azure Kinect calibration.json, Open3D or
// ClearGrasp camera files, autolab .intr, YCB-Video -meta.mat), a format's published
// calibration, or else the PrimeSense defaults - in that order of precedence.
#include <optional>
#include <string>

#include "core/camera/rig.h"
#include "core/importers/format_importer.h"

namespace tof::importers {

/// What a format knows about its cameras without reading a file (a dataset's published calibration).
struct KnownCameras {
  std::optional<CameraModel> depth;
  std::optional<ColourCamera> colour;
  /// A colour camera from a calibration file is a camera of its own (with a pose), not one
  /// registered to the depth grid (Azure Kinect, NYU).
  bool calibratedColourIsOwnCamera = false;
};

/// plan.info.rig (validated) and plan.intrinsicsSource for depth images of w x h and colour of
/// cw x ch (0: none). `fileScale`: a depth scale a calibration file holds (PCL grabber XML,
/// YCB-Video factor_depth). BadInputError naming the file for intrinsics of another size.
void planRig(ImportPlan& plan, const ImportContext& context, int w, int h, int cw, int ch, const KnownCameras& known,
             std::optional<double>& fileScale);

}  // namespace tof::importers
