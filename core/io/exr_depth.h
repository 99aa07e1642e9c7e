#pragma once
// Depth images stored as OpenEXR (float metres), as ClearGrasp, Blender and many synthetic
// data sets write them. Read through the OpenEXR library so that the depth channel is chosen
// by name and a file without one is refused with the channels it does have.
#include <opencv2/core/mat.hpp>
#include <string>

namespace tof::io {

struct ExrDepth {
  cv::Mat depth;        ///< CV_32FC1 of the data window, as stored (0 and other invalid values kept)
  std::string channel;  ///< the channel read, e.g. "Z", "ViewLayer.Depth.Z", "Y", "R (= G = B)"
};

/// Reads the depth channel of an EXR file (any pixel type, converted to 32-bit float). The
/// channel is the first of: "Z"; a channel in a layer named depth ("ViewLayer.Depth.Z",
/// "depth.V") or named "depth"; "Y" alone; "R" when "G" and "B" are absent or hold the same
/// values (ClearGrasp writes depth three times). Throws FileNotFoundError, or BadInputError
/// naming the file for a corrupt file, subsampled channels, differing R, G and B, or no depth
/// channel (listing the channels there are).
ExrDepth readExrDepth(const std::string& path);
/// The width and height of the EXR's data window, from its header (no pixels read).
cv::Size readExrSize(const std::string& path);

}  // namespace tof::io
