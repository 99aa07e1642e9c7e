#pragma once
// The training settings flags that tofcli train, features and sweep share: a preset or a settings
// file, then any flag given on top.
#include <CLI/CLI.hpp>
#include <string>

#include "core/error/errors.h"
#include "core/features/feature_spec.h"
#include "core/forest/model_file.h"

namespace tofcli {

using tof::forest::TrainingSettings;

/// Training settings: a preset or a settings file, then any flag given on top.
struct SettingsOptions {
  std::string preset = "texture-depth-0.1", settingsFile, neighbourhood, thresholdSearch, largeFrames;
  int trees = -1, depth = -1, candidates = -1, thresholds = -1, bins = -1, minLeaf = -1, pool = -1, subsampling = -1;
  double fraction = -1;
  long long seed = -1;
  bool noBalance = false, breadthFirst = false;

  /// `forest`: also the forest's own flags (not for commands that only compute features).
  void add(CLI::App* cmd, bool forest = true) {
    std::string presets;
    for (const auto& n : tof::features::presetNames()) presets += (presets.empty() ? "" : ", ") + n;
    cmd->add_option("--features", preset, "Feature preset: " + presets)->capture_default_str();
    cmd->add_option("--settings", settingsFile, "Training settings JSON (sections features, preprocess, forest; overrides --features)");
    if (forest) {
      cmd->add_option("--trees", trees, "Trees (default 5)");
      cmd->add_option("--depth", depth, "Maximum depth (default 10)");
      cmd->add_option("--fraction", fraction, "Fraction of training pixels per tree (default 0.25)");
      cmd->add_option("--candidates", candidates, "Node functions tried per node (default 400)");
      cmd->add_option("--thresholds", thresholds, "Random thresholds tried per node function (default 5)");
      cmd->add_option("--threshold-search", thresholdSearch,
                      "random (the seed's: --thresholds drawn values) or histogram (every edge of --bins quantile bins); "
                      "default random")
          ->check(CLI::IsMember({"random", "histogram"}));
      cmd->add_option("--bins", bins, "Quantile bins per node function for --threshold-search histogram, 2..256 (default 64)");
      cmd->add_option("--min-leaf", minLeaf, "Minimum pixels per leaf (default 1)");
    }
    cmd->add_option("--pool", pool, "Random node functions drawn for the trees to choose from (default 2000)");
    cmd->add_option("--subsampling", subsampling, "Classify every n-th pixel in both directions (default 2)");
    cmd->add_option("--neighbourhood", neighbourhood, "Surface neighbourhood: exact (sphere) or integral-image (fast)");
    cmd->add_option("--large-frames", largeFrames,
                    "Geometry on frames of more than 50000 pixels (Kinect and larger): on (default: surface=0.01,fpfh-sites=0.01,grid,coarse), off "
                    "(every pixel, the exact sphere, as models before 2026-12-16), or parts: surface[=M] (the sphere's window "
                    "read on a lattice of M metres, 0.01), fpfh[=M] (FPFH's neighbours from a lattice of M metres, 0.01: "
                    "about 14x faster, less accurate on depth features), fpfh-sites[=M] (FPFH's SPFHs only at the points "
                    "of a lattice of M metres, each from every grid neighbour, 0.01), grid (surface and shape queries on the classified "
                    "grid only), coarse (the forest at every 2nd grid pixel first; a pixel between coarse pixels of one label "
                    "takes it without a walk: about a third of the walks)");
    cmd->add_option("--seed", seed, forest ? "Seed of the pool and the forest (default 1)" : "Seed of the pool (default 1)");
    if (forest) {
      cmd->add_flag("--no-balance", noBalance, "Do not weight pixels by inverse class frequency");
      cmd->add_flag("--breadth-first", breadthFirst, "Split all nodes of one depth before the next (default: depth first)");
    }
  }

  TrainingSettings resolve() const {
    TrainingSettings s;
    if (!settingsFile.empty()) {
      s = tof::forest::readTrainingSettings(settingsFile);
    } else {
      s.features = tof::features::presetSpec(preset);
    }
    if (trees >= 0) s.forest.trees = trees;
    if (depth >= 0) s.forest.maxDepth = depth;
    if (fraction >= 0) s.forest.sampleFraction = fraction;
    if (candidates >= 0) s.forest.candidateFeatures = candidates;
    if (thresholds >= 0) s.forest.thresholds = thresholds;
    if (!thresholdSearch.empty()) s.forest.thresholdSearch = tof::forest::thresholdSearchFromName(thresholdSearch);
    if (bins >= 0) s.forest.histogramBins = bins;
    if (minLeaf >= 0) s.forest.minSamplesLeaf = minLeaf;
    if (pool >= 0) s.features.poolSize = pool;
    if (subsampling >= 0) s.features.subsampling = subsampling;
    if (seed >= 0) s.forest.seed = s.features.seed = static_cast<std::uint64_t>(seed);
    if (noBalance) s.forest.balanceClasses = false;
    if (breadthFirst) s.forest.growth = tof::forest::Growth::BreadthFirst;
    if (!neighbourhood.empty()) {
      if (neighbourhood == "exact") s.features.surface.neighbourhood = tof::geometry::Neighbourhood::Exact;
      else if (neighbourhood == "integral-image") s.features.surface.neighbourhood = tof::geometry::Neighbourhood::IntegralImage;
      else throw tof::InvalidArgumentError("--neighbourhood is exact or integral-image, not '" + neighbourhood + "'");
    }
    if (!largeFrames.empty()) s.features.largeFrames = tof::features::largeFramesFromParts(largeFrames);
    s.features.validate();
    s.preprocess.validate();
    s.forest.validate();
    return s;
  }
};

}  // namespace tofcli
