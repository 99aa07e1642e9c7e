// Intrinsics files beside imported frames (core/importers/detail/intrinsics_files
// readIntrinsicsFile): Open3D / ClearGrasp / autolab JSON, Azure calibration.json, PCL grabber
// XML, SUN RGB-D intrinsics.txt (a K matrix). The first byte picks the file's name and the
// image sizes.
#include "core/importers/detail/intrinsics_files.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tof;
  static const char* names[] = {"intrinsics.txt", "camera_intrinsic.json", "calibration.json", "grabber.xml",
                                "camera.intr", "K.txt", "camera.json", "intrinsics"};
  static const int sizes[][4] = {{640, 480, 640, 480}, {640, 576, 1280, 720}, {320, 240, 0, 0}, {1024, 1024, 3840, 2160}};
  if (size == 0) return 0;
  const std::string path = fuzz::writeFile(names[data[0] % 8], data + 1, size - 1);
  const auto& s = sizes[(data[0] / 8) % 4];
  fuzz::refusedIsFine([&] { (void)importers::readIntrinsicsFile(path, s[0], s[1], s[2], s[3]); });
  return 0;
}
