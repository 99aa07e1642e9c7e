// Rig / calibration JSON (core/camera/rig readRig), the validated rig.
#include "core/camera/rig.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tof;
  const std::string path = fuzz::writeFile("calibration.json", data, size);
  fuzz::refusedIsFine([&] {
    const Rig rig = readRig(path);
    rig.validate(path);
  });
  return 0;
}
