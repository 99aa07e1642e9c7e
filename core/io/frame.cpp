#include "core/io/frame.h"

#include <cmath>

#include "core/error/errors.h"

namespace tof::io {

int countValidDepth(const cv::Mat& depth) {
  int n = 0;
  for (int y = 0; y < depth.rows; ++y) {
    const float* row = depth.ptr<float>(y);
    for (int x = 0; x < depth.cols; ++x) n += std::isfinite(row[x]) ? 1 : 0;
  }
  return n;
}

void checkFrameSizeBound(const std::string& where, int width, int height, bool colour, const std::string& role) {
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  if (colour) {
    if (width > kMaxColourSide || height > kMaxColourSide ||
        static_cast<long long>(width) * height > kMaxColourPixels)
      throw BadInputError(where, role + " image is " + size + ", larger than the colour images read (at most " +
                                     std::to_string(kMaxColourSide) + " pixels a side and 8192x6144 pixels in all; "
                                     "scale it down before importing)");
  } else if (width > kMaxDepthSide || height > kMaxDepthSide) {
    throw BadInputError(where, role + " image is " + size + ", larger than the " + std::to_string(kMaxDepthSide) + "x" +
                                   std::to_string(kMaxDepthSide) + " depth-grid images read (depth sensors give at most "
                                   "about 2 megapixels; scale it down before importing)");
  }
}

}  // namespace tof::io
