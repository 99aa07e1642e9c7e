#pragma once
// The first seed's experiment (Stückler & Behnke, Tables I and II) on the synthetic rig, plus
// the scale test the seed argues for. Everything is generated, so the tables regenerate from the
// settings alone (`tofcli experiment seed1`).
#include <string>
#include <vector>

#include "core/forest/forest.h"
#include "core/task/progress.h"

namespace tof::experiments {

struct SeedExperimentSettings {
  int objectViewFrames = 224;   ///< 7 categories x 4 instances x 8 yaws (the seed: 221)
  int objectMixFrames = 32;     ///< the seed: 32
  int testYawEvery = 4;         ///< object views whose yaw step k has k % testYawEvery == testYawEvery - 1 are the test split
  std::vector<std::string> presets = {"standard-texture", "texture-0.025", "texture-0.1", "depth-0.07",
                                      "texture-depth-0.025", "texture-depth-0.1"};
  forest::ForestSettings forest;  ///< the seed's: 5 trees, depth 10, 25 %, 400 functions, 5 thresholds
  int poolSize = 800;           ///< node functions drawn once per model (each node tries forest.candidateFeatures)
  int subsampling = 2;
  std::uint64_t seed = 1;       ///< scenes and models
  bool scaleTest = true;
  double nearMin = 0.75, nearMax = 0.85, farMin = 1.45, farMax = 1.6;  ///< scale test distances (m)
  int scaleFrames = 112;        ///< object views per distance in the scale test
};

struct Accuracies {
  double global = 0, average = 0;  ///< NaN if not measured
};

struct SeedExperimentRow {
  std::string preset;
  Accuracies withBackground, withoutBackground;
  double trainSeconds = 0;  ///< both models
};

struct SeedExperimentReport {
  std::vector<SeedExperimentRow> objectViews;  ///< Table I: held-out object views
  std::vector<SeedExperimentRow> objectMix;    ///< Table II: trained on all views, tested on object-mix
  std::vector<SeedExperimentRow> scale;        ///< trained near, tested far (objects only and with background)
  int trainFrames = 0, testFrames = 0;
  double seconds = 0;
  /// The tables as Markdown, with the settings that made them.
  std::string markdown(const SeedExperimentSettings& s, const std::string& command) const;
};

SeedExperimentReport runSeedExperiment(const SeedExperimentSettings& s, const JobControl& job = {});

}  // namespace tof::experiments
