#pragma once
// Core-internal: the image codecs behind core/io/image_io, each through the library made for
// its format (libpng, libtiff, libjpeg-turbo) or written by hand (BMP, PNM). Decoders give what
// cv::imdecode(IMREAD_UNCHANGED) of OpenCV 4.6 gave for the same bytes (channels in BGR order,
// bit depth as stored, no EXIF rotation); where OpenCV returned a partial image for a damaged
// file, these refuse it. Encoders write what cv::imencode wrote for the same image and
// extension (PNG: fast zlib level with the SUB filter; JPEG: quality 95; TIFF: LZW).
#include <cstddef>
#include <opencv2/core/mat.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace tof::io::codecs {

/// Why bytes could not be decoded (or an image encoded): "truncated: ...", "corrupt: ...",
/// "unsupported: ...". image_io puts the file's name and the image's role around it.
class CodecError : public std::runtime_error {
 public:
  /// TooLarge: the decoded image would need more than the machine's memory.
  enum class Kind { Truncated, Corrupt, Unsupported, TooLarge };
  CodecError(Kind kind, const std::string& what) : std::runtime_error(what), kind_(kind) {}
  Kind kind() const { return kind_; }

 private:
  Kind kind_;
};

enum class Format { Unknown, Png, Tiff, Jpeg, Bmp, Pnm };

/// The format by the first bytes (as cv::imdecode chose its decoder).
Format sniffFormat(const unsigned char* data, size_t size);
/// The format an extension (".png", ".TIF", ...) asks for; Unknown for others.
Format formatOfExtension(const std::string& extension);
const char* formatName(Format f);

/// The largest image decoded: as OpenCV's CV_IO_MAX_IMAGE_PIXELS (2^30 pixels).
constexpr long long kMaxPixels = 1LL << 30;
/// Every decoder's (and the OpenEXR reader's) size check, before anything is allocated:
/// CodecError(Unsupported) "<format> of WxH pixels is larger than the 2^30 pixels read".
void checkPixelCount(const char* format, long long width, long long height);
/// checkPixelCount, and then the decoded size (width x height x bytesPerPixel) against the
/// machine's memory (core/memory/memory_bound), before anything is allocated: CodecError(TooLarge)
/// "PNG of WxH pixels needs 7.2 GiB, more than this machine's memory (7.6 GiB)". A 2^30-pixel
/// image of 16-bit RGBA is 8 GiB: the pixel limit alone lets a smaller machine's kernel end the
/// program halfway through the decoding.
void checkDecodedSize(const char* format, long long width, long long height, long long bytesPerPixel);

cv::Mat decodePng(const unsigned char* data, size_t size);
cv::Mat decodeTiff(const unsigned char* data, size_t size);
/// `colour`: as IMREAD_COLOR (three channels, EXIF orientation applied) instead of UNCHANGED.
cv::Mat decodeJpeg(const unsigned char* data, size_t size, bool colour = false);
cv::Mat decodeBmp(const unsigned char* data, size_t size);
cv::Mat decodePnm(const unsigned char* data, size_t size);

std::vector<unsigned char> encodePng(const cv::Mat& image);
std::vector<unsigned char> encodeTiff(const cv::Mat& image);
std::vector<unsigned char> encodeJpeg(const cv::Mat& image, int quality = 95);
std::vector<unsigned char> encodeBmp(const cv::Mat& image);
/// `extension` ".pgm" (one channel), ".ppm" (three) or ".pnm" (either); binary, 8 or 16 bits.
std::vector<unsigned char> encodePnm(const cv::Mat& image, const std::string& extension);

/// The EXIF orientation (1..8) in a JPEG's APP1 segment, 1 when there is none.
int jpegExifOrientation(const unsigned char* data, size_t size);
/// Turns an image as EXIF orientation `o` says (cv::imread's ApplyExifOrientation).
void applyExifOrientation(int o, cv::Mat& image);

}  // namespace tof::io::codecs
