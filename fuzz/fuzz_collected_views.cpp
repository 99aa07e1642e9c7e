// The objects' collected views list (objects/views.json, core/objects/collected_views).
#include "core/objects/collected_views.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tof;
  const std::string folder = (fuzz::scratch() / "project").string();
  fuzz::writeFile("project/objects/views.json", data, size);
  fuzz::refusedIsFine([&] { (void)objects::readCollectedViews(folder); });
  return 0;
}
