#pragma once
// What a per-pixel forest uses (issue 26, item 2): for every split node the node function it
// chose (feature kind, selection radius, channel, function), its depth and threshold; the depths
// at which leaves end; tables of those counts by kind and radius, channel, function and depth.
// And the path one pixel takes through each tree: the node functions that decided it, their
// values and thresholds, and the leaf it ends in (the leaf predictFrame reads).
//
// Model files (format version 1) keep each node's function, threshold and children and each
// leaf's normalised class distribution; they keep neither the information gain of a split nor
// how many training pixels reached a node or leaf. Those are therefore not reported here
// (ModelInfo::hasGain and hasLeafPixels say so, for a later format that keeps them).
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
};

/// One row of a table: how many split nodes fall under `key`, also per depth (perDepth[d]).
struct UsageRow {
  std::string key;
  long splits = 0;
  std::vector<long> perDepth;
};

struct ModelInfo {
  int trees = 0;
  int maxDepthSetting = 0;   ///< ForestSettings::maxDepth the forest was trained with
  long splitNodes = 0, leaves = 0;
  int deepestLeaf = 0;       ///< the largest depth a leaf ends at
  std::vector<SplitInfo> splits;  ///< tree by tree, nodes in stored order
  std::vector<long> leafDepths;   ///< leafDepths[d]: leaves ending at depth d (size deepestLeaf + 1)
  std::vector<long> splitsPerDepth;  ///< split nodes at depth d (size deepestLeaf)
  /// The tables, each row's splits summing to splitNodes; rows with no split are left out, and
  /// rows are in a fixed order (the spec's groups, then channels, then functions as declared).
  std::vector<UsageRow> byGroup;     ///< "texture 0.1 m", "shape 0.07 m", "standard-texture 8 px"
  std::vector<UsageRow> byKind;      ///< "texture", "shape", "fpfh", "standard-texture"
  std::vector<UsageRow> byChannel;   ///< channelName(): "texture L", "shape I1", "fpfh f2", "fpfh chi-squared"
  std::vector<UsageRow> byFunction;  ///< "value", "abs", "sum", ...
  bool hasGain = false;        ///< information gain per split: not kept by model files (version 1)
  bool hasLeafPixels = false;  ///< training pixels per leaf: not kept by model files (version 1)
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
