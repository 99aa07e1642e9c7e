// The Azure Kinect .mkv demuxer path (core/importers/detail/azure_mkv, FFmpeg's demuxer): the
// track headers and packet times, then the first and last captures' images.
#include <opencv2/core.hpp>

#include "core/importers/detail/azure_mkv.h"
#include "core/io/codecs/codecs.h"
#include "fuzz_support.h"
#include "tests/support/k4a_mkv.h"

namespace {

// Seeds of a few kilobytes in k4arecorder's layout (the real 1.7 MB recording is read at 14 a
// second, docs/reliability.md): MJPEG colour with an index and an attachment, BGRA colour
// without an index, depth alone.
void dumpSeeds() {
  using namespace tof;
  const auto depth = [](int w, int h, int k) {
    cv::Mat d(h, w, CV_16UC1);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) d.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>(x == y ? 0 : 400 + 7 * x + 5 * y + k);
    return test::k4a::big16(d);
  };
  test::k4a::Recording mjpeg;
  mjpeg.depthWidth = 16, mjpeg.depthHeight = 12;
  mjpeg.colourFourcc = "MJPG", mjpeg.colourWidth = 16, mjpeg.colourHeight = 12;
  mjpeg.calibrationJson = R"({"CalibrationInformation": {"Cameras": []}})";
  const std::vector<unsigned char> jpeg = io::codecs::encodeJpeg(cv::Mat(12, 16, CV_8UC3, cv::Scalar(40, 120, 200)), 90);
  for (int i = 0; i < 3; ++i)
    mjpeg.captures.push_back({100000 + 33333 * i, depth(16, 12, i), depth(16, 12, 50 + i), std::string(jpeg.begin(), jpeg.end()), -160});
  fuzz::dumpSeed("small_mjpeg.mkv", test::k4a::write(mjpeg));
  test::k4a::Recording bgra;
  bgra.depthWidth = 8, bgra.depthHeight = 6, bgra.cues = false;
  bgra.colourFourcc = "BGRA", bgra.colourWidth = 4, bgra.colourHeight = 3;
  for (int i = 0; i < 2; ++i) bgra.captures.push_back({5000 + 100000 * i, depth(8, 6, i), depth(8, 6, i + 9), std::string(48, char(i + 1)), 0});
  fuzz::dumpSeed("small_bgra.mkv", test::k4a::write(bgra));
  test::k4a::Recording bare;
  bare.depthWidth = 8, bare.depthHeight = 6, bare.irTrack = false;
  bare.captures.push_back({0, depth(8, 6, 3), "", "", 0});
  fuzz::dumpSeed("small_depth_only.mkv", test::k4a::write(bare));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tof;
  static const bool seeded = (dumpSeeds(), true);
  (void)seeded;
  const std::string path = fuzz::writeFile("recording.mkv", data, size);
  fuzz::refusedIsFine([&] {
    const importers::MkvLayout layout = importers::scanAzureMkv(path);
    if (layout.captures.empty()) return;
    fuzz::refusedIsFine([&] { (void)importers::readAzureMkvCapture(path, layout.captures.front()); });
    fuzz::refusedIsFine([&] { (void)importers::readAzureMkvCapture(path, layout.captures.back()); });
  });
  return 0;
}
