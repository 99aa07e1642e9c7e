// PCD header and body (core/importers/detail/pcd_frames): the header is parsed and checked
// against the file, then the organized cloud is loaded (ascii, binary, binary_compressed).
#include "core/importers/detail/pcd_frames.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tof;
  const std::string path = fuzz::writeFile("cloud.pcd", data, size);
  fuzz::refusedIsFine([&] { (void)importers::checkPcd(path); });
  fuzz::refusedIsFine([&] { (void)importers::loadPcdFrame(path); });
  return 0;
}
