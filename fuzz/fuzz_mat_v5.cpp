// MATLAB level 5 .mat files (core/importers/detail/mat_v5): YCB-Video's -meta.mat arrays, any
// variable by name, and UW RGB-D Scenes' labelled boxes (core/importers/uw_scene_boxes).
#include "core/importers/detail/mat_v5.h"
#include "core/importers/uw_scene_boxes.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tof;
  const std::string path = fuzz::writeFile("scene-meta.mat", data, size);
  fuzz::refusedIsFine([&] { (void)importers::readMatArrays(path, {"factor_depth", "intrinsic_matrix", "depths"}); });
  fuzz::refusedIsFine([&] { (void)importers::readMatValue(path, "bboxes"); });
  fuzz::refusedIsFine([&] { (void)tof::importers::readUwSceneBoxes(path); });
  return 0;
}
