// An object model file (core/objects/object_model_file readObjectModel).
#include "core/objects/object_model_file.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tof;
  const std::string path = fuzz::writeFile("model.tofobjects", data, size);
  fuzz::refusedIsFine([&] { (void)objects::readObjectModel(path); });
  return 0;
}
