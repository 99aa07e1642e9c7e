// The images importers read (core/importers/image_frames): NYU disparity PGM, SUN RGB-D
// bit-rotated PNG, UW and TUM millimetre PNG, float TIFF, .npy and OpenEXR depth, colour PPM /
// JPEG / PNG, label PNG and .npy; depth decoded with each dataset's convention. The first byte
// picks the file's name (its extension) and the stream.
#include "core/importers/depth_coding.h"
#include "core/importers/image_frames.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tof;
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
