#include "core/forest/forest.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>
#include <random>

#include "core/error/errors.h"

namespace tof::forest {
namespace {

double entropy(const std::vector<double>& h, double total) {
  if (total <= 0) return 0;
  double e = 0;
  for (double v : h)
    if (v > 0) {
      const double p = v / total;
      e -= p * std::log2(p);
    }
  return e;
}

struct Builder {
  const TabularData& data;
  const ForestSettings& s;
  const std::vector<double>& classWeight;
  const JobControl& job;
  std::mt19937_64 rng;
  Tree tree;
  std::vector<int> idx;

  int makeLeaf(const std::vector<double>& hist, double total) {
    std::vector<float> dist(hist.size());
    for (size_t c = 0; c < hist.size(); ++c) dist[c] = total > 0 ? static_cast<float>(hist[c] / total) : 0.0f;
    tree.leaves.push_back(std::move(dist));
    Node n;
    n.leaf = static_cast<int>(tree.leaves.size() - 1);
    tree.nodes.push_back(n);
    return static_cast<int>(tree.nodes.size() - 1);
  }

  /// Grows the subtree over idx[begin, end) depth-first; returns its node index.
  int grow(int begin, int end, int depth) {
    job.checkCancelled();
    tree.depth = std::max(tree.depth, depth);
    const int C = data.classes;
    std::vector<double> hist(static_cast<size_t>(C), 0.0);
    double total = 0;
    for (int i = begin; i < end; ++i) {
      const int l = data.labels[static_cast<size_t>(idx[static_cast<size_t>(i)])];
      hist[static_cast<size_t>(l)] += classWeight[static_cast<size_t>(l)];
      total += classWeight[static_cast<size_t>(l)];
    }
    const int n = end - begin;
    const bool pure = std::count_if(hist.begin(), hist.end(), [](double v) { return v > 0; }) <= 1;
    if (depth >= s.maxDepth || pure || n < 2 * s.minSamplesLeaf) return makeLeaf(hist, total);

    const double parentEntropy = entropy(hist, total);
    const int cols = data.features.cols;
    std::vector<int> candidates(static_cast<size_t>(cols));
    std::iota(candidates.begin(), candidates.end(), 0);
    const int tries = std::min(s.candidateFeatures, cols);
    for (int k = 0; k < tries; ++k)  // partial Fisher-Yates: the first `tries` are a random subset
      std::swap(candidates[static_cast<size_t>(k)], candidates[static_cast<size_t>(k + std::uniform_int_distribution<int>(0, cols - 1 - k)(rng))]);

    double bestGain = 1e-12;
    int bestFeature = -1;
    float bestThreshold = 0;
    std::vector<float> thresholds(static_cast<size_t>(s.thresholds));
    std::vector<double> left(static_cast<size_t>(s.thresholds) * static_cast<size_t>(C));
    std::vector<double> leftTotal(static_cast<size_t>(s.thresholds));
    std::vector<int> leftCount(static_cast<size_t>(s.thresholds));
    std::uniform_int_distribution<int> pick(begin, end - 1);
    for (int k = 0; k < tries; ++k) {
      const int f = candidates[static_cast<size_t>(k)];
      // Thresholds: the feature's value at randomly chosen examples of this node.
      for (auto& t : thresholds) t = data.features.at<float>(idx[static_cast<size_t>(pick(rng))], f);
      std::fill(left.begin(), left.end(), 0.0);
      std::fill(leftTotal.begin(), leftTotal.end(), 0.0);
      std::fill(leftCount.begin(), leftCount.end(), 0);
      for (int i = begin; i < end; ++i) {
        const int row = idx[static_cast<size_t>(i)];
        const float v = data.features.at<float>(row, f);
        const int l = data.labels[static_cast<size_t>(row)];
        const double w = classWeight[static_cast<size_t>(l)];
        for (size_t t = 0; t < thresholds.size(); ++t)
          if (v < thresholds[t]) {
            left[t * static_cast<size_t>(C) + static_cast<size_t>(l)] += w;
            leftTotal[t] += w;
            ++leftCount[t];
          }
      }
      for (size_t t = 0; t < thresholds.size(); ++t) {
        if (leftCount[t] < s.minSamplesLeaf || n - leftCount[t] < s.minSamplesLeaf) continue;
        std::vector<double> l(left.begin() + static_cast<std::ptrdiff_t>(t * static_cast<size_t>(C)),
                              left.begin() + static_cast<std::ptrdiff_t>((t + 1) * static_cast<size_t>(C)));
        std::vector<double> r(static_cast<size_t>(C));
        for (int c = 0; c < C; ++c) r[static_cast<size_t>(c)] = hist[static_cast<size_t>(c)] - l[static_cast<size_t>(c)];
        const double wl = leftTotal[t], wr = total - wl;
        const double gain = parentEntropy - (wl / total) * entropy(l, wl) - (wr / total) * entropy(r, wr);
        if (gain > bestGain) {
          bestGain = gain;
          bestFeature = f;
          bestThreshold = thresholds[t];
        }
      }
    }
    if (bestFeature < 0) return makeLeaf(hist, total);

    const auto mid = std::partition(idx.begin() + begin, idx.begin() + end, [&](int row) {
      return data.features.at<float>(row, bestFeature) < bestThreshold;
    });
    const int split = static_cast<int>(mid - idx.begin());
    const int self = static_cast<int>(tree.nodes.size());
    tree.nodes.push_back(Node{bestFeature, bestThreshold, -1, -1, -1});
    const int l = grow(begin, split, depth + 1);
    const int r = grow(split, end, depth + 1);
    tree.nodes[static_cast<size_t>(self)].left = l;
    tree.nodes[static_cast<size_t>(self)].right = r;
    return self;
  }
};

}  // namespace

void ForestSettings::validate() const {
  if (trees < 1 || trees > 1000) throw InvalidArgumentError("trees must be 1..1000, not " + std::to_string(trees));
  if (maxDepth < 1 || maxDepth > 64) throw InvalidArgumentError("maximum depth must be 1..64, not " + std::to_string(maxDepth));
  if (!(sampleFraction > 0) || sampleFraction > 1)
    throw InvalidArgumentError("the sample fraction must be in (0, 1], not " + std::to_string(sampleFraction));
  if (candidateFeatures < 1) throw InvalidArgumentError("at least one candidate feature per node is needed");
  if (thresholds < 1) throw InvalidArgumentError("at least one threshold per candidate is needed");
  if (minSamplesLeaf < 1) throw InvalidArgumentError("minimum samples per leaf must be at least 1");
}

void TabularData::validate() const {
  if (features.empty() || features.type() != CV_32FC1)
    throw InvalidArgumentError("training features must be a non-empty CV_32FC1 matrix (one row per example)");
  if (static_cast<int>(labels.size()) != features.rows)
    throw InvalidArgumentError(std::to_string(labels.size()) + " labels for " + std::to_string(features.rows) + " examples");
  if (classes < 2) throw InvalidArgumentError("training needs at least two classes");
  std::vector<int> count(static_cast<size_t>(classes), 0);
  for (int l : labels) {
    if (l < 0 || l >= classes) throw InvalidArgumentError("label " + std::to_string(l) + " is outside 0.." + std::to_string(classes - 1));
    ++count[static_cast<size_t>(l)];
  }
  for (int c = 0; c < classes; ++c)
    if (count[static_cast<size_t>(c)] == 0) throw InvalidArgumentError("class " + std::to_string(c) + " has no examples");
}

RandomForest RandomForest::train(const TabularData& data, const ForestSettings& s, const JobControl& job) {
  s.validate();
  data.validate();
  std::vector<double> weight(static_cast<size_t>(data.classes), 1.0);
  if (s.balanceClasses) {
    std::vector<double> count(static_cast<size_t>(data.classes), 0.0);
    for (int l : data.labels) ++count[static_cast<size_t>(l)];
    for (size_t c = 0; c < weight.size(); ++c) weight[c] = static_cast<double>(data.labels.size()) / (data.classes * count[c]);
  }
  RandomForest forest;
  forest.classes_ = data.classes;
  forest.features_ = data.features.cols;
  forest.trees_.resize(static_cast<size_t>(s.trees));
  std::atomic<long> done{0};
  tbb::parallel_for(0, s.trees, [&](int t) {
    // One generator per tree, seeded from (seed, tree): the forest does not depend on which
    // thread grew which tree, so training is reproducible bit for bit.
    std::seed_seq seq{static_cast<std::uint32_t>(s.seed), static_cast<std::uint32_t>(s.seed >> 32), static_cast<std::uint32_t>(t)};
    Builder b{data, s, weight, job, std::mt19937_64(seq), {}, {}};
    const int n = data.features.rows;
    std::vector<int> all(static_cast<size_t>(n));
    std::iota(all.begin(), all.end(), 0);
    const int take = std::max(1, static_cast<int>(std::lround(s.sampleFraction * n)));
    for (int k = 0; k < take; ++k)
      std::swap(all[static_cast<size_t>(k)], all[static_cast<size_t>(k + std::uniform_int_distribution<int>(0, n - 1 - k)(b.rng))]);
    b.idx.assign(all.begin(), all.begin() + take);
    b.grow(0, take, 0);
    forest.trees_[static_cast<size_t>(t)] = std::move(b.tree);
    const long finished = ++done;
    job.report(finished, s.trees, "trained tree " + std::to_string(finished) + " of " + std::to_string(s.trees));
  });
  return forest;
}

cv::Mat RandomForest::predict(const cv::Mat& features) const {
  if (features.type() != CV_32FC1 || features.cols != features_)
    throw InvalidArgumentError("prediction needs a CV_32FC1 matrix with " + std::to_string(features_) + " columns");
  cv::Mat post = cv::Mat::zeros(features.rows, classes_, CV_32FC1);
  const float scale = 1.0f / static_cast<float>(trees_.size());
  tbb::parallel_for(tbb::blocked_range<int>(0, features.rows, 256), [&](const tbb::blocked_range<int>& r) {
    for (int i = r.begin(); i != r.end(); ++i) {
      const float* row = features.ptr<float>(i);
      float* out = post.ptr<float>(i);
      for (const Tree& t : trees_) {
        int n = 0;
        while (t.nodes[static_cast<size_t>(n)].feature >= 0) {
          const Node& node = t.nodes[static_cast<size_t>(n)];
          n = row[node.feature] < node.threshold ? node.left : node.right;
        }
        const auto& leaf = t.leaves[static_cast<size_t>(t.nodes[static_cast<size_t>(n)].leaf)];
        for (int c = 0; c < classes_; ++c) out[c] += scale * leaf[static_cast<size_t>(c)];
      }
    }
  });
  return post;
}

std::vector<int> RandomForest::classify(const cv::Mat& features) const {
  const cv::Mat post = predict(features);
  std::vector<int> out(static_cast<size_t>(post.rows));
  for (int i = 0; i < post.rows; ++i) {
    const float* p = post.ptr<float>(i);
    out[static_cast<size_t>(i)] = static_cast<int>(std::max_element(p, p + post.cols) - p);
  }
  return out;
}

std::vector<int> RandomForest::compactFeatures() {
  std::vector<int> newIndex(static_cast<size_t>(features_), -1), original;
  for (Tree& t : trees_)
    for (Node& n : t.nodes) {
      if (n.feature < 0) continue;
      int& k = newIndex[static_cast<size_t>(n.feature)];
      if (k < 0) {
        k = static_cast<int>(original.size());
        original.push_back(n.feature);
      }
      n.feature = k;
    }
  features_ = static_cast<int>(original.size());
  return original;
}

RandomForest RandomForest::fromTrees(int classes, int features, std::vector<Tree> trees) {
  if (classes < 2) throw InvalidArgumentError("a forest needs at least two classes");
  if (trees.empty()) throw InvalidArgumentError("a forest needs at least one tree");
  for (size_t ti = 0; ti < trees.size(); ++ti) {
    const Tree& t = trees[ti];
    const std::string where = "tree " + std::to_string(ti) + ": ";
    if (t.nodes.empty()) throw InvalidArgumentError(where + "no nodes");
    const int n = static_cast<int>(t.nodes.size());
    for (int i = 0; i < n; ++i) {
      const Node& node = t.nodes[static_cast<size_t>(i)];
      if (node.feature < 0) {
        if (node.leaf < 0 || node.leaf >= static_cast<int>(t.leaves.size()))
          throw InvalidArgumentError(where + "node " + std::to_string(i) + " refers to a missing leaf");
      } else {
        if (node.feature >= features) throw InvalidArgumentError(where + "node " + std::to_string(i) + " reads a missing feature");
        // Children come after their parent in storage order, which also rules out cycles.
        if (node.left <= i || node.right <= i || node.left >= n || node.right >= n)
          throw InvalidArgumentError(where + "node " + std::to_string(i) + " has invalid children");
      }
    }
    for (const auto& leaf : t.leaves)
      if (static_cast<int>(leaf.size()) != classes) throw InvalidArgumentError(where + "a leaf has the wrong number of classes");
  }
  RandomForest f;
  f.classes_ = classes;
  f.features_ = features;
  f.trees_ = std::move(trees);
  return f;
}

double accuracy(const std::vector<int>& predicted, const std::vector<int>& labels) {
  if (predicted.size() != labels.size() || labels.empty()) throw InvalidArgumentError("accuracy: sizes differ or are zero");
  size_t right = 0;
  for (size_t i = 0; i < labels.size(); ++i) right += predicted[i] == labels[i];
  return static_cast<double>(right) / static_cast<double>(labels.size());
}

}  // namespace tof::forest
