#pragma once
// The model file: one self-contained, versioned JSON document ("tofworkbench.pixel-forest",
// version 1) with the forest, the node functions it reads, the feature specification, the
// preprocessing and forest settings, the class table and the provenance. A digest over the
// content detects corrupt or edited files; a truncated file fails to parse. Written atomically.
#include <string>

#include "core/forest/pixel_forest.h"

namespace tof::forest {

/// The pixel-model file format this build writes and reads up to (a newer file is refused).
constexpr int kPixelModelFormatVersion = 1;

/// What training is told: features, preprocessing and forest. The settings file a user passes to
/// `tofcli train --settings` has these three sections ("features", "preprocess", "forest") with
/// the same fields as a model file; any section or field left out keeps its default.
struct TrainingSettings {
  features::FeatureSpec features = features::presetSpec("texture-depth-0.1");
  preprocess::PreprocessSettings preprocess;
  ForestSettings forest;
};
TrainingSettings readTrainingSettings(const std::string& path);
void writeTrainingSettings(const TrainingSettings& settings, const std::string& path);

void writePixelModel(const PixelModel& model, const std::string& path);
/// The same file with `provenance` in place of the model's own: for a writer that names itself
/// (provenance.software) or the data (sources) without copying the forest. The bytes are those
/// writePixelModel writes of a copy of the model given that provenance.
void writePixelModel(const PixelModel& model, const Provenance& provenance, const std::string& path);
/// Throws FileNotFoundError, BadInputError (naming the file and what is wrong) or
/// UnsupportedFormatError (another format, a newer version).
PixelModel readPixelModel(const std::string& path);

}  // namespace tof::forest
