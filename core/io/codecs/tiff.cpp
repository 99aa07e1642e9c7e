// TIFF through libtiff, read as OpenCV 4.6's decoder read it for IMREAD_UNCHANGED: 8-bit
// images through libtiff's RGBA interface (every photometric interpretation, palettes and 1-bit
// included; grey out as one channel, palettes and RGB as BGR, RGBA as BGRA), 16-, 32- and 64-bit
// samples as stored (RGB swapped to BGR), LogLuv (OpenCV's 3-channel float) as BGR floats, the
// first page only. Written as OpenCV wrote it:
// LZW with the horizontal predictor for integers, uncompressed floats.
#include <tiffio.h>

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "core/io/codecs/codecs.h"

namespace tof::io::codecs {
namespace {

struct MemoryFile {
  const unsigned char* data = nullptr;  ///< reading
  std::vector<unsigned char>* out = nullptr;  ///< writing
  size_t size = 0;
  toff_t offset = 0;
  bool truncated = false;
  std::string message;
};

tmsize_t readProc(thandle_t h, void* buffer, tmsize_t n) {
  auto* f = static_cast<MemoryFile*>(h);
  const size_t size = f->out ? f->out->size() : f->size;
  const unsigned char* data = f->out ? f->out->data() : f->data;
  if (f->offset >= size) {
    f->truncated = true;
    return 0;
  }
  size_t k = static_cast<size_t>(n);
  if (k > size - f->offset) {
    k = size - static_cast<size_t>(f->offset);
    f->truncated = true;
  }
  std::memcpy(buffer, data + f->offset, k);
  f->offset += k;
  return static_cast<tmsize_t>(k);
}

tmsize_t writeProc(thandle_t h, void* buffer, tmsize_t n) {
  auto* f = static_cast<MemoryFile*>(h);
  if (!f->out) return 0;
  const size_t end = static_cast<size_t>(f->offset) + static_cast<size_t>(n);
  if (f->out->size() < end) f->out->resize(end);
  std::memcpy(f->out->data() + f->offset, buffer, static_cast<size_t>(n));
  f->offset = end;
  return n;
}

toff_t seekProc(thandle_t h, toff_t offset, int whence) {
  auto* f = static_cast<MemoryFile*>(h);
  const toff_t size = f->out ? f->out->size() : f->size;
  toff_t to = f->offset;
  if (whence == SEEK_SET) to = offset;
  if (whence == SEEK_CUR) to += offset;
  if (whence == SEEK_END) to = size + offset;
  f->offset = f->out ? to : std::min(to, size);
  return f->offset;
}

int closeProc(thandle_t) { return 0; }
toff_t sizeProc(thandle_t h) {
  auto* f = static_cast<MemoryFile*>(h);
  return f->out ? f->out->size() : f->size;
}
int mapProc(thandle_t, void**, toff_t*) { return 0; }
void unmapProc(thandle_t, void*, toff_t) {}

int onError(TIFF*, void* user, const char* module, const char* fmt, va_list ap) {
  char text[512];
  std::vsnprintf(text, sizeof text, fmt, ap);
  auto* f = static_cast<MemoryFile*>(user);
  if (f->message.empty()) f->message = std::string(module ? module : "libtiff") + ": " + text;
  return 1;
}
int onWarning(TIFF*, void*, const char*, const char*, va_list) { return 1; }

struct Handle {
  TIFF* tif = nullptr;
  ~Handle() {
    if (tif) TIFFClose(tif);
  }
};

TIFF* open(MemoryFile& f, const char* mode) {
  TIFFOpenOptions* opts = TIFFOpenOptionsAlloc();
  TIFFOpenOptionsSetErrorHandlerExtR(opts, onError, &f);
  TIFFOpenOptionsSetWarningHandlerExtR(opts, onWarning, &f);
  TIFF* tif = TIFFClientOpenExt("memory", mode, &f, readProc, writeProc, seekProc, closeProc, sizeProc, mapProc,
                                unmapProc, opts);
  TIFFOpenOptionsFree(opts);
  return tif;
}

[[noreturn]] void fail(const MemoryFile& f, const std::string& what) {
  if (f.truncated) throw CodecError(CodecError::Kind::Truncated, "truncated TIFF (the file ends before its " + what + ")");
  throw CodecError(CodecError::Kind::Corrupt, "corrupt TIFF (" + (f.message.empty() ? what + " unreadable" : f.message) + ")");
}

/// Tiles no larger than the image (sides rounded up to TIFF's multiples of 16, at least 1024).
bool saneTile(std::uint32_t tw, std::uint32_t th, std::uint32_t width, std::uint32_t height) {
  const auto limit = [](std::uint32_t side) { return (std::max<std::uint32_t>(side, 1024) + 15) / 16 * 16; };
  return tw > 0 && th > 0 && tw <= limit(width) && th <= limit(height);
}

struct RgbaImage {
  TIFFRGBAImage img{};
  bool begun = false;
  RgbaImage() = default;
  RgbaImage(const RgbaImage&) = delete;
  RgbaImage& operator=(const RgbaImage&) = delete;
  ~RgbaImage() {
    if (begun) TIFFRGBAImageEnd(&img);
  }
};

[[noreturn]] void unsupported(const std::string& what) {
  throw CodecError(CodecError::Kind::Unsupported, "TIFF " + what + " is not read");
}

/// OpenCV's fixOrientationFull (images read sample by sample).
void orientFull(cv::Mat& img, int o) {
  switch (o) {
    case ORIENTATION_TOPRIGHT: cv::flip(img, img, 1); break;
    case ORIENTATION_BOTRIGHT: cv::flip(img, img, -1); break;
    case ORIENTATION_BOTLEFT: cv::flip(img, img, 0); break;
    case ORIENTATION_LEFTTOP: cv::transpose(img, img); break;
    case ORIENTATION_RIGHTTOP: cv::transpose(img, img), cv::flip(img, img, 1); break;
    case ORIENTATION_RIGHTBOT: cv::transpose(img, img), cv::flip(img, img, -1); break;
    case ORIENTATION_LEFTBOT: cv::transpose(img, img), cv::flip(img, img, 0); break;
    default: break;
  }
}

/// OpenCV's fixOrientationPartial (after the RGBA interface did the flips).
void orientPartial(cv::Mat& img, int o) {
  switch (o) {
    case ORIENTATION_RIGHTTOP:
    case ORIENTATION_LEFTBOT: cv::flip(img, img, -1); [[fallthrough]];
    case ORIENTATION_LEFTTOP:
    case ORIENTATION_RIGHTBOT: cv::transpose(img, img); break;
    default: break;
  }
}

/// RGB(A) samples to BGR(A), in place, for any depth.
void swapRedBlue(cv::Mat& img) {
  if (img.channels() < 3) return;
  cv::Mat out(img.size(), img.type());
  std::vector<int> fromTo;
  for (int c = 0; c < img.channels(); ++c) fromTo.push_back(c), fromTo.push_back(c < 3 ? 2 - c : c);
  cv::mixChannels(&img, 1, &out, 1, fromTo.data(), static_cast<size_t>(img.channels()));
  img = out;
}

}  // namespace

cv::Mat decodeTiff(const unsigned char* data, size_t size) {
  MemoryFile f;
  f.data = data;
  f.size = size;
  Handle h;
  h.tif = open(f, "rm");  // m: no memory mapping
  if (!h.tif) fail(f, "header");
  std::uint32_t width = 0, height = 0;
  std::uint16_t photometric = 0;
  if (!TIFFGetField(h.tif, TIFFTAG_IMAGEWIDTH, &width) || !TIFFGetField(h.tif, TIFFTAG_IMAGELENGTH, &height) ||
      !TIFFGetField(h.tif, TIFFTAG_PHOTOMETRIC, &photometric))
    fail(f, "image size and photometric interpretation");
  if (width == 0 || height == 0) throw CodecError(CodecError::Kind::Corrupt, "corrupt TIFF (an image of no pixels)");
  checkPixelCount("TIFF", width, height);
  const bool grey = photometric == PHOTOMETRIC_MINISWHITE || photometric == PHOTOMETRIC_MINISBLACK;
  std::uint16_t bpp = 8, ncn = grey ? 1 : 3, format = SAMPLEFORMAT_UINT, orientation = ORIENTATION_TOPLEFT,
                planar = PLANARCONFIG_CONTIG;
  if (!TIFFGetField(h.tif, TIFFTAG_BITSPERSAMPLE, &bpp)) bpp = 1;
  TIFFGetField(h.tif, TIFFTAG_SAMPLESPERPIXEL, &ncn);
  TIFFGetField(h.tif, TIFFTAG_SAMPLEFORMAT, &format);
  TIFFGetField(h.tif, TIFFTAG_ORIENTATION, &orientation);
  TIFFGetField(h.tif, TIFFTAG_PLANARCONFIG, &planar);
  if (ncn < 1 || ncn > 4) unsupported("with " + std::to_string(ncn) + " samples per pixel");
  const bool logLuv = ncn == 3 && photometric == PHOTOMETRIC_LOGLUV;  // how OpenCV wrote 3-channel float
  if (logLuv) {
    TIFFSetField(h.tif, TIFFTAG_SGILOGDATAFMT, SGILOGDATAFMT_FLOAT);
    bpp = 32, format = SAMPLEFORMAT_IEEEFP;
  }
  if (!logLuv && bpp > 8 && (photometric > 2 || (ncn != 1 && ncn != 3 && ncn != 4))) bpp = 8;  // as OpenCV: through RGBA
  const int W = static_cast<int>(width), H = static_cast<int>(height);
  // what is written: BGR(A) of 8 bits through RGBA, or the samples as stored (palettes as BGR)
  checkDecodedSize("TIFF", W, H,
                   std::max<int>(ncn, photometric == PHOTOMETRIC_PALETTE ? 3 : 1) * std::max(1, (bpp + 7) / 8));

  if (bpp <= 8) {
    if (bpp != 1 && bpp != 4 && bpp != 8) unsupported("with " + std::to_string(bpp) + " bits per sample");
    if (bpp == 4 && photometric != PHOTOMETRIC_PALETTE) unsupported("with 4 bits per sample outside a palette");
    const int channels = photometric == PHOTOMETRIC_PALETTE ? 3 : grey ? 1 : ncn;
    if (channels == 2) unsupported("of two colour channels");
    char why[1024] = {};
    if (!TIFFRGBAImageOK(h.tif, why)) unsupported(std::string("image (") + why + ")");
    // A strip (or a row of tiles) at a time, stopping at the first damaged one: what is written
    // grows with the data decoded, not with the size the header declares.
    std::uint32_t chunk = 0;
    if (TIFFIsTiled(h.tif)) {
      std::uint32_t tw = 0;
      TIFFGetField(h.tif, TIFFTAG_TILEWIDTH, &tw);
      TIFFGetField(h.tif, TIFFTAG_TILELENGTH, &chunk);
      if (!saneTile(tw, chunk, width, height)) fail(f, "tile size");
    } else {
      TIFFGetFieldDefaulted(h.tif, TIFFTAG_ROWSPERSTRIP, &chunk);
    }
    chunk = std::max<std::uint32_t>(1, std::min(chunk, height));
    RgbaImage rgbaImage;
    if (!TIFFRGBAImageBegin(&rgbaImage.img, h.tif, 1, why)) fail(f, std::string("image (") + why + ")");
    rgbaImage.begun = true;
    rgbaImage.img.req_orientation = ORIENTATION_TOPLEFT;
    // libtiff turns each block of rows upside down for these (as TIFFReadRGBAImageOriented the whole image)
    const bool upsideDown = orientation == ORIENTATION_BOTLEFT || orientation == ORIENTATION_BOTRIGHT ||
                            orientation == ORIENTATION_LEFTBOT || orientation == ORIENTATION_RIGHTBOT;
    const std::unique_ptr<std::uint32_t[]> rgba(new std::uint32_t[static_cast<size_t>(W) * chunk]);
    cv::Mat img(H, W, CV_MAKETYPE(CV_8U, channels));
    f.message.clear();  // from here on, an error is the image data's
    for (std::uint32_t y0 = 0; y0 < height; y0 += chunk) {
      const std::uint32_t n = std::min(chunk, height - y0);
      rgbaImage.img.row_offset = static_cast<int>(y0);
      rgbaImage.img.col_offset = 0;
      if (!TIFFRGBAImageGet(&rgbaImage.img, rgba.get(), width, n) || !f.message.empty()) fail(f, "image data");
      for (std::uint32_t i = 0; i < n; ++i) {
        const std::uint32_t row = upsideDown ? y0 + n - 1 - i : y0 + i;  // the file's row in rgba's row i
        const int y = static_cast<int>(upsideDown ? height - 1 - row : row);
        const std::uint32_t* s = rgba.get() + static_cast<size_t>(i) * static_cast<size_t>(W);
        unsigned char* d = img.ptr(y);
        for (int x = 0; x < W; ++x) {
          const int r = static_cast<int>(TIFFGetR(s[x])), g = static_cast<int>(TIFFGetG(s[x])),
                    b = static_cast<int>(TIFFGetB(s[x]));
          if (channels == 1) {
            // OpenCV's icvCvt_BGRA2Gray_8u_C4C1R: fixed point, 14 bits
            d[x] = static_cast<unsigned char>((b * 1868 + g * 9617 + r * 4899 + (1 << 13)) >> 14);
          } else {
            unsigned char* p = d + static_cast<size_t>(x) * static_cast<size_t>(channels);
            p[0] = static_cast<unsigned char>(b), p[1] = static_cast<unsigned char>(g), p[2] = static_cast<unsigned char>(r);
            if (channels == 4) p[3] = static_cast<unsigned char>(TIFFGetA(s[x]));
          }
        }
      }
    }
    orientPartial(img, orientation);
    return img;
  }

  int depth = -1;
  if (bpp == 16 && (format == SAMPLEFORMAT_UINT || format == SAMPLEFORMAT_VOID)) depth = CV_16U;
  if (bpp == 32 && format == SAMPLEFORMAT_IEEEFP) depth = CV_32F;
  if (bpp == 32 && format == SAMPLEFORMAT_INT) depth = CV_32S;
  if (bpp == 64 && format == SAMPLEFORMAT_IEEEFP) depth = CV_64F;
  if (depth < 0) unsupported("with " + std::to_string(bpp) + "-bit samples of format " + std::to_string(format));
  const int channels = bpp == 16 && grey ? 1 : ncn;
  if (channels != ncn) unsupported("greyscale with " + std::to_string(ncn) + " samples per pixel");
  if (planar != PLANARCONFIG_CONTIG && ncn > 1) unsupported("with separate colour planes");
  cv::Mat img(H, W, CV_MAKETYPE(depth, channels));
  if (TIFFIsTiled(h.tif)) {
    std::uint32_t tw = 0, th = 0;
    TIFFGetField(h.tif, TIFFTAG_TILEWIDTH, &tw);
    TIFFGetField(h.tif, TIFFTAG_TILELENGTH, &th);
    if (!saneTile(tw, th, width, height)) fail(f, "tile size");
    const tmsize_t tileBytes = TIFFTileSize(h.tif);
    if (static_cast<size_t>(tileBytes) != static_cast<size_t>(tw) * th * img.elemSize()) fail(f, "tile layout");
    std::vector<unsigned char> tile(static_cast<size_t>(tileBytes));
    for (std::uint32_t y = 0; y < height; y += th)
      for (std::uint32_t x = 0; x < width; x += tw) {
        if (TIFFReadTile(h.tif, tile.data(), x, y, 0, 0) < 0) fail(f, "image data");
        const int cw = static_cast<int>(std::min(tw, width - x)), ch = static_cast<int>(std::min(th, height - y));
        const cv::Mat t(static_cast<int>(th), static_cast<int>(tw), img.type(), tile.data());
        t(cv::Rect(0, 0, cw, ch)).copyTo(img(cv::Rect(static_cast<int>(x), static_cast<int>(y), cw, ch)));
      }
  } else {
    if (static_cast<size_t>(TIFFScanlineSize(h.tif)) != img.step[0]) fail(f, "row layout");
    for (int y = 0; y < H; ++y)
      if (TIFFReadScanline(h.tif, img.ptr(y), static_cast<std::uint32_t>(y), 0) < 0) fail(f, "image data");
  }
  if (!f.message.empty()) fail(f, "image data");
  if (logLuv)
    cv::cvtColor(img, img, cv::COLOR_XYZ2BGR);  // as OpenCV: CIE XYZ to BGR
  else
    swapRedBlue(img);
  orientFull(img, orientation);
  return img;
}

std::vector<unsigned char> encodeTiff(const cv::Mat& input) {
  const int depth = input.depth(), channels = input.channels();
  if (channels != 1 && channels != 3 && channels != 4) throw CodecError(CodecError::Kind::Unsupported, "TIFF is written with 1, 3 or 4 channels");
  if (depth != CV_8U && depth != CV_16U && depth != CV_32S && depth != CV_32F && depth != CV_64F)
    throw CodecError(CodecError::Kind::Unsupported, "TIFF is written from 8- or 16-bit unsigned, 32-bit integer or float images");
  cv::Mat image = input;
  swapRedBlue(image);  // BGR(A) -> RGB(A)
  std::vector<unsigned char> bytes;
  MemoryFile f;
  f.out = &bytes;
  Handle h;
  h.tif = open(f, "w");
  if (!h.tif) throw CodecError(CodecError::Kind::Corrupt, "libtiff could not start a file: " + f.message);
  const int bits = static_cast<int>(image.elemSize1() * 8);
  const bool isFloat = depth == CV_32F || depth == CV_64F;
  const int sampleFormat = isFloat ? SAMPLEFORMAT_IEEEFP : depth == CV_32S ? SAMPLEFORMAT_INT : SAMPLEFORMAT_UINT;
  const size_t fileStep = static_cast<size_t>(image.cols) * image.elemSize();
  const int rowsPerStrip = std::max(1, std::min(image.rows, static_cast<int>((1 << 13) / std::max<size_t>(1, fileStep))));
  const bool ok = TIFFSetField(h.tif, TIFFTAG_IMAGEWIDTH, static_cast<std::uint32_t>(image.cols)) &&
                  TIFFSetField(h.tif, TIFFTAG_IMAGELENGTH, static_cast<std::uint32_t>(image.rows)) &&
                  TIFFSetField(h.tif, TIFFTAG_BITSPERSAMPLE, static_cast<std::uint16_t>(bits)) &&
                  TIFFSetField(h.tif, TIFFTAG_COMPRESSION, isFloat ? COMPRESSION_NONE : COMPRESSION_LZW) &&
                  TIFFSetField(h.tif, TIFFTAG_PHOTOMETRIC, channels > 1 ? PHOTOMETRIC_RGB : PHOTOMETRIC_MINISBLACK) &&
                  TIFFSetField(h.tif, TIFFTAG_ORIENTATION, ORIENTATION_TOPLEFT) &&
                  TIFFSetField(h.tif, TIFFTAG_SAMPLESPERPIXEL, static_cast<std::uint16_t>(channels)) &&
                  TIFFSetField(h.tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG) &&
                  TIFFSetField(h.tif, TIFFTAG_ROWSPERSTRIP, static_cast<std::uint32_t>(rowsPerStrip)) &&
                  TIFFSetField(h.tif, TIFFTAG_SAMPLEFORMAT, sampleFormat) &&
                  (isFloat || TIFFSetField(h.tif, TIFFTAG_PREDICTOR, PREDICTOR_HORIZONTAL));
  if (!ok) throw CodecError(CodecError::Kind::Corrupt, "libtiff refused the image's tags: " + f.message);
  std::vector<unsigned char> row(fileStep);
  for (int y = 0; y < image.rows; ++y) {
    std::memcpy(row.data(), image.ptr(y), fileStep);  // the predictor works in place
    if (TIFFWriteScanline(h.tif, row.data(), static_cast<std::uint32_t>(y), 0) < 0)
      throw CodecError(CodecError::Kind::Corrupt, "libtiff could not encode the image: " + f.message);
  }
  if (!TIFFWriteDirectory(h.tif)) throw CodecError(CodecError::Kind::Corrupt, "libtiff could not finish the file: " + f.message);
  TIFFClose(h.tif);
  h.tif = nullptr;
  return bytes;
}

}  // namespace tof::io::codecs
