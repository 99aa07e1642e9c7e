#pragma once
// One instant of the rig: depth and amplitude on the ToF grid, colour images, timestamps.
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <vector>

namespace tof {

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

}  // namespace tof
