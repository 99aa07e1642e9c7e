#include <cctype>
#include <cstdint>
#include <cstring>
#include <string>

#include "core/io/codecs/codecs.h"
#include "core/memory/memory_bound.h"

namespace tof::io::codecs {

Format sniffFormat(const unsigned char* d, size_t n) {
  if (n >= 8 && std::memcmp(d, "\x89PNG\r\n\x1a\n", 8) == 0) return Format::Png;
  if (n >= 3 && d[0] == 0xFF && d[1] == 0xD8 && d[2] == 0xFF) return Format::Jpeg;
  if (n >= 4 && (std::memcmp(d, "II*\0", 4) == 0 || std::memcmp(d, "MM\0*", 4) == 0 || std::memcmp(d, "II+\0", 4) == 0 ||
                 std::memcmp(d, "MM\0+", 4) == 0))
    return Format::Tiff;
  if (n >= 2 && d[0] == 'B' && d[1] == 'M') return Format::Bmp;
  if (n >= 3 && d[0] == 'P' && d[1] >= '1' && d[1] <= '6' && std::isspace(d[2])) return Format::Pnm;
  return Format::Unknown;
}

Format formatOfExtension(const std::string& extension) {
  std::string e;
  for (char c : extension) e += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (e == ".png") return Format::Png;
  if (e == ".tif" || e == ".tiff") return Format::Tiff;
  if (e == ".jpg" || e == ".jpeg" || e == ".jpe") return Format::Jpeg;
  if (e == ".bmp" || e == ".dib") return Format::Bmp;
  if (e == ".pgm" || e == ".ppm" || e == ".pnm") return Format::Pnm;
  return Format::Unknown;
}

void checkPixelCount(const char* format, long long width, long long height) {
  // each side below 2^31 (the decoders' sizes are 32-bit), so the product cannot overflow
  if (width > INT32_MAX || height > INT32_MAX || width * height > kMaxPixels)
    throw CodecError(CodecError::Kind::Unsupported, std::string(format) + " of " + std::to_string(width) + "x" +
                                                        std::to_string(height) + " pixels is larger than the 2^30 pixels read");
}

void checkDecodedSize(const char* format, long long width, long long height, long long bytesPerPixel) {
  checkPixelCount(format, width, height);
  const std::uint64_t bytes = static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height) *
                              static_cast<std::uint64_t>(bytesPerPixel < 1 ? 1 : bytesPerPixel),
                      machine = memory::machineMemoryBytes();
  if (machine != 0 && bytes > machine)
    throw CodecError(CodecError::Kind::TooLarge, std::string(format) + " of " + std::to_string(width) + "x" +
                                                     std::to_string(height) + " pixels needs " + memory::memorySizeText(bytes) +
                                                     ", more than this machine's memory (" + memory::memorySizeText(machine) + ")");
}

const char* formatName(Format f) {
  switch (f) {
    case Format::Png: return "PNG";
    case Format::Tiff: return "TIFF";
    case Format::Jpeg: return "JPEG";
    case Format::Bmp: return "BMP";
    case Format::Pnm: return "PNM";
    default: return "unknown";
  }
}

}  // namespace tof::io::codecs
