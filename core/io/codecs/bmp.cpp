// Windows bitmaps, by hand, as OpenCV 4.6 read them for IMREAD_UNCHANGED: 1, 4 and 8 bits
// through the palette (one channel when every palette entry is grey, BGR otherwise), 15/16-bit
// 555 and 565, 24-bit, and 32-bit as BGR (alpha dropped; BGRA with colour masks); bottom-up and top-down rows; the
// BITMAPINFOHEADER and its later versions, and OS/2's 12-byte header. RLE-compressed files are
// refused. Written as OpenCV wrote them: 8-bit grey with a grey palette, 24-bit BGR, 32-bit BGRA.
#include <cstdint>
#include <cstring>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/io/codecs/codecs.h"

namespace tof::io::codecs {
namespace {

std::uint32_t u32(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 | static_cast<std::uint32_t>(p[2]) << 16 |
         static_cast<std::uint32_t>(p[3]) << 24;
}
std::uint16_t u16(const unsigned char* p) { return static_cast<std::uint16_t>(p[0] | p[1] << 8); }

[[noreturn]] void truncated(const std::string& what) {
  throw CodecError(CodecError::Kind::Truncated, "truncated BMP (the file ends inside its " + what + ")");
}
[[noreturn]] void corrupt(const std::string& what) { throw CodecError(CodecError::Kind::Corrupt, "corrupt BMP (" + what + ")"); }

void put16(std::vector<unsigned char>& b, unsigned v) {
  b.push_back(static_cast<unsigned char>(v & 0xff));
  b.push_back(static_cast<unsigned char>((v >> 8) & 0xff));
}
void put32(std::vector<unsigned char>& b, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) b.push_back(static_cast<unsigned char>((v >> (8 * k)) & 0xff));
}

}  // namespace

cv::Mat decodeBmp(const unsigned char* data, size_t size) {
  if (size < 2 || data[0] != 'B' || data[1] != 'M') corrupt("no BM signature");
  if (size < 18) truncated("file header");
  const std::uint32_t offset = u32(data + 10), headerSize = u32(data + 14);
  long long width = 0, height = 0;
  int bpp = 0;
  std::uint32_t compression = 0, coloursUsed = 0;
  struct Entry {
    unsigned char b, g, r;
  };
  std::vector<Entry> palette;
  size_t pos = 14;
  if (headerSize >= 36) {
    if (size < 14 + 40) truncated("bitmap header");
    width = static_cast<std::int32_t>(u32(data + 18));
    height = static_cast<std::int32_t>(u32(data + 22));
    bpp = u16(data + 28);
    compression = u32(data + 30);
    coloursUsed = u32(data + 46);
    pos = 14 + static_cast<size_t>(headerSize);
  } else if (headerSize == 12) {
    if (size < 14 + 12) truncated("bitmap header");
    width = static_cast<std::int16_t>(u16(data + 18));
    height = static_cast<std::int16_t>(u16(data + 20));
    bpp = u16(data + 24);
    pos = 26;
  } else {
    corrupt("a bitmap header of " + std::to_string(headerSize) + " bytes");
  }
  if (width <= 0 || height == 0) corrupt("an image of " + std::to_string(width) + "x" + std::to_string(height) + " pixels");
  if (compression == 1 || compression == 2) throw CodecError(CodecError::Kind::Unsupported, "RLE-compressed BMP is not read");
  const bool rgb = compression == 0, bitfields = compression == 3;
  if (!((rgb && (bpp == 1 || bpp == 4 || bpp == 8 || bpp == 16 || bpp == 24 || bpp == 32)) ||
        (bitfields && (bpp == 16 || bpp == 32))))
    throw CodecError(CodecError::Kind::Unsupported,
                     "BMP of " + std::to_string(bpp) + " bits with compression " + std::to_string(compression) + " is not read");
  bool is565 = false;
  if (bpp == 16 && bitfields) {
    // the masks follow a 40-byte header (BI_BITFIELDS) or sit inside a longer one
    const size_t at = 14 + 40;
    if (size < at + 12) truncated("colour masks");
    const std::uint32_t red = u32(data + at), green = u32(data + at + 4), blue = u32(data + at + 8);
    if (blue == 0x1f && green == 0x3e0 && red == 0x7c00)
      is565 = false;
    else if (blue == 0x1f && green == 0x7e0 && red == 0xf800)
      is565 = true;
    else
      throw CodecError(CodecError::Kind::Unsupported, "16-bit BMP with colour masks other than 555 and 565 is not read");
  }
  const bool topDown = height < 0;
  if (height < 0) height = -height;
  checkPixelCount("BMP", width, height);
  bool colour = true;
  if (bpp <= 8) {
    if (coloursUsed > 256) corrupt(std::to_string(coloursUsed) + " palette entries");
    const size_t n = headerSize == 12 ? (1u << bpp) : coloursUsed == 0 ? (1u << bpp) : coloursUsed;
    const size_t entryBytes = headerSize == 12 ? 3 : 4;
    if (pos + n * entryBytes > size) truncated("palette");
    palette.assign(256, Entry{0, 0, 0});
    for (size_t i = 0; i < n; ++i) {
      const unsigned char* e = data + pos + i * entryBytes;
      palette[i] = Entry{e[0], e[1], e[2]};
    }
    colour = false;  // OpenCV's IsColorPalette: the entries the bit depth can reach
    for (size_t i = 0; i < (1u << bpp); ++i)
      if (palette[i].b != palette[i].g || palette[i].b != palette[i].r) colour = true;
  }
  const int W = static_cast<int>(width), H = static_cast<int>(height);
  const size_t stride = ((static_cast<size_t>(W) * static_cast<size_t>(bpp) + 31) / 32) * 4;
  if (offset >= size) truncated("pixel data");
  // the last row needs only its pixels, not its padding
  const size_t lastRow = (static_cast<size_t>(W) * static_cast<size_t>(bpp) + 7) / 8;
  if (offset + stride * static_cast<size_t>(H - 1) + lastRow > size) truncated("pixel data");
  // 32-bit with colour masks keeps its fourth byte as alpha (BGRA), as OpenCV 4.6 read it
  const bool alpha = bpp == 32 && bitfields;
  checkDecodedSize("BMP", W, H, alpha ? 4 : colour ? 3 : 1);
  cv::Mat img(H, W, alpha ? CV_8UC4 : colour ? CV_8UC3 : CV_8UC1);
  for (int r = 0; r < H; ++r) {
    const unsigned char* s = data + offset + stride * static_cast<size_t>(r);
    unsigned char* d = img.ptr(topDown ? r : H - 1 - r);
    for (int x = 0; x < W; ++x) {
      if (bpp <= 8) {
        int index = 0;
        if (bpp == 8) index = s[x];
        if (bpp == 4) index = (s[x >> 1] >> (x & 1 ? 0 : 4)) & 15;
        if (bpp == 1) index = (s[x >> 3] >> (7 - (x & 7))) & 1;
        const Entry& e = palette[static_cast<size_t>(index)];
        if (colour)
          d[3 * x] = e.b, d[3 * x + 1] = e.g, d[3 * x + 2] = e.r;
        else
          d[x] = e.b;
      } else if (bpp == 16) {
        const unsigned t = u16(s + 2 * x);
        d[3 * x] = static_cast<unsigned char>(t << 3);
        if (is565) {
          d[3 * x + 1] = static_cast<unsigned char>((t >> 3) & ~3u);
          d[3 * x + 2] = static_cast<unsigned char>((t >> 8) & ~7u);
        } else {
          d[3 * x + 1] = static_cast<unsigned char>((t >> 2) & ~7u);
          d[3 * x + 2] = static_cast<unsigned char>((t >> 7) & ~7u);
        }
      } else if (alpha) {
        std::memcpy(d + 4 * x, s + 4 * x, 4);
      } else {
        const unsigned char* p = s + static_cast<size_t>(x) * static_cast<size_t>(bpp / 8);
        d[3 * x] = p[0], d[3 * x + 1] = p[1], d[3 * x + 2] = p[2];
      }
    }
  }
  return img;
}

std::vector<unsigned char> encodeBmp(const cv::Mat& image) {
  const int channels = image.channels();
  if (image.depth() != CV_8U || (channels != 1 && channels != 3 && channels != 4))
    throw CodecError(CodecError::Kind::Unsupported, "BMP is written from 8-bit images of 1, 3 or 4 channels");
  const size_t rowBytes = static_cast<size_t>(image.cols) * static_cast<size_t>(channels);
  const size_t fileStep = (rowBytes + 3) & ~static_cast<size_t>(3);
  const std::uint32_t headerSize = 14 + 40 + (channels > 1 ? 0 : 1024);
  const size_t fileSize = fileStep * static_cast<size_t>(image.rows) + headerSize;
  if (fileSize > 0x7fffffff) throw CodecError(CodecError::Kind::Unsupported, "the image is too large for a BMP file");
  std::vector<unsigned char> b;
  b.reserve(fileSize);
  b.push_back('B'), b.push_back('M');
  put32(b, static_cast<std::uint32_t>(fileSize));
  put32(b, 0);
  put32(b, headerSize);
  put32(b, 40);
  put32(b, static_cast<std::uint32_t>(image.cols));
  put32(b, static_cast<std::uint32_t>(image.rows));
  put16(b, 1);
  put16(b, static_cast<unsigned>(channels * 8));
  for (int k = 0; k < 6; ++k) put32(b, 0);  // BI_RGB, image size, resolution, colours
  if (channels == 1)
    for (int i = 0; i < 256; ++i) b.push_back(static_cast<unsigned char>(i)), b.push_back(static_cast<unsigned char>(i)),
                                      b.push_back(static_cast<unsigned char>(i)), b.push_back(0);
  for (int y = image.rows - 1; y >= 0; --y) {
    const unsigned char* row = image.ptr(y);
    b.insert(b.end(), row, row + rowBytes);
    b.insert(b.end(), fileStep - rowBytes, 0);
  }
  return b;
}

}  // namespace tof::io::codecs
