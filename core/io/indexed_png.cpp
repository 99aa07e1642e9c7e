#include "core/io/indexed_png.h"

#include <png.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <opencv2/core.hpp>

#include "core/error/errors.h"
#include "core/io/frame.h"
#include "core/serial/atomic_file.h"

namespace tof::io {
namespace {

void onPngError(png_structp png, png_const_charp message) {
  *static_cast<std::string*>(png_get_error_ptr(png)) = message;
  png_longjmp(png, 1);
}
void onPngWarning(png_structp, png_const_charp) {}

struct Reader {
  const std::string* bytes;
  size_t offset = 0;
};

void readBytes(png_structp png, png_bytep out, png_size_t n) {
  auto* r = static_cast<Reader*>(png_get_io_ptr(png));
  if (r->offset + n > r->bytes->size()) png_error(png, "the file ends early (truncated)");
  std::memcpy(out, r->bytes->data() + r->offset, n);
  r->offset += n;
}

void writeBytes(png_structp png, png_bytep data, png_size_t n) {
  auto* out = static_cast<std::vector<unsigned char>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + n);
}
void flushBytes(png_structp) {}

}  // namespace

std::vector<labels::Rgb> paletteOf(const labels::ClassTable& classes) {
  int top = 0;
  for (const labels::ClassInfo& c : classes.classes()) top = std::max(top, static_cast<int>(c.id));
  std::vector<labels::Rgb> palette(static_cast<size_t>(std::min(top, 255) + 1));
  for (const labels::ClassInfo& c : classes.classes())
    if (c.id < palette.size()) palette[c.id] = c.colour;
  return palette;
}

void writeIndexedPng(const std::string& path, const cv::Mat& indices, const std::vector<labels::Rgb>& palette) {
  if (indices.empty() || (indices.type() != CV_8UC1 && indices.type() != CV_16UC1))
    throw InvalidArgumentError("an indexed PNG needs a non-empty CV_8UC1 or CV_16UC1 image");
  if (palette.empty() || palette.size() > 256) throw InvalidArgumentError("a PNG palette holds 1 to 256 colours");
  cv::Mat bytes;
  if (indices.type() == CV_16UC1) {
    double top = 0;
    cv::minMaxLoc(indices, nullptr, &top);
    if (top > 255) throw InvalidArgumentError("label " + std::to_string(static_cast<int>(top)) + " does not fit an indexed PNG (0..255)");
    indices.convertTo(bytes, CV_8UC1);
  } else {
    bytes = indices;
  }
  std::vector<unsigned char> out;
  std::string error;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, onPngError, onPngWarning);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw WriteError(path, "libpng: " + error);
  }
  png_set_write_fn(png, &out, writeBytes, flushBytes);
  png_set_IHDR(png, info, static_cast<png_uint_32>(bytes.cols), static_cast<png_uint_32>(bytes.rows), 8, PNG_COLOR_TYPE_PALETTE,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  std::vector<png_color> colours(palette.size());
  for (size_t i = 0; i < palette.size(); ++i) colours[i] = png_color{palette[i].r, palette[i].g, palette[i].b};
  png_set_PLTE(png, info, colours.data(), static_cast<int>(colours.size()));
  png_write_info(png, info);
  for (int y = 0; y < bytes.rows; ++y) png_write_row(png, const_cast<png_bytep>(bytes.ptr<unsigned char>(y)));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  // Pixels whose index has no palette entry would be shown black by viewers; that is allowed.
  serial::writeFileAtomic(path, out);
}

IndexedImage readIndexedPng(const std::string& path) {
  const std::string bytes = serial::readFileBytes(path);
  if (bytes.size() < 8 || png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8) != 0)
    throw BadInputError(path, "not a PNG file");
  IndexedImage img;
  std::string error;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &error, onPngError, onPngWarning);
  png_infop info = png_create_info_struct(png);
  Reader reader{&bytes};
  // Every C++ object is made before setjmp: a longjmp out of libpng runs no destructor, so one
  // made after it (the row pointers) leaked on every damaged PNG (found by fuzz_label_png).
  std::vector<png_bytep> rows;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw BadInputError(path, error.rfind("not ", 0) == 0 || error.rfind("a 16-bit", 0) == 0 || error.rfind("a label image of", 0) == 0 ? error : "damaged PNG: " + error);
  }
  png_set_read_fn(png, &reader, readBytes);
  png_read_info(png, info);
  const int colourType = png_get_color_type(png, info), depth = png_get_bit_depth(png, info);
  if (colourType != PNG_COLOR_TYPE_PALETTE && colourType != PNG_COLOR_TYPE_GRAY)
    png_error(png, "not an indexed or greyscale PNG (a colour image cannot be read as label indices)");
  if (depth == 16) png_error(png, "a 16-bit PNG: read it as a plain label image, not an indexed one");
  if (depth < 8) png_set_packing(png);  // 1/2/4-bit indices to one byte each (values kept)
  png_read_update_info(png, info);
  const png_uint_32 pw = png_get_image_width(png, info), ph = png_get_image_height(png, info);
  // Label images are on the depth grid (core/io/frame.h): refused from the header, before the
  // pixels are allocated.
  if (pw > static_cast<png_uint_32>(kMaxDepthSide) || ph > static_cast<png_uint_32>(kMaxDepthSide)) {
    char message[160];
    std::snprintf(message, sizeof message, "a label image of %ux%u pixels is larger than the %d pixels a side read", pw, ph,
                  kMaxDepthSide);
    png_error(png, message);
  }
  const int w = static_cast<int>(pw), h = static_cast<int>(ph);
  img.indices.create(h, w, CV_8UC1);
  rows.resize(static_cast<size_t>(h));
  for (int y = 0; y < h; ++y) rows[static_cast<size_t>(y)] = img.indices.ptr<unsigned char>(y);
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  if (colourType == PNG_COLOR_TYPE_PALETTE) {
    png_colorp colours = nullptr;
    int n = 0;
    png_get_PLTE(png, info, &colours, &n);
    for (int i = 0; i < n; ++i) img.palette.push_back(labels::Rgb{colours[i].red, colours[i].green, colours[i].blue});
  }
  png_destroy_read_struct(&png, &info, nullptr);
  return img;
}

}  // namespace tof::io
