// TUM RGB-D lists (rgb.txt, depth.txt: "timestamp path" lines, core/importers/detail/file_layout
// readTimedList), then the association of a list with itself as the importer pairs them.
#include "core/importers/detail/file_layout.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tof;
  const std::string path = fuzz::writeFile("depth.txt", data, size);
  fuzz::refusedIsFine([&] {
    const auto list = importers::readTimedList(path);
    (void)importers::associateByTime(list, list, 0.02);
  });
  return 0;
}
