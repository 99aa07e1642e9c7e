#include "core/io/image_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <new>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <vector>

#include "core/error/errors.h"
#include "core/serial/atomic_file.h"
#include "core/io/codecs/codecs.h"

namespace tof::io {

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
    if (e.kind() == codecs::CodecError::Kind::TooLarge)
      throw BadInputError(where, what + "too large for the memory available (" + e.what() + ")");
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

// ---------------------------------------------------------------------------- headers

namespace {

// Why a header could not be read; turned into BadInputError naming the file.
struct HeaderError {
  std::string what;
};

// Random access to the first bytes of a file or buffer: `read(offset, n)` gives up to n bytes.
using ReadAt = std::function<std::string(std::uint64_t offset, size_t n)>;

class HeaderBytes {
 public:
  HeaderBytes(ReadAt read, const char* format) : read_(std::move(read)), format_(format) {}
  std::string at(std::uint64_t offset, size_t n) const {
    std::string b = read_(offset, n);
    if (b.size() < n) throw HeaderError{std::string("truncated: the ") + format_ + " header is cut short"};
    return b;
  }
  std::uint64_t uint(std::uint64_t offset, size_t n, bool bigEndian) const {
    const std::string b = at(offset, n);
    std::uint64_t v = 0;
    for (size_t k = 0; k < n; ++k) {
      const auto byte = static_cast<unsigned char>(b[bigEndian ? k : n - 1 - k]);
      v = (v << 8) | byte;
    }
    return v;
  }

 private:
  ReadAt read_;
  const char* format_;
};

cv::Size checkedSize(std::uint64_t w, std::uint64_t h, const char* format) {
  if (w == 0 || h == 0) throw HeaderError{std::string("corrupt: the ") + format + " header gives an image of no pixels"};
  if (w > INT32_MAX || h > INT32_MAX)
    throw HeaderError{std::string("corrupt: the ") + format + " header gives " + std::to_string(w) + "x" +
                      std::to_string(h) + " pixels"};
  return {static_cast<int>(w), static_cast<int>(h)};
}

cv::Size pngSize(const HeaderBytes& b) {
  if (b.at(12, 4) != "IHDR") throw HeaderError{"corrupt: the PNG does not start with its IHDR chunk"};
  return checkedSize(b.uint(16, 4, true), b.uint(20, 4, true), "PNG");
}

cv::Size jpegSize(const HeaderBytes& b) {
  std::uint64_t pos = 2;
  for (int segments = 0; segments < 10000; ++segments) {
    if (static_cast<unsigned char>(b.at(pos, 1)[0]) != 0xFF) throw HeaderError{"corrupt: a JPEG segment does not start with a marker"};
    while (static_cast<unsigned char>(b.at(pos, 1)[0]) == 0xFF) ++pos;  // fill bytes
    const auto marker = static_cast<unsigned char>(b.at(pos, 1)[0]);
    ++pos;
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD8)) continue;  // no length
    if (marker == 0xD9 || marker == 0xDA) throw HeaderError{"corrupt: the JPEG has no frame header (SOF) before its image data"};
    const std::uint64_t length = b.uint(pos, 2, true);
    if (length < 2) throw HeaderError{"corrupt: a JPEG segment of length " + std::to_string(length)};
    if (marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC)
      return checkedSize(b.uint(pos + 5, 2, true), b.uint(pos + 3, 2, true), "JPEG");
    pos += length;
  }
  throw HeaderError{"corrupt: no JPEG frame header in the first 10000 segments"};
}

cv::Size tiffSize(const HeaderBytes& b) {
  const std::string magic = b.at(0, 4);
  const bool big = magic[0] == 'M';
  const bool bigTiff = b.uint(2, 2, big) == 43;
  const std::uint64_t ifd = bigTiff ? b.uint(8, 8, big) : b.uint(4, 4, big);
  if (ifd < 8) throw HeaderError{"corrupt: the TIFF's first directory is at offset " + std::to_string(ifd)};
  const std::uint64_t count = bigTiff ? b.uint(ifd, 8, big) : b.uint(ifd, 2, big);
  const size_t entry = bigTiff ? 20 : 12, countSize = bigTiff ? 8 : 2;
  if (count == 0 || count > 4096) throw HeaderError{"corrupt: the TIFF's first directory has " + std::to_string(count) + " entries"};
  const std::string entries = b.at(ifd + countSize, static_cast<size_t>(count) * entry);
  std::uint64_t w = 0, h = 0, orientation = 1;
  for (std::uint64_t i = 0; i < count; ++i) {
    const std::uint64_t e = ifd + countSize + i * entry;
    const std::uint64_t tag = b.uint(e, 2, big), type = b.uint(e + 2, 2, big);
    const std::uint64_t value = bigTiff ? 12 : 8;
    if (tag == 274 && type == 3) orientation = b.uint(e + value, 2, big);
    if (tag != 256 && tag != 257) continue;
    std::uint64_t v = 0;
    if (type == 3)  // SHORT
      v = b.uint(e + value, 2, big);
    else if (type == 4)  // LONG
      v = b.uint(e + value, 4, big);
    else if (type == 16 && bigTiff)  // LONG8
      v = b.uint(e + value, 8, big);
    else
      throw HeaderError{"corrupt: the TIFF's image " + std::string(tag == 256 ? "width" : "length") + " has field type " +
                        std::to_string(type)};
    (tag == 256 ? w : h) = v;
  }
  if (w == 0 || h == 0) throw HeaderError{"corrupt: the TIFF's first directory gives no image width and length"};
  // The decoder turns the image as its Orientation tag says: 5..8 swap rows and columns.
  if (orientation >= 5 && orientation <= 8) std::swap(w, h);
  return checkedSize(w, h, "TIFF");
}

cv::Size bmpSize(const HeaderBytes& b) {
  const std::uint64_t info = b.uint(14, 4, false);
  if (info == 12) return checkedSize(b.uint(18, 2, false), b.uint(20, 2, false), "BMP");
  if (info < 40) throw HeaderError{"corrupt: a BMP info header of " + std::to_string(info) + " bytes"};
  const auto w = static_cast<std::int32_t>(b.uint(18, 4, false)), h = static_cast<std::int32_t>(b.uint(22, 4, false));
  if (w <= 0 || h == INT32_MIN) throw HeaderError{"corrupt: the BMP header gives a width of " + std::to_string(w)};
  return checkedSize(static_cast<std::uint64_t>(w), static_cast<std::uint64_t>(h < 0 ? -static_cast<std::int64_t>(h) : h), "BMP");
}

cv::Size pnmSize(const HeaderBytes& b) {
  // "P5 <width> <height> ...", white space and '#' comments between the tokens.
  std::uint64_t pos = 2;
  std::uint64_t dims[2] = {0, 0};
  for (std::uint64_t& d : dims) {
    for (;;) {
      const char c = b.at(pos, 1)[0];
      if (c == '#') {
        while (b.at(pos, 1)[0] != '\n' && b.at(pos, 1)[0] != '\r') ++pos;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++pos;
      } else {
        break;
      }
    }
    int digits = 0;
    for (char c = b.at(pos, 1)[0]; std::isdigit(static_cast<unsigned char>(c)); c = b.at(++pos, 1)[0]) {
      if (++digits > 10) throw HeaderError{"corrupt: a PNM size of more than 10 digits"};
      d = d * 10 + static_cast<std::uint64_t>(c - '0');
    }
    if (digits == 0) throw HeaderError{"corrupt: the PNM header has no image size"};
  }
  return checkedSize(dims[0], dims[1], "PNM");
}

cv::Size headerSize(const ReadAt& read, const std::string& where, const std::string& role) {
  const std::string what = (role.empty() ? std::string("image") : role + " image") + " is ";
  const std::string head = read(0, 8);
  const codecs::Format format = codecs::sniffFormat(reinterpret_cast<const unsigned char*>(head.data()), head.size());
  if (format == codecs::Format::Unknown)
    throw BadInputError(where, what + (head.empty() ? "corrupt or not a readable image (the file is empty)"
                                                   : "corrupt or not a readable image (neither PNG, TIFF, JPEG, BMP nor PNM)"));
  const HeaderBytes b(read, codecs::formatName(format));
  try {
    switch (format) {
      case codecs::Format::Png: return pngSize(b);
      case codecs::Format::Jpeg: return jpegSize(b);
      case codecs::Format::Tiff: return tiffSize(b);
      case codecs::Format::Bmp: return bmpSize(b);
      default: return pnmSize(b);
    }
  } catch (const HeaderError& e) {
    throw BadInputError(where, what + "corrupt or not a readable image (" + e.what + ")");
  }
}

}  // namespace

cv::Size imageSizeOf(const void* data, size_t size, const std::string& where, const std::string& role) {
  const auto* d = static_cast<const char*>(data);
  return headerSize(
      [&](std::uint64_t offset, size_t n) {
        if (offset >= size) return std::string();
        return std::string(d + offset, std::min<std::uint64_t>(n, size - offset));
      },
      where, role);
}

cv::Size readImageSize(const std::string& path, const std::string& role) {
  std::ifstream in(path, std::ios::binary);
  if (!in || !std::filesystem::is_regular_file(path))
    throw FileNotFoundError(path, (role.empty() ? std::string("image") : role + " image") + " not found");
  // The first 4 KiB hold every header but a TIFF's directory written after the strips.
  std::string prefix(4096, '\0');
  in.read(prefix.data(), static_cast<std::streamsize>(prefix.size()));
  prefix.resize(static_cast<size_t>(in.gcount()));
  return headerSize(
      [&](std::uint64_t offset, size_t n) {
        // (not offset + n: a TIFF's directory offset near 2^64 wrapped the sum, found by fuzz_imported_frame)
        if (offset <= prefix.size() && n <= prefix.size() - offset) return prefix.substr(static_cast<size_t>(offset), n);
        std::string out(n, '\0');
        in.clear();
        in.seekg(static_cast<std::streamoff>(offset));
        in.read(out.data(), static_cast<std::streamsize>(n));
        out.resize(in ? n : static_cast<size_t>(std::max<std::streamsize>(in.gcount(), 0)));
        return out;
      },
      path, role);
}

cv::Mat readImageChecked(const std::string& path, const ImageExpectation& expect) {
  if (!std::filesystem::is_regular_file(path)) throw FileNotFoundError(path, expect.role + " image not found");
  const std::string bytes = serial::readFileBytes(path);
  auto wrongSize = [&](int w, int h) {
    return BadInputError(path, expect.role + " image is " + std::to_string(w) + "x" + std::to_string(h) + ", expected " +
                                   std::to_string(expect.width) + "x" + std::to_string(expect.height));
  };
  if (expect.width > 0) {
    // A wrong size is told by the header, before the pixels are decoded (an 8192x8192 image in
    // a 640x480 recording is not decoded first). A header this cannot read is left to the decoder.
    cv::Size header;
    try {
      header = imageSizeOf(bytes.data(), bytes.size(), path, expect.role);
    } catch (const BadInputError&) {
    }
    if (header.width > 0 && (header.width != expect.width || header.height != expect.height))
      throw wrongSize(header.width, header.height);
  }
  const cv::Mat img = decodeImage(bytes.data(), bytes.size(), path, expect.role);
  if (expect.width > 0 && (img.cols != expect.width || img.rows != expect.height)) throw wrongSize(img.cols, img.rows);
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
  serial::writeFileAtomic(path, encodeImage(image, std::filesystem::path(path).extension().string(), path));
}

}  // namespace tof::io
