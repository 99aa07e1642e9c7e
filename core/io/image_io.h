#pragma once
// Reading and writing the images of recordings and projects, with checks on size and type
// whose messages name the file.
#include <opencv2/core/mat.hpp>
#include <string>

namespace tof {

/// What an image on disk must be.
struct ImageExpectation {
  int width = 0, height = 0;  ///< 0: any size
  int type = -1;              ///< OpenCV type, e.g. CV_16UC1; -1: any
  std::string role;           ///< "depth", "amplitude", ... used in messages
};

/// Reads an image unchanged (bit depth and channels as stored) and checks it.
/// Throws FileNotFoundError, BadInputError (corrupt, wrong size, wrong type).
cv::Mat readImageChecked(const std::string& path, const ImageExpectation& expect);

/// Encodes by the file's extension (.png, .tiff, .jpg) and writes atomically.
void writeImageAtomic(const std::string& path, const cv::Mat& image);

/// Depth in metres (CV_32FC1, NaN invalid) as the 16-bit millimetres most sensors write
/// (0 where invalid or beyond 65.535 m).
cv::Mat depthToMillimetres(const cv::Mat& depth);

/// "16-bit unsigned, 1 channel" and the like, for messages.
std::string describeImageType(int type);

}  // namespace tof
