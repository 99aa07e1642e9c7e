#pragma once
// Reading and writing the images of recordings and projects, with checks on size and type
// whose messages name the file. PNG, TIFF, JPEG, BMP and PNM (PBM/PGM/PPM), through libpng,
// libtiff and libjpeg-turbo (core/io/codecs), giving the pixels cv::imdecode gave.
#include <cstddef>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

namespace tof::io {

/// What an image on disk must be.
struct ImageExpectation {
  int width = 0, height = 0;  ///< 0: any size
  int type = -1;              ///< OpenCV type, e.g. CV_16UC1; -1: any
  std::string role;           ///< "depth", "amplitude", ... used in messages
};

/// Reads an image unchanged (bit depth and channels as stored, colour as BGR(A), no EXIF
/// rotation: what cv::imread(IMREAD_UNCHANGED) gave) and checks it. The format is told by the
/// content, not the name. Throws FileNotFoundError, BadInputError (truncated, corrupt, wrong
/// size, wrong type), UnsupportedFormatError (a format or variant not read).
cv::Mat readImageChecked(const std::string& path, const ImageExpectation& expect);

/// Decodes an image held in memory as readImageChecked does; `where` names it in errors.
cv::Mat decodeImage(const void* data, size_t size, const std::string& where, const std::string& role = "");

/// An image file's width and height as its header states them, without decoding the pixels:
/// PNG's IHDR, JPEG's frame header (SOF), TIFF's first directory (classic and BigTIFF), BMP's
/// info header, PNM's text header; the size readImageChecked's image has. Reads a few hundred
/// bytes (a TIFF's directory may sit at the end of the file: one seek). Throws
/// FileNotFoundError, BadInputError naming the file for a file that is not one of these
/// formats or whose header is cut short or corrupt.
cv::Size readImageSize(const std::string& path, const std::string& role = "");
/// The same for an image held in memory; `where` names it in errors.
cv::Size imageSizeOf(const void* data, size_t size, const std::string& where, const std::string& role = "");

/// Encodes by the file's extension (.png, .tif/.tiff, .jpg/.jpeg, .bmp, .pgm/.ppm/.pnm) and
/// writes atomically. WriteError for an extension or image type the format cannot hold.
void writeImageAtomic(const std::string& path, const cv::Mat& image);

/// The bytes writeImageAtomic would write (by `extension`, e.g. ".png").
std::vector<unsigned char> encodeImage(const cv::Mat& image, const std::string& extension, const std::string& where = "");

/// Depth in metres (CV_32FC1, NaN invalid) as the 16-bit millimetres most sensors write
/// (0 where invalid or beyond 65.535 m).
cv::Mat depthToMillimetres(const cv::Mat& depth);

/// "16-bit unsigned, 1 channel" and the like, for messages.
std::string describeImageType(int type);

}  // namespace tof::io
