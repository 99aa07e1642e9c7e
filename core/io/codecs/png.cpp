// PNG through libpng, with the transforms OpenCV 4.6's decoder chose for IMREAD_UNCHANGED:
// grey stays one channel (1, 2 and 4 bits widened to 8), palette and RGB become BGR, or BGRA
// when there is transparency (an alpha channel, or tRNS for palette and RGB), grey with alpha
// becomes BGRA, 16 bits stay 16. Every libpng call that can fail runs in a function of its own
// that holds no C++ object with a destructor, since libpng reports errors by longjmp.
#include <png.h>

#include <csetjmp>
#include <cstring>
#include <string>
#include <vector>

#include "core/io/codecs/codecs.h"

namespace tof::io::codecs {
namespace {

struct PngIo {
  const unsigned char* data = nullptr;
  size_t size = 0, offset = 0;
  bool truncated = false;
  char message[256] = {};
};

void onError(png_structp png, png_const_charp message) {
  auto* io = static_cast<PngIo*>(png_get_error_ptr(png));
  std::strncpy(io->message, message, sizeof io->message - 1);
  png_longjmp(png, 1);
}
void onWarning(png_structp, png_const_charp) {}

void readFromMemory(png_structp png, png_bytep out, png_size_t n) {
  auto* io = static_cast<PngIo*>(png_get_io_ptr(png));
  if (n > io->size - io->offset) {
    io->truncated = true;
    png_error(png, "the file ends early");
  }
  std::memcpy(out, io->data + io->offset, n);
  io->offset += n;
}

struct PngHeader {
  png_uint_32 width = 0, height = 0;
  int bitDepth = 0, colourType = 0, type = -1;
};

/// Reads the chunks before the image data and sets the transforms; false on a libpng error.
bool readHeader(png_structp png, png_infop info, PngHeader& h) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_user_limits(png, 1u << 20, 1u << 20);
  png_read_info(png, info);
  int interlace = 0;
  png_get_IHDR(png, info, &h.width, &h.height, &h.bitDepth, &h.colourType, &interlace, nullptr, nullptr);
  png_bytep trans = nullptr;
  int numTrans = 0;
  png_color_16p transValues = nullptr;
  int channels = 1;
  switch (h.colourType) {
    case PNG_COLOR_TYPE_RGB:
    case PNG_COLOR_TYPE_PALETTE:
      png_get_tRNS(png, info, &trans, &numTrans, &transValues);
      channels = numTrans > 0 ? 4 : 3;
      break;
    case PNG_COLOR_TYPE_GRAY_ALPHA:
    case PNG_COLOR_TYPE_RGB_ALPHA: channels = 4; break;
    default: channels = 1;
  }
  h.type = CV_MAKETYPE(h.bitDepth == 16 ? CV_16U : CV_8U, channels);
  if (h.bitDepth == 16) png_set_swap(png);  // little-endian host
  if (channels == 4)
    png_set_tRNS_to_alpha(png);
  else
    png_set_strip_alpha(png);
  if (h.colourType == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if ((h.colourType & PNG_COLOR_MASK_COLOR) == 0 && h.bitDepth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if ((h.colourType & PNG_COLOR_MASK_COLOR) && channels > 1)
    png_set_bgr(png);
  else if (channels > 1)
    png_set_gray_to_rgb(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  return true;
}

bool readRows(png_structp png, png_infop info, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, info);
  return true;
}

struct ReadStructs {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~ReadStructs() { png_destroy_read_struct(&png, info ? &info : nullptr, nullptr); }
};

[[noreturn]] void fail(const PngIo& io, const char* stage) {
  if (io.truncated) throw CodecError(CodecError::Kind::Truncated, std::string("truncated PNG (the file ends ") + stage + ")");
  throw CodecError(CodecError::Kind::Corrupt, std::string("corrupt PNG (") + io.message + ")");
}

// --- writing ---

struct PngOut {
  std::vector<unsigned char>* bytes = nullptr;
  char message[256] = {};
};

void onWriteError(png_structp png, png_const_charp message) {
  auto* out = static_cast<PngOut*>(png_get_error_ptr(png));
  std::strncpy(out->message, message, sizeof out->message - 1);
  png_longjmp(png, 1);
}

void writeToMemory(png_structp png, png_bytep data, png_size_t n) {
  auto* out = static_cast<PngOut*>(png_get_io_ptr(png));
  out->bytes->insert(out->bytes->end(), data, data + n);
}
void flushMemory(png_structp) {}

bool writeImage(png_structp png, png_infop info, const cv::Mat& image, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  // As OpenCV 4.6's encoder without parameters: tuned for speed, RLE strategy.
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_set_compression_level(png, 1);
  png_set_compression_strategy(png, 3);  // Z_RLE
  const int channels = image.channels();
  const int colourType = channels == 1 ? PNG_COLOR_TYPE_GRAY : channels == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_RGB_ALPHA;
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.cols), static_cast<png_uint_32>(image.rows),
               image.depth() == CV_16U ? 16 : 8, colourType, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (image.depth() == CV_16U) png_set_swap(png);
  if (channels > 1) png_set_bgr(png);
  png_write_image(png, rows);
  png_write_end(png, info);
  return true;
}

struct WriteStructs {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~WriteStructs() { png_destroy_write_struct(&png, info ? &info : nullptr); }
};

}  // namespace

cv::Mat decodePng(const unsigned char* data, size_t size) {
  PngIo io;
  io.data = data;
  io.size = size;
  if (size < 8 || png_sig_cmp(data, 0, 8) != 0) throw CodecError(CodecError::Kind::Corrupt, "not a PNG file (no PNG signature)");
  ReadStructs s;
  s.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &io, onError, onWarning);
  if (!s.png) throw std::bad_alloc();
  s.info = png_create_info_struct(s.png);
  if (!s.info) throw std::bad_alloc();
  png_set_read_fn(s.png, &io, readFromMemory);
  PngHeader h;
  if (!readHeader(s.png, s.info, h)) fail(io, "in its header");
  checkDecodedSize("PNG", h.width, h.height, CV_ELEM_SIZE(h.type));
  cv::Mat image(static_cast<int>(h.height), static_cast<int>(h.width), h.type);
  if (png_get_rowbytes(s.png, s.info) != image.step[0])
    throw CodecError(CodecError::Kind::Unsupported, "PNG row layout not understood (colour type " +
                                                        std::to_string(h.colourType) + ", " + std::to_string(h.bitDepth) + " bits)");
  std::vector<png_bytep> rows(static_cast<size_t>(image.rows));
  for (int y = 0; y < image.rows; ++y) rows[static_cast<size_t>(y)] = image.ptr(y);
  if (!readRows(s.png, s.info, rows.data())) fail(io, "inside the image data");
  return image;
}

std::vector<unsigned char> encodePng(const cv::Mat& image) {
  const int channels = image.channels();
  if ((image.depth() != CV_8U && image.depth() != CV_16U) || (channels != 1 && channels != 3 && channels != 4))
    throw CodecError(CodecError::Kind::Unsupported, "PNG holds 8- or 16-bit images of 1, 3 or 4 channels");
  std::vector<unsigned char> bytes;
  PngOut out;
  out.bytes = &bytes;
  WriteStructs s;
  s.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &out, onWriteError, onWarning);
  if (!s.png) throw std::bad_alloc();
  s.info = png_create_info_struct(s.png);
  if (!s.info) throw std::bad_alloc();
  png_set_write_fn(s.png, &out, writeToMemory, flushMemory);
  std::vector<png_bytep> rows(static_cast<size_t>(image.rows));
  for (int y = 0; y < image.rows; ++y) rows[static_cast<size_t>(y)] = const_cast<png_bytep>(image.ptr(y));
  if (!writeImage(s.png, s.info, image, rows.data()))
    throw CodecError(CodecError::Kind::Corrupt, std::string("libpng could not encode the image: ") + out.message);
  return bytes;
}

}  // namespace tof::io::codecs
