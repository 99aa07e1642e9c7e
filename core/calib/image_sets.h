#pragma once
// Which checkerboard image files belong to which camera, when a user picks files rather than a
// recording: "left01.jpg ... left14.jpg right01.jpg ... right14.jpg" are two cameras' views of
// the same boards (a stereo pair), "cam_3.png cam_12.png" one camera's. The calibration panel
// and `tofcli calibrate --images` split a selection the same way.
#include <string>
#include <vector>

namespace tof::calib {

/// The camera an image file names: its file name without the extension and without trailing
/// digits, '_' and '-' ("/data/left01.jpg" -> "left", "cam_12.png" -> "cam").
std::string cameraOfImage(const std::string& path);

/// Splits image files into cameras by cameraOfImage: exactly two names with as many files each
/// give two lists (a stereo pair, the cameras in name order, views paired by position); anything
/// else one list of all the files. Each list in natural order (naturalLess, core/serial/natural_order.h).
std::vector<std::vector<std::string>> splitImagesByCamera(const std::vector<std::string>& files);

}  // namespace tof::calib
