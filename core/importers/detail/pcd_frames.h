#pragma once
// Core-internal: organized PCD clouds (XYZ, XYZRGB(A), XYZI) as frames, read here (ascii,
// binary and LZF binary_compressed data, as PCL's PCDReader reads them) so that PCL's io
// library is not loaded by every program start.
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "core/camera/camera_model.h"

namespace tof::importers {

struct PcdField {
  std::string name;
  char type = 'F';  ///< F float, U unsigned, I signed
  int size = 4, count = 1;
  long offset = 0;  ///< bytes from the start of a point
};

struct PcdHeader {
  int width = 0, height = 0;
  long points = 0;
  bool hasRgb = false, hasIntensity = false;
  std::string data;  ///< ascii, binary, binary_compressed
  std::vector<PcdField> fields;
  long pointBytes = 0;  ///< one point's bytes in binary data
  long dataOffset = 0;  ///< where the data starts in the file
};

/// Parses the header and checks it against the file (point count = width x height, the file
/// holds as many bytes as the header promises) before it is read. BadInputError naming the file.
PcdHeader checkPcd(const std::string& path);

struct PcdFrame {
  cv::Mat points;     ///< CV_32FC3 x y z (metres), NaN where invalid
  cv::Mat depth;      ///< CV_32FC1 z
  cv::Mat colour;     ///< CV_8UC3 BGR, empty without rgb
  cv::Mat amplitude;  ///< CV_16UC1 from intensity, empty without
};

/// Loads an organized cloud. BadInputError naming the file if it is not organized or has no xyz.
PcdFrame loadPcdFrame(const std::string& path);

/// The pinhole camera that projects an organized cloud's points onto their grid positions:
/// least squares u = fx x/z + cx, v = fy y/z + cy. `rmsPx` is the fit's residual.
Intrinsics fitPinhole(const cv::Mat& points, double& rmsPx);

}  // namespace tof::importers
