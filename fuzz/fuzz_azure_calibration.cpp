// Azure Kinect calibration JSON (the factory calibration, as a folder's calibration.json or an
// .mkv's attachment; core/importers/detail/intrinsics_files readAzureCalibration, in memory).
// The first byte picks the depth and colour modes the recording has.
#include "core/importers/detail/intrinsics_files.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tof;
  static const int modes[][4] = {{640, 576, 1280, 720}, {320, 288, 1920, 1080}, {512, 512, 2560, 1440},
                                 {1024, 1024, 2048, 1536}, {640, 576, 0, 0}, {1024, 1024, 4096, 3072}};
  if (size == 0) return 0;
  const auto& m = modes[data[0] % 6];
  const std::string json(reinterpret_cast<const char*>(data + 1), size - 1);
  fuzz::refusedIsFine([&] { (void)importers::readAzureCalibration(json, "calibration.json", m[0], m[1], m[2], m[3]); });
  return 0;
}
