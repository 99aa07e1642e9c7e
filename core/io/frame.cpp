#include "core/io/frame.h"

#include <cmath>

namespace tof {

int countValidDepth(const cv::Mat& depth) {
  int n = 0;
  for (int y = 0; y < depth.rows; ++y) {
    const float* row = depth.ptr<float>(y);
    for (int x = 0; x < depth.cols; ++x) n += std::isfinite(row[x]) ? 1 : 0;
  }
  return n;
}

}  // namespace tof
