// A pixel model file (.tofforest, core/forest/model_file readPixelModel) and training settings.
#include "core/forest/model_file.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tof;
  const std::string path = fuzz::writeFile("model.tofforest", data, size);
  fuzz::refusedIsFine([&] { (void)forest::readPixelModel(path); });
  fuzz::refusedIsFine([&] { (void)forest::readTrainingSettings(path); });
  return 0;
}
