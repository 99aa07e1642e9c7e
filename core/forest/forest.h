#pragma once
// The random forest engine (the first seed, Stückler & Behnke): K trees, each grown on a
// random fraction of the examples, every node choosing the best of a number of random
// candidate features and thresholds by information gain, examples weighted by the inverse
// frequency of their class. The posterior of an example is the mean of the leaf distributions
// it reaches. This file holds the tabular mode (a node tests one column of a feature matrix),
// which the per-pixel features of a later step feed as well.
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <string>
#include <cmath>
#include <vector>

#include "core/task/progress.h"

namespace tof::forest {

enum class Growth { DepthFirst, BreadthFirst };

/// How a node chooses the thresholds of a candidate function: `Random`, the seed's (the values of
/// `thresholds` randomly drawn examples of the node, the best of them kept); `Histogram`, as
/// XGBoost's and LightGBM's histogram methods (the node's values binned into `histogramBins`
/// quantile bins, every bin edge scored).
enum class ThresholdSearch { Random, Histogram };
const char* thresholdSearchName(ThresholdSearch search);  ///< "random", "histogram"
/// Throws InvalidArgumentError naming the valid choices.
ThresholdSearch thresholdSearchFromName(const std::string& name);

struct ForestSettings {
  int trees = 5;                  ///< K (the seed: 5)
  int maxDepth = 10;              ///< the seed: 10
  double sampleFraction = 0.25;   ///< of the training examples drawn for each tree (the seed: 25 %)
  int candidateFeatures = 400;    ///< node functions tried per node (the seed: 400); capped at the column count
  int thresholds = 5;             ///< thresholds tried per candidate (the seed: 5; random search only)
  ThresholdSearch thresholdSearch = ThresholdSearch::Random;  ///< the seed's random thresholds, or histogram bins
  int histogramBins = 64;         ///< bins per candidate and node for the histogram search (2..256)
  int minSamplesLeaf = 1;         ///< a split leaving fewer examples on a side is not taken
  bool balanceClasses = true;     ///< weight each example by 1 / (frequency of its class)
  Growth growth = Growth::DepthFirst;  ///< order nodes are split in (each reproducible; the trees differ)
  std::uint64_t seed = 1;         ///< same seed and data, same forest, bit for bit

  /// Throws InvalidArgumentError naming the setting that is out of range.
  void validate() const;
};

/// Examples as rows of a CV_32FC1 matrix, labels 0..classes-1.
struct TabularData {
  cv::Mat features;
  std::vector<int> labels;
  int classes = 0;

  void validate() const;  ///< sizes, label range, every class present (InvalidArgumentError)
};

struct Node {
  int feature = -1;       ///< -1: a leaf
  float threshold = 0;    ///< go left if value < threshold
  int left = -1, right = -1;
  int leaf = -1;          ///< index of the leaf distribution
  /// What training knew (models trained before 2026-12-24 and read from their files: NaN, -1):
  /// the split's information gain in bits (entropy of the class-weighted distribution less its
  /// children's, weighted by their shares; NaN for a leaf) and how many training examples of the
  /// tree's draw reached the node. Prediction reads neither.
  float gain = NAN;
  int samples = -1;
};

struct Tree {
  std::vector<Node> nodes;                 ///< nodes[0] is the root
  std::vector<std::vector<float>> leaves;  ///< class distributions (weighted, normalised)
  int depth = 0;
};

class RandomForest {
 public:
  /// Trains on `data` with `settings`; trees grow in parallel, progress is reported per tree
  /// and cancellation checked inside the node loop.
  static RandomForest train(const TabularData& data, const ForestSettings& settings, const JobControl& job = {});

  int classes() const { return classes_; }
  int featureCount() const { return features_; }
  /// Out-of-bag estimates from training: each training example classified by the trees that
  /// did not draw it (NaN for a forest read from a file, or when every example was drawn by
  /// every tree). Optimistic for pixels: neighbours of an out-of-bag pixel were in the bag.
  double oobAccuracy() const { return oobAccuracy_; }
  double oobClassAverage() const { return oobClassAverage_; }
  const std::vector<Tree>& trees() const { return trees_; }

  /// Posterior (CV_32FC1, rows x classes) of every row of a CV_32FC1 feature matrix.
  cv::Mat predict(const cv::Mat& features) const;
  /// Most likely class of every row.
  std::vector<int> classify(const cv::Mat& features) const;

  /// Adds the posterior of one example to out[0..classes) (mean over trees), reading feature
  /// values on demand: only the features on the example's paths are computed.
  template <class ValueOf>
  void accumulatePosterior(ValueOf&& valueOf, float* out) const {
    const float scale = 1.0f / static_cast<float>(trees_.size());
    for (const Tree& t : trees_) {
      int n = 0;
      while (t.nodes[static_cast<size_t>(n)].feature >= 0) {
        const Node& node = t.nodes[static_cast<size_t>(n)];
        n = valueOf(node.feature) < node.threshold ? node.left : node.right;
      }
      const auto& leaf = t.leaves[static_cast<size_t>(t.nodes[static_cast<size_t>(n)].leaf)];
      for (int c = 0; c < classes_; ++c) out[c] += scale * leaf[static_cast<size_t>(c)];
    }
  }

  /// Renumbers the features the trees use as 0..k-1 and returns, for each new number, the
  /// original column: a model then stores only the features it needs.
  std::vector<int> compactFeatures();

  /// A forest from stored trees; throws InvalidArgumentError if a node or leaf index is out of
  /// range, a tree has a cycle, or a leaf's size differs from `classes`.
  static RandomForest fromTrees(int classes, int features, std::vector<Tree> trees);

 private:
  /// All trees in one array for batch prediction, each node's two children side by side (left,
  /// then right), so a step reads one 12-byte record: a leaf has a NaN threshold (never taken)
  /// and its "right child" is itself, so every example takes exactly `depth` branch-free steps.
  struct FlatNode {
    int feature;      ///< column (0 for a leaf)
    float threshold;  ///< NaN for a leaf
    int children;     ///< index of the left child; the right one follows (a leaf: its own index - 1)
  };
  struct Flat {
    std::vector<int> treeStart, treeDepth;
    std::vector<FlatNode> nodes;
    std::vector<int> leafOffset;  ///< per node, into leafValues (already divided by the tree count); -1 inner
    std::vector<float> leafValues;  ///< leafStride values a leaf: the classes, then zeros
    int leafStride = 0;             ///< the class count rounded up to a multiple of 4 (SSE additions)
    /// Trees up to kCompleteDepth deep are walked in a second, complete layout: slot i's children
    /// are slots 2i + 1 and 2i + 2 (computed, not read), a leaf above the last level continues as
    /// always-right slots (NaN threshold) down to it, and the last level's slots map to leaves.
    struct Slot {
      float threshold;
      int feature;
    };
    std::vector<Slot> slots;
    std::vector<int> slotStart;    ///< per tree, into slots; -1 for a tree walked in `nodes`
    std::vector<int> leafOfSlot;   ///< per last-level slot, into leafValues
    std::vector<int> leafOfStart;  ///< per tree, into leafOfSlot
  };
  static constexpr int kCompleteDepth = 12;  ///< 2^13 - 1 slots of 8 bytes a tree at most
  /// Walks every row of `features` through every tree, a batch of rows at a time; `sink(first row,
  /// rows, posteriors, stride)` gets each batch's posteriors (rows x classes, row-major, `stride`
  /// floats a row) to keep or reduce.
  template <class Sink>
  void predictBatches(const cv::Mat& features, Sink&& sink) const;
  void flatten();
  void computeOutOfBag(const TabularData& data, const std::vector<std::vector<char>>& inBag);

  int classes_ = 0, features_ = 0;
  double oobAccuracy_ = NAN, oobClassAverage_ = NAN;
  std::vector<Tree> trees_;
  Flat flat_;
};

/// A NaN feature value is never below a threshold: it always goes right, in training and in
/// prediction alike, so missing measurements need no special value.

/// Fraction of rows whose most likely class is their label.
double accuracy(const std::vector<int>& predicted, const std::vector<int>& labels);

}  // namespace tof::forest
