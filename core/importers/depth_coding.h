#pragma once
// How the 16-bit depth images of sensors and datasets encode metres, and their decoding.
#include <opencv2/core/mat.hpp>
#include <string>

namespace tof::importers {

/// How a 16-bit depth image encodes metres.
enum class DepthCoding {
  Linear,         ///< metres = value x metresPerUnit (0 invalid): most sensors, TUM (1/5000), Redwood (mm)
  SunBitRotated,  ///< SUN RGB-D: millimetres rotated right by 3 bits, (v >> 3 | v << 13)
  NyuDisparity,   ///< NYU Depth v2 raw Kinect disparity: metres = 351.3 / (1092.5 - value), 2047 invalid
};

struct DepthConvention {
  DepthCoding coding = DepthCoding::Linear;
  double metresPerUnit = 0.001;
  std::string describe() const;
};

/// Decodes a CV_16UC1 depth image into metres along z (CV_32FC1, NaN where invalid).
cv::Mat decodeDepth(const cv::Mat& raw, const DepthConvention& convention);

}  // namespace tof::importers
