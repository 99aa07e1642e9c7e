#pragma once
// The model file: one self-contained, versioned JSON document ("tofworkbench.pixel-forest",
// version 1) with the forest, the node functions it reads, the feature specification, the
// preprocessing and forest settings, the class table and the provenance. A digest over the
// content detects corrupt or edited files; a truncated file fails to parse. Written atomically.
#include <string>

#include "core/forest/pixel_forest.h"

namespace tof::forest {

void writePixelModel(const PixelModel& model, const std::string& path);
/// Throws FileNotFoundError, BadInputError (naming the file and what is wrong) or
/// UnsupportedFormatError (another format, a newer version).
PixelModel readPixelModel(const std::string& path);

}  // namespace tof::forest
