#pragma once
// What a per-pixel forest uses (issue 26, item 2): for every split node the node function it
// chose (feature kind, selection radius, channel, function), its depth and threshold; the depths
// at which leaves end; tables of those counts by kind and radius, channel, function and depth.
// And the path one pixel takes through each tree: the node functions that decided it, their
// values and thresholds, and the leaf it ends in (the leaf predictFrame reads).
//
// Forests trained since 2026-12-24 keep per node the information gain of its split and how many
// training pixels reached it (forest::Node::gain, samples; optional arrays of the model file).
// Models trained before have neither: hasGain and hasLeafPixels are then false, and the gains
// and leaf pixels below are left empty or zero.
#include <cmath>
#include <string>
#include <vector>

#include "core/features/feature_spec.h"

namespace tof::features {
struct FrameFeatures;
}

namespace tof::forest {

struct PixelModel;

/// One split node of one tree.
struct SplitInfo {
  int tree = 0, node = 0;
  int depth = 0;           ///< the root is depth 0
  int function = 0;        ///< index into PixelModel::functions
  features::FeatureKind kind = features::FeatureKind::Texture;
  double radius = 0;       ///< the selection radius of the feature group the function belongs to
  int channel = 0;         ///< meaningless for chi-squared (which compares whole FPFHs)
  features::Function fn = features::Function::Value;
  float threshold = 0;
  float gain = NAN;        ///< the split's information gain, bits (NaN: not kept)
  int samples = -1;        ///< training pixels of the tree's draw that reached the node (-1: not kept)
  /// gain x samples / the root's samples: the part of the tree's entropy decrease this node brings
  /// (summed over a tree's nodes, about the root's entropy less the leaves'; NaN: not kept).
  double weightedGain = NAN;
};

/// One row of a table: how many split nodes fall under `key`, also per depth (perDepth[d]).
struct UsageRow {
  std::string key;
  long splits = 0;
  std::vector<long> perDepth;
  /// The rows' SplitInfo::weightedGain summed over their nodes and divided by the tree count: the
  /// mean information gain per tree, in bits, that these node functions bring (0 when not kept).
  double gain = 0;
  std::vector<double> gainPerDepth;
};

struct ModelInfo {
  int trees = 0;
  int maxDepthSetting = 0;   ///< ForestSettings::maxDepth the forest was trained with
  long splitNodes = 0, leaves = 0;
  int deepestLeaf = 0;       ///< the largest depth a leaf ends at
  std::vector<SplitInfo> splits;  ///< tree by tree, nodes in stored order
  std::vector<long> leafDepths;   ///< leafDepths[d]: leaves ending at depth d (size deepestLeaf + 1)
  std::vector<long> splitsPerDepth;  ///< split nodes at depth d (size deepestLeaf)
  std::vector<double> gainPerDepth;  ///< the weighted gain of depth d's splits, mean per tree (bits)
  double totalGain = 0;              ///< summed over every split, mean per tree (bits)
  std::vector<long> leafPixels;      ///< training pixels reaching each leaf, tree by tree (empty: not kept)
  /// leafPixelHistogram[k]: leaves reached by 2^k .. 2^(k+1) - 1 training pixels (k = 0: one pixel).
  std::vector<long> leafPixelHistogram;
  /// The tables, each row's splits summing to splitNodes; rows with no split are left out, and
  /// rows are in a fixed order (the spec's groups, then channels, then functions as declared).
  std::vector<UsageRow> byGroup;     ///< "texture 0.1 m", "shape 0.07 m", "standard-texture 8 px"
  std::vector<UsageRow> byKind;      ///< "texture", "shape", "fpfh", "standard-texture"
  std::vector<UsageRow> byChannel;   ///< channelName(): "texture L", "shape I1", "fpfh f2", "fpfh chi-squared"
  std::vector<UsageRow> byFunction;  ///< "value", "abs", "sum", ...
  bool hasGain = false;        ///< every split keeps its information gain (forests trained since 2026-12-24)
  bool hasLeafPixels = false;  ///< every node keeps its training pixel count
};

/// The channel a node function reads, for tables: "texture L" / "a" / "b" (standard-texture
/// likewise), "shape curvature" / "I1" / "I2" / "I3", the FPFH's angle histogram ("fpfh f1",
/// "fpfh f2", "fpfh f3": bins 0-10, 11-21, 22-32) or "fpfh chi-squared" (both whole histograms).
std::string channelName(features::FeatureKind kind, int channel, features::Function fn);

/// The selection radius of the function's feature group: the spec's group of the function's kind
/// (of several such groups, the smallest whose radius holds the function's offsets).
double functionRadius(const features::FeatureSpec& spec, const features::NodeFunction& f);
/// "texture 0.1 m", "standard-texture 8 px".
std::string groupName(features::FeatureKind kind, double radius);

/// Walks every tree of `model`. Cheap: no frame is touched.
ModelInfo modelInfo(const PixelModel& model);

/// One node on a pixel's path.
struct PathStep {
  int depth = 0;
  int node = 0;
  int function = 0;         ///< index into PixelModel::functions
  std::string description;  ///< features::describe of the function
  float value = 0;          ///< the function's value at the pixel (NaN: missing, goes right)
  float threshold = 0;
  bool left = false;        ///< value < threshold
};

struct TreePath {
  std::vector<PathStep> steps;  ///< root first
  int leafNode = -1;
  int leafDepth = 0;
  std::vector<float> leaf;      ///< the leaf's class distribution (model class order)
};

struct DecisionPath {
  int x = -1, y = -1;           ///< the grid pixel evaluated (the one predictFrame classifies the cell by)
  bool classified = false;      ///< false: no valid depth there (predictFrame leaves the pixel unlabelled)
  std::vector<TreePath> trees;  ///< one per tree when classified, else empty
  std::vector<float> posterior; ///< mean of the leaves: predictFrame's posterior of the pixel
};

/// The path pixel (x, y) of `frame` takes through each tree of `model`: the pixel's cell's grid
/// pixel (x and y rounded down to multiples of spec.subsampling, as predictFrame classifies it),
/// its node functions evaluated with features::evaluate as prediction does. `frame` is prepared
/// for the model (predictionSpec) as for predictFrame. InvalidArgumentError when (x, y) is outside
/// the frame or the model's functions do not match its forest.
DecisionPath decisionPath(const PixelModel& model, const features::FrameFeatures& frame, int x, int y);

}  // namespace tof::forest
