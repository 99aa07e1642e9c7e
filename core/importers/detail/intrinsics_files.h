#pragma once
// Core-internal: the intrinsics files sensors and datasets ship, read into camera models.
#include <optional>
#include <string>

#include "core/camera/rig.h"
#include "core/error/text.h"

namespace tof::importers {

struct IntrinsicsFile {
  std::optional<CameraModel> depth;
  std::optional<ColourCamera> colour;  ///< with its pose from the depth camera, if the file has one
  std::optional<double> metresPerUnit; ///< PCL grabber XML's z_multiplication_factor
  std::string description;             ///< "Azure Kinect factory calibration (NFOV unbinned, 720P)"
  Text descriptionText;                ///< the same as data where it has variable parts (else empty)
  Text text() const { return descriptionText.empty() ? Text(description) : descriptionText; }
};

/// Reads Open3D PinholeCameraIntrinsic JSON, an Azure Kinect calibration.json, a PCL grabber
/// XML, a ToF Workbench calibration.json, JSON with fx, fy, cx, cy (or x_offset, y_offset for
/// the principal point; autolab's .intr spells them _fx, _fy, _cx, _cy) or a text file holding
/// a 3x3 K matrix. The image
/// sizes pick the camera mode where the file describes the sensor (Azure Kinect) and size the
/// cameras of files that carry none. Throws BadInputError / UnsupportedFormatError naming the file.
IntrinsicsFile readIntrinsicsFile(const std::string& path, int depthWidth, int depthHeight, int colourWidth,
                                  int colourHeight);

/// An Azure Kinect calibration.json given as text (a recording's attachment); `where` names it
/// in errors.
IntrinsicsFile readAzureCalibration(const std::string& json, const std::string& where, int depthWidth, int depthHeight,
                                    int colourWidth, int colourHeight);

/// Azure Kinect: pixel intrinsics of one camera in one mode from the normalised parameters
/// the device stores (the SDK's mode_specific_calibration): exposed for tests.
Intrinsics azureModeIntrinsics(double cx, double cy, double fx, double fy, int width, int height, bool depthCamera);

}  // namespace tof::importers
