#pragma once
// One instant of the rig: depth and amplitude on the ToF grid, colour images, timestamps.
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

namespace tof::io {

struct Frame {
  /// Depth in metres along the optical axis (z), CV_32FC1, NaN where invalid.
  cv::Mat depth;
  /// Returned signal amplitude (sensor units), CV_16UC1, same size as depth.
  cv::Mat amplitude;
  /// Optional per-pixel confidence (sensor units), CV_16UC1; empty if the sensor has none.
  cv::Mat confidence;
  /// One image per colour camera of the rig, CV_8UC3 in BGR order (OpenCV's convention).
  std::vector<cv::Mat> colour;
  /// Optional ground-truth class ids on the ToF grid (CV_16UC1, 0 = unknown), as synthetic
  /// and annotated datasets provide them.
  cv::Mat groundTruth;

  /// Time of the ToF exposure and of each colour image, nanoseconds on the recording's clock.
  std::int64_t tofTimestampNs = 0;
  std::vector<std::int64_t> colourTimestampNs;
};

/// Number of finite (valid) depth pixels.
int countValidDepth(const cv::Mat& depth);

/// The largest frames read or imported (docs/recordings.md, "Frames a reader refuses"), checked
/// from an image's header before its pixels are decoded. Images on the depth grid (depth,
/// amplitude, confidence, labels): at most 4096 pixels a side (today's largest depth sensors
/// give 1024x1024, Azure Kinect WFOV; 2064x1544, Photoneo). Colour: at most 8192 a side and
/// 8192x6144 pixels in all (Azure Kinect 4096x3072, a 48 MP phone 8000x6000, 8K video
/// 7680x4320).
constexpr int kMaxDepthSide = 4096;
constexpr int kMaxColourSide = 8192;
constexpr long long kMaxColourPixels = 8192LL * 6144;

/// Throws BadInputError naming `where`, the size and the bound when a `role` image ("depth",
/// "colour", ...) of width x height is above the bound for its kind (`colour`: the colour one).
void checkFrameSizeBound(const std::string& where, int width, int height, bool colour, const std::string& role);

}  // namespace tof::io
