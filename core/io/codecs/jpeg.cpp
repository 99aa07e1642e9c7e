// JPEG through libjpeg-turbo with the settings OpenCV 4.6 used (library defaults: slow integer
// DCT, fancy upsampling; BGR out of libjpeg-turbo's colour converter; CMYK converted as OpenCV
// did). A file that ends before its image does is refused (OpenCV filled the rest with grey).
// libjpeg reports errors by longjmp: the functions that call it hold no C++ object with a
// destructor.
#include <cstdio>  // jpeglib.h needs FILE
#include <jpeglib.h>
#include <jerror.h>

#include <csetjmp>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/io/codecs/codecs.h"

namespace tof::io::codecs {
namespace {

struct ErrorManager {
  jpeg_error_mgr pub;
  std::jmp_buf jump;
  bool truncated = false;
  char message[JMSG_LENGTH_MAX] = {};
};

void onErrorExit(j_common_ptr cinfo) {
  auto* e = reinterpret_cast<ErrorManager*>(cinfo->err);
  (*cinfo->err->format_message)(cinfo, e->message);
  std::longjmp(e->jump, 1);
}

void onMessage(j_common_ptr cinfo, int level) {
  // Warnings are passed over as OpenCV did, except the end of the data inside the image.
  if (level < 0 && cinfo->err->msg_code == JWRN_JPEG_EOF) reinterpret_cast<ErrorManager*>(cinfo->err)->truncated = true;
}

struct Header {
  int width = 0, height = 0, components = 0;
};

bool readHeader(jpeg_decompress_struct& cinfo, ErrorManager& err, const unsigned char* data, size_t size, Header& h) {
  if (setjmp(err.jump)) return false;
  jpeg_mem_src(&cinfo, data, static_cast<unsigned long>(size));
  jpeg_read_header(&cinfo, TRUE);
  h.width = static_cast<int>(cinfo.image_width);
  h.height = static_cast<int>(cinfo.image_height);
  h.components = cinfo.num_components;
  return true;
}

/// Decodes into `rows` (one per scan line) as `space` with `components` values per pixel.
bool readRows(jpeg_decompress_struct& cinfo, ErrorManager& err, J_COLOR_SPACE space, int components, JSAMPROW* rows) {
  if (setjmp(err.jump)) return false;
  cinfo.out_color_space = space;
  cinfo.out_color_components = components;
  jpeg_start_decompress(&cinfo);
  while (cinfo.output_scanline < cinfo.output_height && !err.truncated)
    jpeg_read_scanlines(&cinfo, rows + cinfo.output_scanline, cinfo.output_height - cinfo.output_scanline);
  if (!err.truncated) jpeg_finish_decompress(&cinfo);
  return true;
}

struct Decompressor {
  jpeg_decompress_struct cinfo{};
  ErrorManager err;
  Decompressor() {
    cinfo.err = jpeg_std_error(&err.pub);
    err.pub.error_exit = onErrorExit;
    err.pub.emit_message = onMessage;
    jpeg_create_decompress(&cinfo);
  }
  ~Decompressor() { jpeg_destroy_decompress(&cinfo); }
  Decompressor(const Decompressor&) = delete;
  Decompressor& operator=(const Decompressor&) = delete;
};

/// OpenCV's icvCvt_CMYK2BGR_8u_C4C3.
void cmykToBgr(const cv::Mat& cmyk, cv::Mat& bgr) {
  bgr.create(cmyk.size(), CV_8UC3);
  for (int y = 0; y < cmyk.rows; ++y) {
    const unsigned char* s = cmyk.ptr(y);
    unsigned char* d = bgr.ptr(y);
    for (int x = 0; x < cmyk.cols; ++x, s += 4, d += 3) {
      const int k = s[3];
      const int c = k - ((255 - s[0]) * k >> 8), m = k - ((255 - s[1]) * k >> 8), yy = k - ((255 - s[2]) * k >> 8);
      d[2] = static_cast<unsigned char>(c);
      d[1] = static_cast<unsigned char>(m);
      d[0] = static_cast<unsigned char>(yy);
    }
  }
}

std::uint32_t get(const unsigned char* p, int bytes, bool bigEndian) {
  std::uint32_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= static_cast<std::uint32_t>(p[bigEndian ? i : bytes - 1 - i]) << (8 * (bytes - 1 - i));
  return v;
}

// --- writing ---

bool writeImage(jpeg_compress_struct& cinfo, ErrorManager& err, const cv::Mat& image, int quality, unsigned char** out,
                unsigned long* outSize) {
  if (setjmp(err.jump)) return false;
  jpeg_mem_dest(&cinfo, out, outSize);
  cinfo.image_width = static_cast<JDIMENSION>(image.cols);
  cinfo.image_height = static_cast<JDIMENSION>(image.rows);
  cinfo.input_components = image.channels();
  cinfo.in_color_space = image.channels() == 1 ? JCS_GRAYSCALE : JCS_EXT_BGR;
  jpeg_set_defaults(&cinfo);
  cinfo.restart_interval = 0;
  jpeg_set_quality(&cinfo, quality, TRUE);
  jpeg_start_compress(&cinfo, TRUE);
  while (cinfo.next_scanline < cinfo.image_height) {
    JSAMPROW row = const_cast<JSAMPROW>(image.ptr(static_cast<int>(cinfo.next_scanline)));
    jpeg_write_scanlines(&cinfo, &row, 1);
  }
  jpeg_finish_compress(&cinfo);
  return true;
}

}  // namespace

cv::Mat decodeJpeg(const unsigned char* data, size_t size, bool colour) {
  if (size < 3 || data[0] != 0xFF || data[1] != 0xD8) throw CodecError(CodecError::Kind::Corrupt, "not a JPEG file (no SOI marker)");
  Decompressor d;
  Header h;
  if (!readHeader(d.cinfo, d.err, data, size, h)) {
    if (d.err.truncated) throw CodecError(CodecError::Kind::Truncated, "truncated JPEG (the file ends in its header)");
    throw CodecError(CodecError::Kind::Corrupt, std::string("corrupt JPEG (") + d.err.message + ")");
  }
  const bool cmyk = h.components == 4;
  const bool bgr = colour || h.components > 1;
  checkDecodedSize("JPEG", h.width, h.height, cmyk ? 4 : bgr ? 3 : 1);
  cv::Mat image(h.height, h.width, cmyk ? CV_8UC4 : bgr ? CV_8UC3 : CV_8UC1);
  std::vector<JSAMPROW> rows(static_cast<size_t>(image.rows));
  for (int y = 0; y < image.rows; ++y) rows[static_cast<size_t>(y)] = image.ptr(y);
  const J_COLOR_SPACE space = cmyk ? JCS_CMYK : bgr ? JCS_EXT_BGR : JCS_GRAYSCALE;
  if (!readRows(d.cinfo, d.err, space, image.channels(), rows.data()))
    throw CodecError(CodecError::Kind::Corrupt, std::string("corrupt JPEG (") + d.err.message + ")");
  if (d.err.truncated)
    throw CodecError(CodecError::Kind::Truncated, "truncated JPEG (the file ends inside the image data)");
  if (cmyk) {
    cv::Mat out;
    cmykToBgr(image, out);
    image = out;
  }
  if (colour) applyExifOrientation(jpegExifOrientation(data, size), image);
  return image;
}

int jpegExifOrientation(const unsigned char* data, size_t size) {
  size_t p = 2;
  while (p + 4 <= size && data[p] == 0xFF) {
    const unsigned marker = data[p + 1];
    if (marker == 0xDA || marker == 0xD9) break;  // start of scan, end of image
    const size_t length = static_cast<size_t>(data[p + 2]) << 8 | data[p + 3];
    if (length < 2 || p + 2 + length > size) break;
    const unsigned char* s = data + p + 4;
    const size_t n = length - 2;
    if (marker == 0xE1 && n >= 14 && std::memcmp(s, "Exif\0\0", 6) == 0) {
      const unsigned char* t = s + 6;
      const size_t tn = n - 6;
      const bool big = t[0] == 'M' && t[1] == 'M';
      if (!big && !(t[0] == 'I' && t[1] == 'I')) return 1;
      // Offsets in size_t: an IFD offset near 2^32 must not wrap past the segment's end.
      const size_t ifd = get(t + 4, 4, big);
      if (ifd > tn || tn - ifd < 2) return 1;
      const size_t entries = get(t + ifd, 2, big);
      for (size_t i = 0; i < entries; ++i) {
        const size_t e = ifd + 2 + 12 * i;
        if (e > tn || tn - e < 12) return 1;
        if (get(t + e, 2, big) == 0x0112) {
          const std::uint32_t v = get(t + e + 8, 2, big);
          return v >= 1 && v <= 8 ? static_cast<int>(v) : 1;
        }
      }
      return 1;
    }
    p += 2 + length;
  }
  return 1;
}

void applyExifOrientation(int o, cv::Mat& image) {
  switch (o) {
    case 2: cv::flip(image, image, 1); break;
    case 3: cv::flip(image, image, -1); break;
    case 4: cv::flip(image, image, 0); break;
    case 5: cv::transpose(image, image); break;
    case 6: cv::transpose(image, image), cv::flip(image, image, 1); break;
    case 7: cv::transpose(image, image), cv::flip(image, image, -1); break;
    case 8: cv::transpose(image, image), cv::flip(image, image, 0); break;
    default: break;
  }
}

std::vector<unsigned char> encodeJpeg(const cv::Mat& input, int quality) {
  if (input.depth() != CV_8U || (input.channels() != 1 && input.channels() != 3 && input.channels() != 4))
    throw CodecError(CodecError::Kind::Unsupported, "JPEG holds 8-bit images of 1 or 3 channels (4: alpha dropped)");
  cv::Mat image = input;
  if (input.channels() == 4) {  // as OpenCV: the alpha channel is dropped
    image.create(input.size(), CV_8UC3);
    const int fromTo[] = {0, 0, 1, 1, 2, 2};
    cv::mixChannels(&input, 1, &image, 1, fromTo, 3);
  }
  jpeg_compress_struct cinfo{};
  ErrorManager err;
  cinfo.err = jpeg_std_error(&err.pub);
  err.pub.error_exit = onErrorExit;
  err.pub.emit_message = onMessage;
  jpeg_create_compress(&cinfo);
  unsigned char* out = nullptr;
  unsigned long outSize = 0;
  const bool ok = writeImage(cinfo, err, image, quality, &out, &outSize);
  jpeg_destroy_compress(&cinfo);
  std::vector<unsigned char> bytes;
  if (ok) bytes.assign(out, out + outSize);
  std::free(out);
  if (!ok) throw CodecError(CodecError::Kind::Corrupt, std::string("libjpeg could not encode the image: ") + err.message);
  return bytes;
}

}  // namespace tof::io::codecs
