#include "core/importers/depth_coding.h"

#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>
#include <sstream>

#include "core/error/errors.h"
#include "core/io/image_io.h"

namespace tof::importers {

std::string DepthConvention::describe() const {
  switch (coding) {
    case DepthCoding::SunBitRotated: return "SUN RGB-D millimetres, bits rotated by 3";
    case DepthCoding::NyuDisparity: return "NYU raw Kinect disparity, metres = 351.3 / (1092.5 - value)";
    case DepthCoding::Linear: break;
  }
  std::ostringstream s;
  if (std::abs(metresPerUnit - 0.001) < 1e-12)
    s << "millimetres";
  else if (std::abs(metresPerUnit - 0.0002) < 1e-12)
    s << "1/5000 m (TUM)";
  else
    s << metresPerUnit << " m per unit";
  return s.str();
}

cv::Mat decodeDepth(const cv::Mat& raw, const DepthConvention& c) {
  if (raw.type() != CV_16UC1)
    throw InvalidArgumentError("a depth image to decode must be 16-bit, 1 channel, not " + io::describeImageType(raw.type()));
  bool swap = false;
  if (c.coding == DepthCoding::NyuDisparity) {
    // Kinect disparity is 11-bit. NYU's raw dumps store the PGM little-endian against the PGM
    // specification, so a big-endian reader (OpenCV) sees swapped bytes: values above 2047.
    const int above = cv::countNonZero(raw > 2047);
    swap = static_cast<size_t>(above) > raw.total() / 100;
  }
  cv::Mat out(raw.size(), CV_32FC1);
  for (int y = 0; y < raw.rows; ++y) {
    const auto* in = raw.ptr<std::uint16_t>(y);
    float* o = out.ptr<float>(y);
    for (int x = 0; x < raw.cols; ++x) {
      std::uint16_t v = in[x];
      float m = NAN;
      switch (c.coding) {
        case DepthCoding::Linear:
          if (v) m = static_cast<float>(v * c.metresPerUnit);
          break;
        case DepthCoding::SunBitRotated: {
          const std::uint16_t mm = static_cast<std::uint16_t>((v >> 3) | (v << 13));
          if (mm) m = mm * 0.001f;
          break;
        }
        case DepthCoding::NyuDisparity:
          if (swap) v = static_cast<std::uint16_t>((v >> 8) | (v << 8));
          if (v > 0 && v < 2047) m = static_cast<float>(351.3 / (1092.5 - v));
          if (!(m > 0)) m = NAN;
          break;
      }
      o[x] = m;
    }
  }
  return out;
}

}  // namespace tof::importers
