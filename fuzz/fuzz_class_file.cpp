// An importer's class-name file (JSON {"value": "name"} or "value name" lines,
// core/importers/label_classes readClassFile).
#include "core/importers/label_classes.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tof;
  const std::string path = fuzz::writeFile("classes.txt", data, size);
  fuzz::refusedIsFine([&] { (void)importers::readClassFile(path); });
  return 0;
}
