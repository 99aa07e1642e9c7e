// Netpbm images (PBM, PGM, PPM; ASCII P1-P3 and binary P4-P6), by hand, as OpenCV 4.6 read
// them: bitmaps as 8-bit grey (1 black, 0 white), grey as one channel and colour as BGR, 16 bits
// when the maximum value exceeds 255 (binary samples big-endian); ASCII samples above 8 bits'
// maximum scaled to 0..255 as OpenCV's lookup table did, binary ones as stored. Written as
// OpenCV wrote them: binary P5/P6, maximum 255 or 65535.
#include <cctype>
#include <climits>
#include <cstdint>
#include <cstdio>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/io/codecs/codecs.h"

namespace tof::io::codecs {
namespace {

[[noreturn]] void truncated(const std::string& what) {
  throw CodecError(CodecError::Kind::Truncated, "truncated PNM (the file ends inside its " + what + ")");
}
[[noreturn]] void corrupt(const std::string& what) { throw CodecError(CodecError::Kind::Corrupt, "corrupt PNM (" + what + ")"); }

struct Reader {
  const unsigned char* data;
  size_t size, pos = 0;
  int get(const char* what) {
    if (pos >= size) truncated(what);
    return data[pos++];
  }
  /// OpenCV's ReadNumber: skips white space and # comments, reads digits and the byte after them.
  int number(const char* what, int maxDigits = 0) {
    int c = get(what);
    while (!std::isdigit(c)) {
      if (c == '#') {
        do c = get(what);
        while (c != '\n' && c != '\r');
        c = get(what);
      } else if (std::isspace(c)) {
        while (std::isspace(c)) c = get(what);
      } else {
        corrupt(std::string("unexpected '") + static_cast<char>(c) + "' in its " + what);
      }
    }
    long long v = 0;
    int digits = 0;
    do {
      v = v * 10 + (c - '0');
      if (v > INT_MAX) corrupt(std::string("a number too large in its ") + what);
      ++digits;
      if (maxDigits != 0 && digits >= maxDigits) break;
      if (pos >= size) break;  // the last sample may end the file
      c = data[pos++];
    } while (std::isdigit(c));
    return static_cast<int>(v);
  }
};

}  // namespace

cv::Mat decodePnm(const unsigned char* data, size_t size) {
  Reader r{data, size};
  if (r.get("header") != 'P') corrupt("no P signature");
  const int code = r.get("header");
  if (code < '1' || code > '6') corrupt(std::string("magic P") + static_cast<char>(code) + " (P1 to P6 are read)");
  const int bpp = code == '1' || code == '4' ? 1 : code == '2' || code == '5' ? 8 : 24;
  const bool binary = code >= '4';
  const long long width = r.number("header"), height = r.number("header");
  const int maxval = bpp > 1 ? r.number("header") : 1;
  if (maxval > 65535) corrupt("maximum value " + std::to_string(maxval));
  if (width <= 0 || height <= 0 || maxval <= 0) corrupt("an image of " + std::to_string(width) + "x" + std::to_string(height));
  const bool wide = maxval > 255;
  const int channels = bpp == 24 ? 3 : 1;
  checkDecodedSize("PNM", width, height, channels * (wide ? 2 : 1));
  const int W = static_cast<int>(width), H = static_cast<int>(height);
  // The samples a row holds, in size_t (W x 3 overflows an int), and whether the rest of the file
  // can hold them, before the image is allocated: binary rows as stored, ASCII samples at least
  // one digit each (bitmaps) or a digit and a separator (the last may end the file).
  const size_t n = static_cast<size_t>(W) * static_cast<size_t>(channels);
  const size_t rowBytes = binary ? (bpp == 1 ? (static_cast<size_t>(W) + 7) / 8 : n * (wide ? 2 : 1)) : bpp == 1 ? n : 2 * n;
  const size_t left = size - r.pos, slack = binary || bpp == 1 ? 0 : 1;
  if (static_cast<size_t>(H) > (left + slack) / rowBytes)
    truncated("pixel data (" + std::to_string(width) + "x" + std::to_string(height) + " pixels need more than the " +
              std::to_string(left) + " bytes left)");
  cv::Mat img(H, W, CV_MAKETYPE(wide ? CV_16U : CV_8U, channels));
  std::vector<unsigned char> lut(256, 0);
  if (!wide)
    for (int i = 0; i <= maxval; ++i) lut[static_cast<size_t>(i)] = static_cast<unsigned char>((i * 255 / maxval) ^ (bpp == 1 ? 255 : 0));
  for (int y = 0; y < H; ++y) {
    if (bpp == 1) {
      unsigned char* d = img.ptr(y);
      if (binary) {
        const size_t pitch = (static_cast<size_t>(W) + 7) / 8;
        if (pitch > size - r.pos) truncated("pixel data");
        const unsigned char* s = data + r.pos;
        for (int x = 0; x < W; ++x) d[x] = lut[(s[x >> 3] >> (7 - (x & 7))) & 1];
        r.pos += pitch;
      } else {
        for (int x = 0; x < W; ++x) d[x] = lut[r.number("pixel data", 1) != 0 ? 1 : 0];
      }
      continue;
    }
    if (binary) {
      const size_t pitch = n * (wide ? 2 : 1);
      if (pitch > size - r.pos) truncated("pixel data");
      const unsigned char* s = data + r.pos;
      if (wide) {
        auto* d = img.ptr<std::uint16_t>(y);
        for (size_t x = 0; x < n; ++x) d[x] = static_cast<std::uint16_t>(s[2 * x] << 8 | s[2 * x + 1]);
      } else {
        std::copy(s, s + n, img.ptr(y));
      }
      r.pos += pitch;
    } else {
      for (size_t x = 0; x < n; ++x) {
        int v = r.number("pixel data");
        if (v > maxval) v = maxval;
        if (wide)
          img.ptr<std::uint16_t>(y)[x] = static_cast<std::uint16_t>(v);
        else
          img.ptr(y)[x] = lut[static_cast<size_t>(v)];
      }
    }
  }
  if (channels == 3) {  // RGB -> BGR
    const int fromTo[] = {0, 2, 1, 1, 2, 0};
    cv::Mat bgr(img.size(), img.type());
    cv::mixChannels(&img, 1, &bgr, 1, fromTo, 3);
    img = bgr;
  }
  return img;
}

std::vector<unsigned char> encodePnm(const cv::Mat& input, const std::string& extension) {
  const int depth = input.depth(), channels = input.channels();
  if (depth != CV_8U && depth != CV_16U) throw CodecError(CodecError::Kind::Unsupported, "PNM is written from 8- or 16-bit images");
  if (extension == ".pgm" && channels != 1) throw CodecError(CodecError::Kind::Unsupported, "PGM holds one channel");
  if (extension == ".ppm" && channels != 3 && channels != 4) throw CodecError(CodecError::Kind::Unsupported, "PPM holds three channels");
  if (channels != 1 && channels != 3 && channels != 4) throw CodecError(CodecError::Kind::Unsupported, "PNM holds one or three channels");
  cv::Mat image(input.size(), CV_MAKETYPE(depth, channels == 1 ? 1 : 3));
  if (channels == 1) {
    image = input;
  } else {  // BGR(A) -> RGB
    const int fromTo[] = {0, 2, 1, 1, 2, 0};
    cv::mixChannels(&input, 1, &image, 1, fromTo, 3);
  }
  char header[64];
  const int len = std::snprintf(header, sizeof header, "P%c\n%d %d\n%d\n", image.channels() > 1 ? '6' : '5', image.cols,
                                image.rows, depth == CV_16U ? 65535 : 255);
  std::vector<unsigned char> b(header, header + len);
  const size_t n = static_cast<size_t>(image.cols) * static_cast<size_t>(image.channels());
  b.reserve(b.size() + n * image.elemSize1() * static_cast<size_t>(image.rows));
  for (int y = 0; y < image.rows; ++y) {
    if (depth == CV_16U) {
      const auto* s = image.ptr<std::uint16_t>(y);
      for (size_t x = 0; x < n; ++x) b.push_back(static_cast<unsigned char>(s[x] >> 8)), b.push_back(static_cast<unsigned char>(s[x] & 0xff));
    } else {
      const unsigned char* s = image.ptr(y);
      b.insert(b.end(), s, s + n);
    }
  }
  return b;
}

}  // namespace tof::io::codecs
