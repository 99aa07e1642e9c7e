#pragma once
// NumPy .npy files (format 1.0, little-endian, C order): how features, labels and posteriors
// leave the workbench for outside tools and come back.
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

namespace tof::io {

/// Writes a CV_32FC1 matrix (rows x cols) or, for `shape3` = {H, W, C}, a CV_32FC(C) image as
/// float32 H x W x C. Atomic.
void writeNpy(const std::string& path, const cv::Mat& matrix);
/// int32 vector.
void writeNpy(const std::string& path, const std::vector<std::int32_t>& values);

/// Reads a 2D float32 array into a CV_32FC1 matrix; throws BadInputError naming the file for
/// another dtype, Fortran order, a truncated file or a broken header.
cv::Mat readNpyFloatMatrix(const std::string& path);
/// Reads a 1D int32 or int64 array.
std::vector<std::int32_t> readNpyIntVector(const std::string& path);

/// Reads an image-shaped array, H x W or H x W x 1, as numpy.save writes it (either byte order,
/// C or Fortran order) into one channel of its own type: float32 -> CV_32F, float64 -> CV_64F,
/// uint16 -> CV_16U, uint8 and bool -> CV_8U, int16 -> CV_16S, int32 -> CV_32S, int64 -> CV_32S
/// (if every value fits). Throws BadInputError naming the file and its dtype or shape otherwise.
cv::Mat readNpyImage(const std::string& path);
/// The width and height readNpyImage's matrix would have, from the header alone (the file's
/// first bytes); the same BadInputError for a shape that is not an image.
cv::Size readNpyImageSize(const std::string& path);

}  // namespace tof::io
