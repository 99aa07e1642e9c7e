#include "core/io/image_io.h"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <new>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <vector>

#include "core/error/errors.h"
#include "core/io/atomic_file.h"
#include "core/io/codecs/codecs.h"

namespace tof {

std::string describeImageType(int type) {
  const int depth = CV_MAT_DEPTH(type), channels = CV_MAT_CN(type);
  std::string d;
  switch (depth) {
    case CV_8U: d = "8-bit unsigned"; break;
    case CV_8S: d = "8-bit signed"; break;
    case CV_16U: d = "16-bit unsigned"; break;
    case CV_16S: d = "16-bit signed"; break;
    case CV_32S: d = "32-bit integer"; break;
    case CV_32F: d = "32-bit float"; break;
    case CV_64F: d = "64-bit float"; break;
    default: d = "unknown depth";
  }
  return d + ", " + std::to_string(channels) + (channels == 1 ? " channel" : " channels");
}

cv::Mat decodeImage(const void* data, size_t size, const std::string& where, const std::string& role) {
  const auto* d = static_cast<const unsigned char*>(data);
  const std::string what = (role.empty() ? std::string("image") : role + " image") + " is ";
  const codecs::Format format = codecs::sniffFormat(d, size);
  if (format == codecs::Format::Unknown)
    throw BadInputError(where, what + (size == 0 ? "corrupt or not a readable image (the file is empty)"
                                                : "corrupt or not a readable image (neither PNG, TIFF, JPEG, BMP nor PNM)"));
  try {
    switch (format) {
      case codecs::Format::Png: return codecs::decodePng(d, size);
      case codecs::Format::Tiff: return codecs::decodeTiff(d, size);
      case codecs::Format::Jpeg: return codecs::decodeJpeg(d, size);
      case codecs::Format::Bmp: return codecs::decodeBmp(d, size);
      default: return codecs::decodePnm(d, size);
    }
  } catch (const codecs::CodecError& e) {
    if (e.kind() == codecs::CodecError::Kind::Unsupported) throw UnsupportedFormatError(where, what + "not readable: " + e.what());
    throw BadInputError(where, what + "corrupt or not a readable image (" + e.what() + ")");
  } catch (const std::bad_alloc&) {
    // what the header declares does not fit in memory (OpenCV's allocator says so by cv::Exception)
    throw BadInputError(where, what + "too large for the memory available (" + codecs::formatName(format) + ")");
  } catch (const cv::Exception& e) {
    if (e.code == cv::Error::StsNoMem)
      throw BadInputError(where, what + "too large for the memory available (" + codecs::formatName(format) + ")");
    throw BadInputError(where, what + "not readable (" + codecs::formatName(format) + ": " +
                                   (e.err.empty() ? std::string("OpenCV error") : e.err) + ")");
  } catch (const std::length_error& e) {
    throw BadInputError(where, what + "too large to read (" + codecs::formatName(format) + ": " + e.what() + ")");
  }
}

cv::Mat readImageChecked(const std::string& path, const ImageExpectation& expect) {
  if (!std::filesystem::is_regular_file(path)) throw FileNotFoundError(path, expect.role + " image not found");
  const std::string bytes = readFileBytes(path);
  const cv::Mat img = decodeImage(bytes.data(), bytes.size(), path, expect.role);
  if (expect.width > 0 && (img.cols != expect.width || img.rows != expect.height))
    throw BadInputError(path, expect.role + " image is " + std::to_string(img.cols) + "x" +
                                  std::to_string(img.rows) + ", expected " + std::to_string(expect.width) +
                                  "x" + std::to_string(expect.height));
  if (expect.type >= 0 && img.type() != expect.type)
    throw BadInputError(path, expect.role + " image is " + describeImageType(img.type()) + ", expected " +
                                  describeImageType(expect.type));
  return img;
}

cv::Mat depthToMillimetres(const cv::Mat& depth) {
  cv::Mat mm(depth.size(), CV_16UC1);
  for (int y = 0; y < depth.rows; ++y) {
    const float* in = depth.ptr<float>(y);
    auto* out = mm.ptr<std::uint16_t>(y);
    for (int x = 0; x < depth.cols; ++x) {
      const double v = std::round(static_cast<double>(in[x]) * 1000.0);
      out[x] = (std::isfinite(in[x]) && v >= 1 && v <= 65535) ? static_cast<std::uint16_t>(v) : 0;
    }
  }
  return mm;
}

std::vector<unsigned char> encodeImage(const cv::Mat& image, const std::string& extension, const std::string& where) {
  const std::string name = where.empty() ? "image" : where;
  if (image.empty()) throw InvalidArgumentError("refusing to write an empty image to " + name);
  const codecs::Format format = codecs::formatOfExtension(extension);
  if (format == codecs::Format::Unknown)
    throw WriteError(name, "cannot encode an image as \"" + extension + "\" (.png, .tif, .tiff, .jpg, .jpeg, .bmp, .pgm, .ppm, .pnm are written)");
  const cv::Mat contiguous = image.isContinuous() ? image : image.clone();
  try {
    switch (format) {
      case codecs::Format::Png: return codecs::encodePng(contiguous);
      case codecs::Format::Tiff: return codecs::encodeTiff(contiguous);
      case codecs::Format::Jpeg: return codecs::encodeJpeg(contiguous);
      case codecs::Format::Bmp: return codecs::encodeBmp(contiguous);
      default: {
        std::string e;
        for (char c : extension) e += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        return codecs::encodePnm(contiguous, e);
      }
    }
  } catch (const codecs::CodecError& e) {
    throw WriteError(name, "cannot encode a " + describeImageType(image.type()) + " image as " + extension + ": " + e.what());
  }
}

void writeImageAtomic(const std::string& path, const cv::Mat& image) {
  if (image.empty()) throw InvalidArgumentError("refusing to write an empty image to " + path);
  writeFileAtomic(path, encodeImage(image, std::filesystem::path(path).extension().string(), path));
}

}  // namespace tof
