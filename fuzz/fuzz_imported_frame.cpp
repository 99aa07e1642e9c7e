// The images importers read (core/importers/image_frames): NYU disparity PGM, SUN RGB-D
// bit-rotated PNG, UW and TUM millimetre PNG, float TIFF, .npy and OpenEXR depth, colour PPM /
// JPEG / PNG, label PNG and .npy; depth decoded with each dataset's convention. The first byte
// picks the file's name (its extension) and the stream.
#include <cmath>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/importers/depth_coding.h"
#include "core/importers/image_frames.h"
#include "core/io/codecs/codecs.h"
#include "fuzz_support.h"

namespace {

// Seeds of 16x12 pixels for every kind but OpenEXR (its seed is ClearGrasp's real file), each
// behind the byte that picks its kind: the real 640x480 frames decode at about a hundred a
// second under the fuzzer, these at thousands, through the same code paths.
void dumpSeeds() {
  using namespace tof;
  constexpr int w = 16, h = 12;
  cv::Mat mm(h, w, CV_16UC1), metres(h, w, CV_32FC1), bgr(h, w, CV_8UC3), ids(h, w, CV_8UC1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      mm.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>(x == y ? 0 : 600 + 11 * x + 7 * y);
      metres.at<float>(y, x) = x == y ? NAN : 0.6f + 0.011f * static_cast<float>(x);
      bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(15 * x), static_cast<uchar>(20 * y), 90);
      ids.at<uchar>(y, x) = static_cast<uchar>(x < 8 ? 0 : 1 + y % 3);
    }
  const auto bytes = [](const std::vector<unsigned char>& b) { return std::string(b.begin(), b.end()); };
  const auto pnm = [&](const char* magic, const cv::Mat& m, int maxValue) {  // PGM / PPM: big-endian samples
    std::string s = std::string(magic) + "\n" + std::to_string(w) + " " + std::to_string(h) + "\n" + std::to_string(maxValue) + "\n";
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (m.type() == CV_16UC1) {
          const std::uint16_t v = m.at<std::uint16_t>(y, x);
          s += static_cast<char>(v >> 8), s += static_cast<char>(v & 0xff);
        } else {
          const cv::Vec3b c = m.at<cv::Vec3b>(y, x);
          s += static_cast<char>(c[2]), s += static_cast<char>(c[1]), s += static_cast<char>(c[0]);
        }
    return s;
  };
  const auto npy = [&](const cv::Mat& m) {  // NumPy's format 1.0: magic, header length, a dict padded to 64 bytes
    const char* descr = m.type() == CV_8UC1 ? "|u1" : m.type() == CV_16UC1 ? "<u2" : "<f4";
    std::string dict = std::string("{'descr': '") + descr + "', 'fortran_order': False, 'shape': (" + std::to_string(h) +
                       ", " + std::to_string(w) + "), }";
    while ((10 + dict.size() + 1) % 64) dict += ' ';
    dict += '\n';
    std::string s = std::string("\x93NUMPY\x01\x00", 8) + static_cast<char>(dict.size() & 0xff) + static_cast<char>(dict.size() >> 8) + dict;
    for (int y = 0; y < h; ++y) s.append(reinterpret_cast<const char*>(m.ptr(y)), m.cols * m.elemSize());
    return s;
  };
  const auto seed = [](int kind, const std::string& file) { fuzz::dumpSeed("small_" + std::to_string(kind), std::string(1, static_cast<char>(kind)) + file); };
  cv::Mat disparity;
  mm.convertTo(disparity, CV_16UC1, 1.0, 100.0);
  seed(0, pnm("P5", disparity, 2047));
  seed(1, bytes(io::codecs::encodePng(mm)));  // SUN's rotation is applied when read
  seed(2, bytes(io::codecs::encodePng(mm)));
  seed(3, bytes(io::codecs::encodePng(mm)));
  seed(4, bytes(io::codecs::encodeTiff(metres)));
  seed(5, npy(metres));
  fuzz::dumpSeed("small_5_uint16", std::string(1, char(5)) + npy(mm));
  seed(7, pnm("P6", bgr, 255));
  seed(8, bytes(io::codecs::encodeJpeg(bgr, 90)));
  seed(9, bytes(io::codecs::encodePng(bgr)));
  seed(10, bytes(io::codecs::encodePng(ids)));
  seed(11, npy(ids));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tof;
  static const bool seeded = (dumpSeeds(), true);
  (void)seeded;
  struct Kind {
    const char* name;
    int stream;  // 0 depth, 1 colour, 2 labels
    tof::importers::DepthConvention convention;
  };
  static const Kind kinds[] = {
      {"d-1315166703.128-2678167974.pgm", 0, {tof::importers::DepthCoding::NyuDisparity, 0}},
      {"depth/0000001.png", 0, {tof::importers::DepthCoding::SunBitRotated, 0.001}},
      {"apple_1_1_1_depth.png", 0, {tof::importers::DepthCoding::Linear, 0.001}},
      {"depth/1305031102.160407.png", 0, {tof::importers::DepthCoding::Linear, 0.0002}},
      {"depth.tiff", 0, {}},
      {"depth.npy", 0, {}},
      {"depth.exr", 0, {}},
      {"r-1315166703.129-2678183453.ppm", 1, {}},
      {"image/0000001.jpg", 1, {}},
      {"apple_1_1_1.png", 1, {}},
      {"apple_1_1_1_mask.png", 2, {}},
      {"labels.npy", 2, {}},
  };
  if (size == 0) return 0;
  const Kind& k = kinds[data[0] % (sizeof kinds / sizeof kinds[0])];
  const std::string path = fuzz::writeFile(k.name, data + 1, size - 1);
  fuzz::refusedIsFine([&] { (void)importers::frameImageSize(path, "depth"); });
  fuzz::refusedIsFine([&] {
    if (k.stream == 0) {
      const cv::Mat raw = importers::readRawDepth(path);
      if (raw.type() == CV_16UC1) (void)tof::importers::decodeDepth(raw, k.convention);
    } else if (k.stream == 1) {
      (void)importers::readColour(path);
    } else {
      std::vector<tof::labels::Rgb> palette;
      (void)importers::readLabelImage(path, &palette);
    }
  });
  return 0;
}
