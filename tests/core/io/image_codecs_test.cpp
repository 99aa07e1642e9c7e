// The image codecs behind core/io/image_io (libpng, libtiff, libjpeg-turbo, BMP and PNM by
// hand) against OpenCV's imgcodecs, which core used before: every variant decodes to the same
// type, size and bytes as cv::imdecode(IMREAD_UNCHANGED) gave; what core writes decodes (in
// OpenCV too) to the image written; truncated and corrupt files of each format are refused
// naming the file. The test is the only user of imgcodecs left (as the peer).
#include <ImfChannelList.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <gtest/gtest.h>
#include <jpeglib.h>
#include <sys/resource.h>
#include <unistd.h>
#include <png.h>
#include <tiffio.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <vector>

#include "core/error/errors.h"
#include "core/io/codecs/codecs.h"
#include "core/io/exr_depth.h"
#include "core/io/image_io.h"
#include "core/memory/memory_bound.h"
#include "tests/support/test_support.h"

namespace tof {
namespace {

using Bytes = std::vector<unsigned char>;

cv::Mat randomImage(int rows, int cols, int type, unsigned seed) {
  cv::Mat m(rows, cols, type);
  cv::RNG rng(seed);
  if (CV_MAT_DEPTH(type) == CV_32F || CV_MAT_DEPTH(type) == CV_64F)
    rng.fill(m, cv::RNG::UNIFORM, -1000.0, 1000.0);
  else if (CV_MAT_DEPTH(type) == CV_32S)
    rng.fill(m, cv::RNG::UNIFORM, -2000000000.0, 2000000000.0);
  else
    rng.fill(m, cv::RNG::UNIFORM, 0.0, CV_MAT_DEPTH(type) == CV_16U ? 65536.0 : 256.0);
  return m;
}

/// Same type, size and bytes (so NaN and -0 count as well).
::testing::AssertionResult sameImage(const cv::Mat& a, const cv::Mat& b) {
  if (a.type() != b.type())
    return ::testing::AssertionFailure() << "types " << io::describeImageType(a.type()) << " vs " << io::describeImageType(b.type());
  if (a.size() != b.size()) return ::testing::AssertionFailure() << "sizes " << a.size() << " vs " << b.size();
  const size_t row = static_cast<size_t>(a.cols) * a.elemSize();
  for (int y = 0; y < a.rows; ++y)
    if (std::memcmp(a.ptr(y), b.ptr(y), row) != 0) {
      int x = 0;
      while (std::memcmp(a.ptr(y) + x * a.elemSize(), b.ptr(y) + x * a.elemSize(), a.elemSize()) == 0) ++x;
      return ::testing::AssertionFailure() << "first difference at row " << y << ", column " << x;
    }
  return ::testing::AssertionSuccess();
}

/// Ours against OpenCV's on the same bytes.
void expectAsOpenCv(const Bytes& bytes, const std::string& name) {
  SCOPED_TRACE(name);
  const cv::Mat theirs = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(theirs.empty()) << "OpenCV cannot read it: not a case to compare";
  cv::Mat ours;
  try {
    ours = io::decodeImage(bytes.data(), bytes.size(), name);
  } catch (const std::exception& e) {
    FAIL() << e.what();
  }
  EXPECT_TRUE(sameImage(ours, theirs));
  // The header alone gives the same size (readImageSize: frames refused before decoding).
  try {
    EXPECT_EQ(io::imageSizeOf(bytes.data(), bytes.size(), name), ours.size()) << "header size";
  } catch (const std::exception& e) {
    ADD_FAILURE() << "header: " << e.what();
  }
}

Bytes cvEncode(const std::string& ext, const cv::Mat& m, const std::vector<int>& params = {}) {
  Bytes b;
  EXPECT_TRUE(cv::imencode(ext, m, b, params)) << ext;
  return b;
}

// --- PNG by libpng, for what imencode does not write ---

void pngWrite(png_structp png, png_bytep data, png_size_t n) {
  auto* out = static_cast<Bytes*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + n);
}
void pngFlush(png_structp) {}

/// A PNG of random samples: any colour type and bit depth, a palette of `paletteSize`, a tRNS
/// chunk of `transparent` entries (palette) or one transparent colour, Adam7 interlacing.
Bytes handPng(int colourType, int bitDepth, int w, int h, bool interlace, int paletteSize = 0, int transparent = 0,
              unsigned seed = 1) {
  Bytes out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_set_write_fn(png, &out, pngWrite, pngFlush);
  png_set_IHDR(png, info, static_cast<png_uint_32>(w), static_cast<png_uint_32>(h), bitDepth, colourType,
               interlace ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  std::mt19937 rng(seed);
  std::vector<png_color> palette;
  if (paletteSize > 0) {
    for (int i = 0; i < paletteSize; ++i)
      palette.push_back({static_cast<png_byte>(rng()), static_cast<png_byte>(rng()), static_cast<png_byte>(rng())});
    png_set_PLTE(png, info, palette.data(), paletteSize);
  }
  std::vector<png_byte> alphas;
  png_color_16 colour{};
  if (transparent > 0) {
    if (colourType == PNG_COLOR_TYPE_PALETTE) {
      for (int i = 0; i < transparent; ++i) alphas.push_back(static_cast<png_byte>(rng()));
      png_set_tRNS(png, info, alphas.data(), transparent, nullptr);
    } else {
      colour.red = colour.green = colour.blue = colour.gray = 3;
      png_set_tRNS(png, info, nullptr, 0, &colour);
    }
  }
  png_write_info(png, info);
  const int channels = colourType == PNG_COLOR_TYPE_GRAY || colourType == PNG_COLOR_TYPE_PALETTE ? 1
                       : colourType == PNG_COLOR_TYPE_GRAY_ALPHA                                  ? 2
                       : colourType == PNG_COLOR_TYPE_RGB                                         ? 3
                                                                                                  : 4;
  const size_t rowBytes = (static_cast<size_t>(w) * channels * bitDepth + 7) / 8;
  std::vector<std::vector<png_byte>> rows(static_cast<size_t>(h), std::vector<png_byte>(rowBytes));
  for (auto& r : rows)
    for (auto& b : r) b = static_cast<png_byte>(rng());
  if (colourType == PNG_COLOR_TYPE_PALETTE)  // indices inside the palette
    for (auto& r : rows)
      for (size_t i = 0; i < rowBytes; ++i)
        if (bitDepth == 8) r[i] = static_cast<png_byte>(r[i] % paletteSize);
  std::vector<png_bytep> pointers;
  for (auto& r : rows) pointers.push_back(r.data());
  png_write_image(png, pointers.data());
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return out;
}

// --- TIFF by libtiff, for what imencode does not write ---

struct TiffSpec {
  int bits = 8, samples = 1, photometric = PHOTOMETRIC_MINISBLACK, format = SAMPLEFORMAT_UINT;
  int compression = COMPRESSION_NONE, predictor = 0, planar = PLANARCONFIG_CONTIG;
  int tile = 0;  ///< tile size, 0: strips
  bool bigEndian = false;
  int extraSamples = -1;  ///< EXTRASAMPLE_* for the fourth sample, -1: no tag
  int orientation = 0;    ///< ORIENTATION_*, 0: no tag
};

Bytes handTiff(const TiffSpec& s, int w, int h, unsigned seed = 2) {
  const std::filesystem::path file = std::filesystem::temp_directory_path() / ("tof_codec_" + std::to_string(seed) + ".tif");
  TIFF* t = TIFFOpen(file.c_str(), s.bigEndian ? "wb" : "wl");
  TIFFSetField(t, TIFFTAG_IMAGEWIDTH, static_cast<std::uint32_t>(w));
  TIFFSetField(t, TIFFTAG_IMAGELENGTH, static_cast<std::uint32_t>(h));
  TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, static_cast<std::uint16_t>(s.bits));
  TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, static_cast<std::uint16_t>(s.samples));
  TIFFSetField(t, TIFFTAG_PHOTOMETRIC, static_cast<std::uint16_t>(s.photometric));
  TIFFSetField(t, TIFFTAG_SAMPLEFORMAT, static_cast<std::uint16_t>(s.format));
  TIFFSetField(t, TIFFTAG_COMPRESSION, static_cast<std::uint16_t>(s.compression));
  TIFFSetField(t, TIFFTAG_PLANARCONFIG, static_cast<std::uint16_t>(s.planar));
  if (s.predictor) TIFFSetField(t, TIFFTAG_PREDICTOR, static_cast<std::uint16_t>(s.predictor));
  if (s.orientation) TIFFSetField(t, TIFFTAG_ORIENTATION, static_cast<std::uint16_t>(s.orientation));
  if (s.extraSamples >= 0) {
    std::uint16_t e = static_cast<std::uint16_t>(s.extraSamples);
    TIFFSetField(t, TIFFTAG_EXTRASAMPLES, 1, &e);
  }
  std::mt19937 rng(seed);
  if (s.photometric == PHOTOMETRIC_PALETTE) {
    std::vector<std::uint16_t> r(1u << s.bits), g(r.size()), b(r.size());
    for (size_t i = 0; i < r.size(); ++i)
      r[i] = static_cast<std::uint16_t>(rng()), g[i] = static_cast<std::uint16_t>(rng()), b[i] = static_cast<std::uint16_t>(rng());
    TIFFSetField(t, TIFFTAG_COLORMAP, r.data(), g.data(), b.data());
  }
  const auto fill = [&](std::vector<unsigned char>& buf) {
    if (s.format == SAMPLEFORMAT_IEEEFP && s.bits == 32) {
      std::uniform_real_distribution<float> d(-5, 5);
      for (size_t i = 0; i + 4 <= buf.size(); i += 4) {
        const float v = d(rng);
        std::memcpy(&buf[i], &v, 4);
      }
    } else {
      for (auto& c : buf) c = static_cast<unsigned char>(rng());
    }
  };
  if (s.tile) {
    TIFFSetField(t, TIFFTAG_TILEWIDTH, static_cast<std::uint32_t>(s.tile));
    TIFFSetField(t, TIFFTAG_TILELENGTH, static_cast<std::uint32_t>(s.tile));
    std::vector<unsigned char> buf(static_cast<size_t>(TIFFTileSize(t)));
    for (int y = 0; y < h; y += s.tile)
      for (int x = 0; x < w; x += s.tile) {
        fill(buf);
        TIFFWriteTile(t, buf.data(), static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(y), 0, 0);
      }
  } else {
    TIFFSetField(t, TIFFTAG_ROWSPERSTRIP, static_cast<std::uint32_t>(std::max(1, h / 3)));
    std::vector<unsigned char> buf(static_cast<size_t>(TIFFScanlineSize(t)));
    const int planes = s.planar == PLANARCONFIG_SEPARATE ? s.samples : 1;
    for (int p = 0; p < planes; ++p)
      for (int y = 0; y < h; ++y) {
        fill(buf);
        TIFFWriteScanline(t, buf.data(), static_cast<std::uint32_t>(y), static_cast<std::uint16_t>(p));
      }
  }
  TIFFClose(t);
  const std::string b = test::fileBytes(file);
  std::filesystem::remove(file);
  return Bytes(b.begin(), b.end());
}

// --- JPEG by libjpeg, for CMYK ---

Bytes cmykJpeg(int w, int h) {
  jpeg_compress_struct c{};
  jpeg_error_mgr err{};
  c.err = jpeg_std_error(&err);
  jpeg_create_compress(&c);
  unsigned char* out = nullptr;
  unsigned long size = 0;
  jpeg_mem_dest(&c, &out, &size);
  c.image_width = static_cast<JDIMENSION>(w);
  c.image_height = static_cast<JDIMENSION>(h);
  c.input_components = 4;
  c.in_color_space = JCS_CMYK;
  jpeg_set_defaults(&c);
  jpeg_start_compress(&c, TRUE);
  std::vector<unsigned char> row(static_cast<size_t>(w) * 4);
  std::mt19937 rng(5);
  while (c.next_scanline < c.image_height) {
    for (auto& v : row) v = static_cast<unsigned char>(rng());
    JSAMPROW r = row.data();
    jpeg_write_scanlines(&c, &r, 1);
  }
  jpeg_finish_compress(&c);
  jpeg_destroy_compress(&c);
  Bytes b(out, out + size);
  std::free(out);
  return b;
}

/// A JPEG with an EXIF APP1 segment (little- or big-endian TIFF) saying orientation `o`.
Bytes withExifOrientation(const Bytes& jpeg, int o, bool bigEndian) {
  Bytes app1 = {0xFF, 0xE1, 0, 0, 'E', 'x', 'i', 'f', 0, 0};
  const auto put16 = [&](unsigned v) {
    if (bigEndian)
      app1.push_back(static_cast<unsigned char>(v >> 8)), app1.push_back(static_cast<unsigned char>(v & 0xff));
    else
      app1.push_back(static_cast<unsigned char>(v & 0xff)), app1.push_back(static_cast<unsigned char>(v >> 8));
  };
  const auto put32 = [&](std::uint32_t v) {
    if (bigEndian)
      put16(v >> 16), put16(v & 0xffff);
    else
      put16(v & 0xffff), put16(v >> 16);
  };
  app1.push_back(bigEndian ? 'M' : 'I'), app1.push_back(bigEndian ? 'M' : 'I');
  put16(42);
  put32(8);
  put16(1);       // one entry
  put16(0x0112);  // Orientation
  put16(3);       // SHORT
  put32(1);
  put16(static_cast<unsigned>(o));
  put16(0);
  put32(0);  // no next IFD
  const size_t len = app1.size() - 2;
  app1[2] = static_cast<unsigned char>(len >> 8), app1[3] = static_cast<unsigned char>(len & 0xff);
  Bytes out;
  out.reserve(jpeg.size() + app1.size());
  for (size_t i = 0; i < jpeg.size(); ++i) {
    out.push_back(jpeg[i]);
    if (i == 1)
      for (unsigned char c : app1) out.push_back(c);
  }
  return out;
}

// --- BMP by hand ---

void le16(Bytes& b, unsigned v) { b.push_back(static_cast<unsigned char>(v & 0xff)), b.push_back(static_cast<unsigned char>(v >> 8)); }
void le32(Bytes& b, std::uint32_t v) { le16(b, v & 0xffff), le16(b, v >> 16); }

/// A BMP with a 40-byte header: `bpp` bits, `compression` 0 (RGB) or 3 (bitfields with
/// `masks`), a random palette of `colours` entries (grey when `greyPalette`), random pixels.
Bytes handBmp(int bpp, int w, int h, int compression = 0, std::vector<std::uint32_t> masks = {}, int colours = 0,
              bool greyPalette = false, unsigned seed = 3) {
  std::mt19937 rng(seed);
  const size_t stride = ((static_cast<size_t>(w) * bpp + 31) / 32) * 4;
  const int paletteEntries = bpp <= 8 ? (colours ? colours : 1 << bpp) : 0;
  const std::uint32_t offset = 14 + 40 + static_cast<std::uint32_t>(masks.size() * 4) + static_cast<std::uint32_t>(paletteEntries * 4);
  Bytes b = {'B', 'M'};
  le32(b, offset + static_cast<std::uint32_t>(stride * static_cast<size_t>(std::abs(h))));
  le32(b, 0);
  le32(b, offset);
  le32(b, 40);
  le32(b, static_cast<std::uint32_t>(w));
  le32(b, static_cast<std::uint32_t>(h));
  le16(b, 1);
  le16(b, static_cast<unsigned>(bpp));
  le32(b, static_cast<std::uint32_t>(compression));
  le32(b, 0), le32(b, 2835), le32(b, 2835);
  le32(b, static_cast<std::uint32_t>(colours));
  le32(b, 0);
  for (std::uint32_t m : masks) le32(b, m);
  for (int i = 0; i < paletteEntries; ++i) {
    const unsigned char g = static_cast<unsigned char>(rng());
    if (greyPalette)
      b.push_back(g), b.push_back(g), b.push_back(g);
    else
      b.push_back(static_cast<unsigned char>(rng())), b.push_back(static_cast<unsigned char>(rng())), b.push_back(g);
    b.push_back(0);
  }
  for (size_t i = 0; i < stride * static_cast<size_t>(std::abs(h)); ++i) {
    unsigned char v = static_cast<unsigned char>(rng());
    if (bpp == 8 && colours) v = static_cast<unsigned char>(v % colours);
    b.push_back(v);
  }
  return b;
}

Bytes text(const std::string& s) { return Bytes(s.begin(), s.end()); }

// ------------------------------------------------------------------------------------------

TEST(ImageCodecs, PngAsOpenCvRead) {
  for (int type : {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1, CV_16UC3, CV_16UC4})
    expectAsOpenCv(cvEncode(".png", randomImage(37, 53, type, 7)), "imencode " + io::describeImageType(type));
  // what imencode does not write: palettes (with and without transparency, 1 to 8 bits), grey
  // with alpha, low bit depths, a transparent colour, 16-bit grey with alpha, Adam7
  expectAsOpenCv(handPng(PNG_COLOR_TYPE_PALETTE, 8, 40, 30, false, 200), "palette 8-bit");
  expectAsOpenCv(handPng(PNG_COLOR_TYPE_PALETTE, 8, 40, 30, false, 200, 100), "palette 8-bit with tRNS");
  expectAsOpenCv(handPng(PNG_COLOR_TYPE_PALETTE, 4, 41, 30, false, 16), "palette 4-bit");
  expectAsOpenCv(handPng(PNG_COLOR_TYPE_PALETTE, 2, 43, 30, false, 4, 2), "palette 2-bit with tRNS");
  expectAsOpenCv(handPng(PNG_COLOR_TYPE_PALETTE, 1, 45, 30, false, 2), "palette 1-bit");
  expectAsOpenCv(handPng(PNG_COLOR_TYPE_GRAY, 1, 45, 30, false), "grey 1-bit");
  expectAsOpenCv(handPng(PNG_COLOR_TYPE_GRAY, 2, 45, 30, false), "grey 2-bit");
  expectAsOpenCv(handPng(PNG_COLOR_TYPE_GRAY, 4, 45, 30, false), "grey 4-bit");
  expectAsOpenCv(handPng(PNG_COLOR_TYPE_GRAY, 8, 45, 30, false, 0, 1), "grey with a transparent value");
  expectAsOpenCv(handPng(PNG_COLOR_TYPE_GRAY_ALPHA, 8, 45, 30, false), "grey + alpha 8-bit");
  expectAsOpenCv(handPng(PNG_COLOR_TYPE_GRAY_ALPHA, 16, 45, 30, false), "grey + alpha 16-bit");
  expectAsOpenCv(handPng(PNG_COLOR_TYPE_RGB, 8, 45, 30, false, 0, 1), "RGB with a transparent colour");
  expectAsOpenCv(handPng(PNG_COLOR_TYPE_RGB, 16, 45, 30, false, 0, 1), "RGB 16-bit with a transparent colour");
  expectAsOpenCv(handPng(PNG_COLOR_TYPE_RGB_ALPHA, 8, 45, 30, true), "RGBA interlaced");
  expectAsOpenCv(handPng(PNG_COLOR_TYPE_GRAY, 16, 45, 30, true), "grey 16-bit interlaced");
  expectAsOpenCv(handPng(PNG_COLOR_TYPE_PALETTE, 8, 45, 30, true, 256, 256), "palette interlaced, all transparent");
}

TEST(ImageCodecs, TiffAsOpenCvRead) {
  for (int type : {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1, CV_16UC3, CV_16UC4, CV_32FC1, CV_32FC3, CV_32FC4, CV_64FC1, CV_32SC1})
    expectAsOpenCv(cvEncode(".tiff", randomImage(37, 53, type, 8)), "imencode " + io::describeImageType(type));
  // float depth with NaN and infinities, as recordings hold it
  cv::Mat depth = randomImage(20, 30, CV_32FC1, 9);
  depth.at<float>(3, 4) = NAN, depth.at<float>(5, 6) = INFINITY, depth.at<float>(7, 8) = -0.0f;
  expectAsOpenCv(cvEncode(".tiff", depth), "float with NaN");
  TiffSpec s;
  s.bits = 32, s.format = SAMPLEFORMAT_IEEEFP, s.compression = COMPRESSION_LZW, s.predictor = 3;
  expectAsOpenCv(handTiff(s, 50, 31), "float, LZW, floating-point predictor");
  s.compression = COMPRESSION_ADOBE_DEFLATE, s.predictor = 0, s.tile = 16;
  expectAsOpenCv(handTiff(s, 50, 31), "float, deflate, tiled");
  s = TiffSpec{};
  s.bits = 16, s.bigEndian = true, s.compression = COMPRESSION_PACKBITS;
  expectAsOpenCv(handTiff(s, 50, 31), "16-bit big-endian PackBits");
  s.bits = 16, s.samples = 3, s.photometric = PHOTOMETRIC_RGB, s.tile = 16, s.bigEndian = false, s.compression = COMPRESSION_LZW,
  s.predictor = 2;
  expectAsOpenCv(handTiff(s, 50, 31), "16-bit RGB tiled LZW");
  s = TiffSpec{};
  s.photometric = PHOTOMETRIC_MINISWHITE;
  expectAsOpenCv(handTiff(s, 50, 31), "8-bit min-is-white");
  s.bits = 1;
  expectAsOpenCv(handTiff(s, 50, 31), "1-bit min-is-white");
  s = TiffSpec{};
  s.photometric = PHOTOMETRIC_PALETTE;
  expectAsOpenCv(handTiff(s, 50, 31), "8-bit palette");
  s.bits = 4;  // OpenCV 4.6 did not read 4-bit palettes; read here
  const Bytes four = handTiff(s, 50, 31);
  EXPECT_EQ(io::decodeImage(four.data(), four.size(), "4-bit palette").type(), CV_8UC3);
  s = TiffSpec{};
  s.samples = 3, s.photometric = PHOTOMETRIC_RGB, s.planar = PLANARCONFIG_SEPARATE;
  expectAsOpenCv(handTiff(s, 50, 31), "8-bit RGB in separate planes");
  s = TiffSpec{};
  s.samples = 4, s.photometric = PHOTOMETRIC_RGB, s.extraSamples = EXTRASAMPLE_UNASSALPHA;
  expectAsOpenCv(handTiff(s, 50, 31), "8-bit RGBA, unassociated alpha");
  s.extraSamples = EXTRASAMPLE_ASSOCALPHA;
  expectAsOpenCv(handTiff(s, 50, 31), "8-bit RGBA, associated alpha");
  // 8-bit images are read a strip (or a row of tiles) at a time: every orientation, strips and tiles
  // (tiles compared without a left-right flip: OpenCV 4.6's tile reader differs there, as this one did before)
  for (int o = ORIENTATION_TOPLEFT; o <= ORIENTATION_LEFTBOT; ++o)
    for (int tile : {0, 16}) {
      const bool mirrored = o == ORIENTATION_TOPRIGHT || o == ORIENTATION_BOTRIGHT || o == ORIENTATION_RIGHTTOP ||
                            o == ORIENTATION_RIGHTBOT;
      if (tile && mirrored) continue;
      s = TiffSpec{};
      s.samples = 3, s.photometric = PHOTOMETRIC_RGB, s.orientation = o, s.tile = tile, s.compression = COMPRESSION_LZW;
      expectAsOpenCv(handTiff(s, 50, 31), "8-bit RGB, orientation " + std::to_string(o) + (tile ? ", tiled" : ", 3 strips"));
    }
}

/// The file offsets of a little-endian TIFF's strips (tag 273), to damage them.
std::vector<size_t> tiffStripOffsetPositions(const Bytes& b) {
  const auto u16 = [&](size_t p) { return static_cast<size_t>(b[p] | b[p + 1] << 8); };
  const auto u32 = [&](size_t p) { return u16(p) | u16(p + 2) << 16; };
  const size_t ifd = u32(4);
  for (size_t i = 0, n = u16(ifd); i < n; ++i) {
    const size_t e = ifd + 2 + 12 * i;
    if (u16(e) != 273) continue;
    const size_t type = u16(e + 2), count = u32(e + 4), width = type == 3 ? 2 : 4;
    const size_t at = count * width <= 4 ? e + 8 : u32(e + 8);
    std::vector<size_t> out;
    for (size_t k = 0; k < count; ++k) out.push_back(at + k * width);
    return out;
  }
  return {};
}

// Review finding 4: a damaged strip of an 8-bit TIFF of several strips was passed over (libtiff's
// RGBA interface without stop-on-error) and the image returned with the strip left black.
TEST(ImageCodecs, DamagedStripOfAnEightBitTiffIsRefused) {
  for (const bool colour : {false, true}) {
    TiffSpec s;
    if (colour) s.samples = 3, s.photometric = PHOTOMETRIC_RGB;
    const Bytes good = handTiff(s, 40, 30);  // rows per strip 10: three strips
    ASSERT_NO_THROW(io::decodeImage(good.data(), good.size(), "good.tif"));
    const std::vector<size_t> at = tiffStripOffsetPositions(good);
    ASSERT_EQ(at.size(), 3u);
    for (size_t strip : {size_t{1}, size_t{2}}) {
      SCOPED_TRACE("strip " + std::to_string(strip) + (colour ? ", RGB" : ", grey"));
      // the strip's data starts 100 bytes before the end of the file: it ends early
      Bytes cut = good;
      const std::uint32_t offset = static_cast<std::uint32_t>(cut.size() - 100);
      for (int k = 0; k < 4; ++k) cut[at[strip] + static_cast<size_t>(k)] = static_cast<unsigned char>(offset >> (8 * k));
      try {
        const cv::Mat m = io::decodeImage(cut.data(), cut.size(), "cut.tif");
        ADD_FAILURE() << "read as a " << m.cols << "x" << m.rows << " image";
      } catch (const BadInputError& e) {
        EXPECT_EQ(e.where(), "cut.tif");
        EXPECT_NE(std::string(e.what()).find("TIFF"), std::string::npos) << e.what();
      }
    }
  }
  // LZW data of a middle strip overwritten
  TiffSpec s;
  s.compression = COMPRESSION_LZW;
  Bytes lzw = handTiff(s, 40, 30);
  const std::vector<size_t> at = tiffStripOffsetPositions(lzw);
  ASSERT_EQ(at.size(), 3u);
  const size_t middle = lzw[at[1]] | lzw[at[1] + 1] << 8 | lzw[at[1] + 2] << 16;
  for (size_t k = 0; k < 40; ++k) lzw[middle + k] = 0xff;
  EXPECT_THROW(io::decodeImage(lzw.data(), lzw.size(), "lzw.tif"), BadInputError);
}

TEST(ImageCodecs, JpegAsOpenCvRead) {
  const cv::Mat colour = randomImage(48, 64, CV_8UC3, 10);
  cv::Mat smooth;
  cv::resize(randomImage(6, 8, CV_8UC3, 11), smooth, cv::Size(64, 48), 0, 0, cv::INTER_LINEAR);
  expectAsOpenCv(cvEncode(".jpg", colour), "colour q95");
  expectAsOpenCv(cvEncode(".jpg", smooth, {cv::IMWRITE_JPEG_QUALITY, 40}), "colour q40");
  expectAsOpenCv(cvEncode(".jpg", smooth, {cv::IMWRITE_JPEG_PROGRESSIVE, 1}), "progressive");
  expectAsOpenCv(cvEncode(".jpg", smooth, {cv::IMWRITE_JPEG_OPTIMIZE, 1, cv::IMWRITE_JPEG_RST_INTERVAL, 2}), "optimised, restarts");
  expectAsOpenCv(cvEncode(".jpg", randomImage(47, 61, CV_8UC1, 12)), "grey, odd size");
  expectAsOpenCv(cmykJpeg(40, 24), "CMYK");
}

TEST(ImageCodecs, ExifRotatedJpegIsNotTurnedAsImreadUnchangedDidNot) {
  cv::Mat image(24, 40, CV_8UC3);
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x) {
      image.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(x * 6), static_cast<uchar>(y * 10), 128);
    }
  const Bytes plain = cvEncode(".jpg", image);
  for (int o = 1; o <= 8; ++o)
    for (bool big : {false, true}) {
      const Bytes rotated = withExifOrientation(plain, o, big);
      SCOPED_TRACE("orientation " + std::to_string(o) + (big ? " (Motorola)" : " (Intel)"));
      EXPECT_EQ(io::codecs::jpegExifOrientation(rotated.data(), rotated.size()), o);
      // readImageChecked as cv::imread(IMREAD_UNCHANGED) (core, tofcli calibrate): stored orientation
      expectAsOpenCv(rotated, "EXIF");
      EXPECT_TRUE(sameImage(io::decodeImage(rotated.data(), rotated.size(), "x"), cv::imdecode(plain, cv::IMREAD_UNCHANGED)));
      // the Azure Kinect MJPEG path as cv::imdecode(IMREAD_COLOR): turned
      const cv::Mat turned = io::codecs::decodeJpeg(rotated.data(), rotated.size(), true);
      EXPECT_TRUE(sameImage(turned, cv::imdecode(rotated, cv::IMREAD_COLOR)));
      if (o >= 5) {
        EXPECT_EQ(turned.size(), cv::Size(24, 40));
      }
    }
  // IMREAD_COLOR of a grey JPEG: three channels
  const Bytes grey = cvEncode(".jpg", randomImage(16, 16, CV_8UC1, 13));
  EXPECT_TRUE(sameImage(io::codecs::decodeJpeg(grey.data(), grey.size(), true), cv::imdecode(grey, cv::IMREAD_COLOR)));
}

// Review finding 3: an IFD offset near 2^32 wrapped the bounds check (uint32 arithmetic) and the
// orientation was read 4 GB past the segment.
TEST(ImageCodecs, ExifOffsetsPastTheSegmentAreIgnored) {
  const Bytes jpeg = cvEncode(".jpg", randomImage(16, 24, CV_8UC3, 7));
  for (const bool big : {false, true})
    for (const std::uint32_t ifd : {0xFFFFFFFEu, 0xFFFFFFFFu, 0xFFFFFFF0u, 0x7FFFFFFFu, 21u, 22u}) {
      SCOPED_TRACE(ifd);
      Bytes b = withExifOrientation(jpeg, 6, big);
      // the IFD offset: after FF D8, the APP1 marker and length (4), "Exif\0\0" (6) and "II*\0" (4)
      for (int i = 0; i < 4; ++i)
        b[2 + 4 + 6 + 4 + static_cast<size_t>(i)] = static_cast<unsigned char>(ifd >> (8 * (big ? 3 - i : i)));
      EXPECT_EQ(io::codecs::jpegExifOrientation(b.data(), b.size()), 1);
      EXPECT_EQ(io::decodeImage(b.data(), b.size(), "exif.jpg").size(), cv::Size(24, 16));
    }
  EXPECT_EQ(io::codecs::jpegExifOrientation(withExifOrientation(jpeg, 6, true).data(), withExifOrientation(jpeg, 6, true).size()), 6);
}

TEST(ImageCodecs, BmpAsOpenCvRead) {
  for (int type : {CV_8UC1, CV_8UC3, CV_8UC4})
    expectAsOpenCv(cvEncode(".bmp", randomImage(37, 53, type, 14)), "imencode " + io::describeImageType(type));
  expectAsOpenCv(handBmp(1, 45, 30), "1-bit colour palette");
  expectAsOpenCv(handBmp(1, 45, 30, 0, {}, 0, true), "1-bit grey palette");
  expectAsOpenCv(handBmp(4, 45, 30), "4-bit");
  expectAsOpenCv(handBmp(8, 45, 30, 0, {}, 100), "8-bit, 100 colours");
  expectAsOpenCv(handBmp(8, 45, 30, 0, {}, 0, true), "8-bit grey palette");
  expectAsOpenCv(handBmp(16, 45, 30), "16-bit 555");
  expectAsOpenCv(handBmp(16, 45, 30, 3, {0xf800, 0x7e0, 0x1f}), "16-bit 565 bitfields");
  expectAsOpenCv(handBmp(16, 45, 30, 3, {0x7c00, 0x3e0, 0x1f}), "16-bit 555 bitfields");
  expectAsOpenCv(handBmp(24, 45, -30), "24-bit top-down");
  expectAsOpenCv(handBmp(24, 45, 30), "24-bit");
  expectAsOpenCv(handBmp(32, 45, 30), "32-bit");
  expectAsOpenCv(handBmp(32, 45, 30, 3, {0xff0000, 0xff00, 0xff}), "32-bit bitfields");
}

TEST(ImageCodecs, PnmAsOpenCvRead) {
  expectAsOpenCv(cvEncode(".pgm", randomImage(37, 53, CV_8UC1, 15)), "P5 8-bit");
  expectAsOpenCv(cvEncode(".pgm", randomImage(37, 53, CV_16UC1, 16)), "P5 16-bit");
  expectAsOpenCv(cvEncode(".ppm", randomImage(37, 53, CV_8UC3, 17)), "P6 8-bit");
  expectAsOpenCv(cvEncode(".ppm", randomImage(37, 53, CV_16UC3, 18)), "P6 16-bit");
  expectAsOpenCv(cvEncode(".pgm", randomImage(7, 5, CV_8UC1, 19), {cv::IMWRITE_PXM_BINARY, 0}), "P2 from OpenCV");
  expectAsOpenCv(cvEncode(".ppm", randomImage(7, 5, CV_16UC3, 20), {cv::IMWRITE_PXM_BINARY, 0}), "P3 16-bit from OpenCV");
  expectAsOpenCv(cvEncode(".pbm", randomImage(7, 13, CV_8UC1, 21)), "P4 from OpenCV");
  expectAsOpenCv(text("P1\n# a comment\n3 2\n1 0 1\n0 1 0\n"), "P1");
  expectAsOpenCv(text("P1\n4 2\n10100101\n"), "P1 without spaces");
  expectAsOpenCv(text("P2\n3 2\n100\n0 50 100\n7 99 200\n"), "P2 maximum 100 (scaled, clamped)");
  expectAsOpenCv(text("P2 # comment after magic\n2 2 1000\n0 1000\n500 999\n"), "P2 16-bit");
  expectAsOpenCv(text("P3\n2 1\n15\n15 0 0  0 7 15\n"), "P3 maximum 15");
  Bytes raw = text("P5\n4 2\n2047\n");  // raw NYU depth: 11 bits, big-endian
  for (int i = 0; i < 8; ++i) raw.push_back(static_cast<unsigned char>(i)), raw.push_back(static_cast<unsigned char>(0x10 * i));
  expectAsOpenCv(raw, "P5 11-bit");
  Bytes low = text("P5\n3 1\n100\n");  // binary samples are not scaled
  low.push_back(0), low.push_back(50), low.push_back(100);
  expectAsOpenCv(low, "P5 maximum 100");
}

/// Every image in ../shared/data (real files from cameras, datasets and tools): as OpenCV read it.
TEST(ImageCodecs, RealFilesAsOpenCvRead) {
  const std::string root = test::sharedDataDir();
  if (root.empty()) GTEST_SKIP() << "needs ../shared/data (absent here)";
  int files = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (io::codecs::formatOfExtension(ext) == io::codecs::Format::Unknown) continue;
    const std::string b = test::fileBytes(e.path());
    expectAsOpenCv(Bytes(b.begin(), b.end()), e.path().string());
    ++files;
  }
  EXPECT_GT(files, 300);
}

TEST(ImageCodecs, WrittenImagesReadBackInOpenCvAndHere) {
  test::TempDir dir;
  struct Case {
    const char* ext;
    std::vector<int> types;
  };
  const std::vector<Case> lossless = {
      {".png", {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1, CV_16UC3, CV_16UC4}},
      {".tiff", {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1, CV_16UC3, CV_16UC4, CV_32FC1, CV_32FC3, CV_64FC1, CV_32SC1}},
      {".tif", {CV_32FC1}},
      {".bmp", {CV_8UC1, CV_8UC3}},
      {".pgm", {CV_8UC1, CV_16UC1}},
      {".ppm", {CV_8UC3, CV_16UC3}},
      {".pnm", {CV_8UC1, CV_16UC3}},
  };
  for (const Case& c : lossless)
    for (int type : c.types) {
      const std::string name = std::string("img_") + std::to_string(type) + c.ext;
      SCOPED_TRACE(name);
      const cv::Mat m = randomImage(29, 31, type, static_cast<unsigned>(type) + 100);
      io::writeImageAtomic(dir.str(name), m);
      EXPECT_TRUE(sameImage(io::readImageChecked(dir.str(name), {}), m));
      EXPECT_TRUE(sameImage(cv::imread(dir.str(name), cv::IMREAD_UNCHANGED), m));
    }
  // BGRA as BMP: 32 bits, read back (by OpenCV as by us) without the alpha channel
  const cv::Mat bgra = randomImage(9, 11, CV_8UC4, 30);
  io::writeImageAtomic(dir.str("a.bmp"), bgra);
  cv::Mat bgr;
  cv::cvtColor(bgra, bgr, cv::COLOR_BGRA2BGR);
  EXPECT_TRUE(sameImage(io::readImageChecked(dir.str("a.bmp"), {}), bgr));
  EXPECT_TRUE(sameImage(cv::imread(dir.str("a.bmp"), cv::IMREAD_UNCHANGED), bgr));
  // JPEG with OpenCV's settings: the same bytes as imencode, so the same pixels
  for (int type : {CV_8UC1, CV_8UC3}) {
    const cv::Mat m = randomImage(29, 31, type, 31);
    EXPECT_EQ(io::encodeImage(m, ".jpg"), cvEncode(".jpg", m)) << io::describeImageType(type);
  }
  EXPECT_EQ(io::encodeImage(bgra, ".jpeg"), cvEncode(".jpg", bgra)) << "BGRA as JPEG: alpha dropped";
  // PNG as imencode tunes it (speed, RLE): the same bytes too
  for (int type : {CV_8UC1, CV_8UC3, CV_16UC1})
    EXPECT_EQ(io::encodeImage(randomImage(29, 31, type, 32), ".png"), cvEncode(".png", randomImage(29, 31, type, 32)))
        << io::describeImageType(type);
}

TEST(ImageCodecs, UnwritableTypesAndExtensionsAreRefusedNamingTheFile) {
  test::TempDir dir;
  const auto refused = [&](const std::string& name, const cv::Mat& m, const std::string& says) {
    try {
      io::writeImageAtomic(dir.str(name), m);
      ADD_FAILURE() << name << " was written";
    } catch (const WriteError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(dir.str(name)));
  };
  refused("f.png", cv::Mat(4, 4, CV_32FC1, cv::Scalar(1)), "32-bit float");
  refused("f.jpg", cv::Mat(4, 4, CV_16UC1, cv::Scalar(1)), "16-bit unsigned");
  refused("f.bmp", cv::Mat(4, 4, CV_16UC3, cv::Scalar(1)), "BMP");
  refused("f.pgm", cv::Mat(4, 4, CV_8UC3, cv::Scalar(1)), "PGM holds one channel");
  refused("f.webp", cv::Mat(4, 4, CV_8UC3, cv::Scalar(1)), ".webp");
  refused("f", cv::Mat(4, 4, CV_8UC3, cv::Scalar(1)), "cannot encode");
}

/// Truncated and corrupt files of each format: refused with the file's name and what is wrong,
/// never an image (OpenCV gave a part-grey image for a cut JPEG and nothing to say for the rest).
TEST(ImageCodecs, TruncatedAndCorruptFilesOfEachFormatAreRefusedNamingTheFile) {
  test::TempDir dir;
  const cv::Mat colour = randomImage(40, 50, CV_8UC3, 40);
  struct Good {
    std::string name;
    Bytes bytes;
  };
  const std::vector<Good> good = {
      {"a.png", cvEncode(".png", colour)},
      {"a16.png", cvEncode(".png", randomImage(40, 50, CV_16UC1, 41))},
      {"palette.png", handPng(PNG_COLOR_TYPE_PALETTE, 8, 40, 30, false, 200, 10)},
      {"a.tiff", cvEncode(".tiff", colour)},
      {"depth.tiff", cvEncode(".tiff", randomImage(40, 50, CV_32FC1, 42))},
      {"a.jpg", cvEncode(".jpg", colour)},
      {"a.bmp", cvEncode(".bmp", colour)},
      {"g.bmp", cvEncode(".bmp", randomImage(40, 50, CV_8UC1, 43))},
      {"a.ppm", cvEncode(".ppm", colour)},
      {"a16.pgm", cvEncode(".pgm", randomImage(40, 50, CV_16UC1, 44))},
      {"ascii.pgm", text("P2\n3 2\n255\n1 2 3\n4 5 6\n")},
  };
  const auto expectRefused = [&](const std::string& name, const Bytes& bytes, const std::vector<std::string>& says) {
    {
      std::ofstream(dir.str(name), std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()),
                                                            static_cast<std::streamsize>(bytes.size()));
    }
    try {
      const cv::Mat m = io::readImageChecked(dir.str(name), {0, 0, -1, "colour"});
      ADD_FAILURE() << name << " was read as a " << m.cols << "x" << m.rows << " image";
    } catch (const BadInputError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(e.where(), dir.str(name));
      EXPECT_NE(msg.find(dir.str(name)), std::string::npos) << msg;
      bool any = false;
      for (const std::string& s : says) any = any || msg.find(s) != std::string::npos;
      EXPECT_TRUE(any) << msg;
    }
  };
  for (const Good& g : good) {
    SCOPED_TRACE(g.name);
    ASSERT_NO_THROW(io::decodeImage(g.bytes.data(), g.bytes.size(), g.name));
    // cut after the signature, in the header, in the middle, five bytes short of the end (one
    // byte may leave the pixels whole: a JPEG's EOI, a BMP row's padding, a TIFF's next-IFD link)
    for (size_t keep : {size_t{6}, size_t{30}, g.bytes.size() / 2, g.bytes.size() - 5}) {
      if (keep >= g.bytes.size()) continue;
      expectRefused("cut_" + std::to_string(keep) + "_" + g.name, Bytes(g.bytes.begin(), g.bytes.begin() + static_cast<long>(keep)),
                    {"truncated", "corrupt"});
    }
  }
  // corrupt: damaged data behind an intact signature
  Bytes png = good[0].bytes;
  png[png.size() / 2] ^= 0xff;  // inside IDAT: its CRC no longer matches
  expectRefused("crc.png", png, {"corrupt PNG"});
  Bytes pngHeader = good[0].bytes;
  pngHeader[16] = 0xff;  // IHDR width 4 billion
  expectRefused("width.png", pngHeader, {"corrupt PNG"});
  Bytes jpg = good[5].bytes;
  for (size_t i = 0; i + 1 < jpg.size(); ++i)
    if (jpg[i] == 0xFF && jpg[i + 1] == 0xC0) {  // SOF0: precision 8 -> 3
      jpg[i + 4] = 3;
      break;
    }
  expectRefused("precision.jpg", jpg, {"corrupt JPEG"});
  Bytes tiff = good[3].bytes;
  std::uint32_t ifd = 0;
  std::memcpy(&ifd, tiff.data() + 4, 4);
  tiff[ifd] = 0xff, tiff[ifd + 1] = 0xff;  // 65535 directory entries
  expectRefused("ifd.tiff", tiff, {"corrupt TIFF", "truncated TIFF"});
  Bytes bmp = good[6].bytes;
  bmp[14] = 7;  // a bitmap header of 7 bytes
  expectRefused("header.bmp", bmp, {"corrupt BMP"});
  Bytes bmpDepth = good[6].bytes;
  bmpDepth[28] = 7;  // 7 bits per pixel
  expectRefused("depth.bmp", bmpDepth, {"not read", "BMP"});
  expectRefused("maxval.pgm", text("P5\n3 2\nx\n123456"), {"corrupt PNM"});
  expectRefused("huge.pgm", text("P5\n3 2\n70000\n123456"), {"corrupt PNM"});
  expectRefused("p7.pam", text("P7\nWIDTH 1\n"), {"corrupt or not a readable image"});
  expectRefused("empty.png", {}, {"empty"});
  expectRefused("text.png", text("not an image at all"), {"neither PNG, TIFF, JPEG, BMP nor PNM"});
}

// --- little memory: a child process whose address space may grow by 1.5 GB only ---

/// Runs `read` in a child process that cannot allocate more than 1.5 GB beyond what it has (as on
/// a small machine, where what a tiny file's header declares does not fit), and expects it to end
/// in BadInputError naming `name` and saying `says`; anything else escaping fails the test.
template <typename Read>
[[noreturn]] void readWithLittleMemory(const std::string& name, const std::string& says, Read read) {
  long pages = 0;
  if (std::FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld", &pages) != 1) pages = 0;
    std::fclose(f);
  }
  const rlim_t limit = static_cast<rlim_t>(pages) * static_cast<rlim_t>(sysconf(_SC_PAGESIZE)) + (rlim_t{3} << 29);
  const rlimit r{limit, limit};
  if (pages == 0 || setrlimit(RLIMIT_AS, &r) != 0) std::_Exit(5);
  try {
    read();
    std::fprintf(stderr, "accepted\n");
    std::_Exit(2);
  } catch (const BadInputError& e) {
    const std::string msg = e.what();
    if (e.where() == name && msg.find(says) != std::string::npos) std::_Exit(0);
    std::fprintf(stderr, "refused as: %s\n", e.what());
    std::_Exit(3);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "escaped (not a tof::Error): %s\n", e.what());
    std::_Exit(4);
  }
}

/// Runs `read` in a child process that cannot allocate more than 1.5 GB beyond what it has (as on
/// a small machine, where what a tiny file's header declares does not fit), and expects it to end
/// in BadInputError naming `name` and saying `says`; anything else escaping fails the test.
template <typename Read>
void expectRefusedWithLittleMemory(const std::string& name, const std::string& says, Read read) {
  SCOPED_TRACE(name);
  EXPECT_EXIT(readWithLittleMemory(name, says, read), ::testing::ExitedWithCode(0), "");
}

void expectImageRefusedWithLittleMemory(const Bytes& bytes, const std::string& name, const std::string& says) {
  expectRefusedWithLittleMemory(name, says, [&] { io::decodeImage(bytes.data(), bytes.size(), name); });
}

/// A PNG's signature, IHDR and the start of its image data, no more.
Bytes pngHeaderOnly(std::uint32_t w, std::uint32_t h, int bitDepth, int colourType) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  Bytes out;
  png_set_write_fn(png, &out, pngWrite, pngFlush);
  png_set_IHDR(png, info, w, h, bitDepth, colourType, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_destroy_write_struct(&png, &info);
  // the start of an IDAT chunk (png_read_info stops at its tag): two bytes of a zlib stream
  const Bytes idat = {0, 0, 0, 2, 'I', 'D', 'A', 'T', 0x78, 0x9c, 0, 0, 0, 0};
  out.insert(out.end(), idat.begin(), idat.end());
  return out;
}

// Review finding 6: a PNM row's sample count W x channels overflowed an int (an ASCII PPM of 715
// million pixels was returned unread), and the image was allocated before the file was seen to
// hold its samples.
TEST(ImageCodecs, PnmSampleCountsAreCheckedAgainstTheFileBeforeAllocating) {
  expectImageRefusedWithLittleMemory(text("P3\n715827883 1\n255\n1 2 3\n"), "wide.ppm", "truncated PNM");
  expectImageRefusedWithLittleMemory(text("P6\n30000 30000\n255\n123456"), "big.ppm", "truncated PNM");
  expectImageRefusedWithLittleMemory(text("P2\n30000 30000\n65535\n1 2 3"), "big.pgm", "truncated PNM");
  expectImageRefusedWithLittleMemory(text("P4\n30000 30000\n\xff\xff"), "big.pbm", "truncated PNM");
  // what fits is read as before: the last ASCII sample may end the file
  const Bytes fits = text("P2\n3 1\n255\n1 2 3"), short_ = text("P2\n3 1\n255\n1 2");
  EXPECT_EQ(io::decodeImage(fits.data(), fits.size(), "a.pgm").cols, 3);
  EXPECT_THROW(io::decodeImage(short_.data(), short_.size(), "b.pgm"), BadInputError);
}

// Review finding 8: only CodecError was turned into BadInputError, so an allocation that failed
// (std::bad_alloc, cv::Exception) left decodeImage without the file's name, and the GUI, which
// catches tof::Error, ended. TIFF wrote a W x H RGBA buffer (3.6 GB here) for a tiny file; OpenEXR
// allowed data windows of 65536^2 pixels. One pixel limit (2^30) for every format.
TEST(ImageCodecs, ImagesLargerThanMemoryAreRefusedNamingTheFile) {
  // a PNG header of 30000 x 30000 16-bit RGBA pixels (7.2 GB) and no data
  expectImageRefusedWithLittleMemory(pngHeaderOnly(30000, 30000, 16, PNG_COLOR_TYPE_RGB_ALPHA), "big.png",
                                     "too large for the memory available");
  // an 8-bit TIFF of 30000 x 30000 pixels whose strips are missing
  {
    const std::filesystem::path file = std::filesystem::temp_directory_path() / "tof_codec_big.tif";
    TIFF* t = TIFFOpen(file.c_str(), "w");
    TIFFSetField(t, TIFFTAG_IMAGEWIDTH, 30000u);
    TIFFSetField(t, TIFFTAG_IMAGELENGTH, 30000u);
    TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, 8);
    TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, 1);
    TIFFSetField(t, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
    TIFFSetField(t, TIFFTAG_ROWSPERSTRIP, 1u);
    std::vector<unsigned char> row(30000, 7);
    for (std::uint32_t y = 0; y < 3; ++y) TIFFWriteScanline(t, row.data(), y, 0);
    TIFFClose(t);
    const std::string b = test::fileBytes(file);
    std::filesystem::remove(file);
    expectImageRefusedWithLittleMemory(Bytes(b.begin(), b.end()), "big.tif", "TIFF");
  }
  // one limit, one message
  for (const char* header : {"P5\n40000 40000\n255\n", "P5\n2147483647 2147483647\n255\n"}) {
    const Bytes b = text(header);
    try {
      io::decodeImage(b.data(), b.size(), "huge.pgm");
      ADD_FAILURE() << header;
    } catch (const UnsupportedFormatError& e) {
      EXPECT_NE(std::string(e.what()).find("PNM of "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("pixels is larger than the 2^30 pixels read"), std::string::npos) << e.what();
    }
  }
  // an OpenEXR depth image of 40001 x 40001 pixels (1.6 billion; the planes were allocated before)
  test::TempDir dir;
  const std::string exr = dir.str("big.exr");
  {
    Imf::Header h(40001, 40001);
    h.channels().insert("Z", Imf::Channel(Imf::FLOAT));
    Imf::OutputFile f(exr.c_str(), h);
  }
  expectRefusedWithLittleMemory(exr, "pixels is larger than the 2^30 pixels read", [&] { io::readExrDepth(exr); });
}

// Issue 21 item 5: the 2^30-pixel limit alone let a header ask for up to 8 GiB (16-bit RGBA),
// which a smaller machine's kernel answers by ending the program halfway through the decoding.
// Every decoder now weighs the decoded size against the machine's memory before allocating. The
// machine is made 8 MiB small (overrideMachineMemory); real 2048 x 2048 images of each format then
// fit as 8-bit grey (4 MiB) and are refused, naming the file and both sizes, as colour (12 MiB),
// 16-bit RGBA (32 MiB) or float (16 MiB).
TEST(ImageCodecs, ImagesNeedingMoreThanTheMachinesMemoryAreRefusedBeforeDecoding) {
  struct SmallMachine {
    SmallMachine() { memory::overrideMachineMemory(8u << 20); }
    ~SmallMachine() { memory::overrideMachineMemory(0); }
  };
  const cv::Mat grey(2048, 2048, CV_8UC1, cv::Scalar(90)), colour(2048, 2048, CV_8UC3, cv::Scalar(10, 20, 30)),
      rgba16(2048, 2048, CV_16UC4, cv::Scalar(1000, 2000, 3000, 65535)), depth(2048, 2048, CV_32FC1, cv::Scalar(1.5));
  struct Case {
    const char* name;
    Bytes fits, tooLarge;
    const char* needs;
  };
  const std::vector<Case> cases = {
      {"a.png", io::codecs::encodePng(grey), io::codecs::encodePng(rgba16), "PNG of 2048x2048 pixels needs 32.0 MiB"},
      {"a.tif", io::codecs::encodeTiff(grey), io::codecs::encodeTiff(depth), "TIFF of 2048x2048 pixels needs 16.0 MiB"},
      {"a.jpg", io::codecs::encodeJpeg(grey), io::codecs::encodeJpeg(colour), "JPEG of 2048x2048 pixels needs 12.0 MiB"},
      {"a.bmp", io::codecs::encodeBmp(grey), io::codecs::encodeBmp(colour), "BMP of 2048x2048 pixels needs 12.0 MiB"},
      {"a.ppm", io::codecs::encodePnm(grey, ".pgm"), io::codecs::encodePnm(colour, ".ppm"), "PNM of 2048x2048 pixels needs 12.0 MiB"},
  };
  SmallMachine small;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const cv::Mat read = io::decodeImage(c.fits.data(), c.fits.size(), c.name);
    EXPECT_EQ(read.size(), grey.size());
    EXPECT_EQ(cv::norm(read, grey, cv::NORM_INF), 0.0);
    try {
      io::decodeImage(c.tooLarge.data(), c.tooLarge.size(), c.name);
      ADD_FAILURE() << "decoded";
    } catch (const BadInputError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(e.where(), c.name);
      EXPECT_NE(msg.find("too large for the memory available"), std::string::npos) << msg;
      EXPECT_NE(msg.find(c.needs), std::string::npos) << msg;
      EXPECT_NE(msg.find("more than this machine's memory (8.00 MiB)"), std::string::npos) << msg;
    }
  }
  // an OpenEXR depth image of 2048 x 2048 float depths (16 MiB): its header alone
  test::TempDir dir;
  const std::string exr = dir.str("deep.exr");
  {
    Imf::Header h(2048, 2048);
    h.channels().insert("Z", Imf::Channel(Imf::FLOAT));
    Imf::OutputFile f(exr.c_str(), h);
  }
  try {
    io::readExrDepth(exr);
    ADD_FAILURE() << "read";
  } catch (const BadInputError& e) {
    EXPECT_EQ(e.where(), exr);
    EXPECT_NE(std::string(e.what()).find("depth image of 2048x2048 pixels needs 16.0 MiB"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tof
