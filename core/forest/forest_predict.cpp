// The trained forest (core/forest/forest.h): its flat layout for prediction, batched prediction
// (interleaved traversals with prefetching), compacting its node functions, and the checks of a
// forest assembled from trees made elsewhere (a model file, the MPI trainer). Training is in
// forest.cpp.
#include "core/forest/forest.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <emmintrin.h>

#include <algorithm>
#include <cstring>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/error/errors.h"

namespace tof::forest {

void RandomForest::flatten() {
  flat_ = Flat{};
  flat_.leafStride = (classes_ + 3) / 4 * 4;
  const float scale = 1.0f / static_cast<float>(trees_.size());
  for (const Tree& t : trees_) {
    // Breadth first, children placed as a pair when their parent is placed.
    const int base = static_cast<int>(flat_.nodes.size());
    flat_.treeStart.push_back(base);
    flat_.treeDepth.push_back(t.depth);
    std::vector<int> order = {0}, place(t.nodes.size(), -1);
    place[0] = base;
    for (size_t q = 0; q < order.size(); ++q) {
      const Node& n = t.nodes[static_cast<size_t>(order[q])];
      if (n.feature < 0) continue;
      for (int child : {n.left, n.right}) {
        place[static_cast<size_t>(child)] = base + static_cast<int>(order.size());
        order.push_back(child);
      }
    }
    flat_.nodes.resize(static_cast<size_t>(base) + order.size());
    flat_.leafOffset.resize(flat_.nodes.size(), -1);
    for (int i : order) {
      const Node& n = t.nodes[static_cast<size_t>(i)];
      const int self = place[static_cast<size_t>(i)];
      FlatNode& f = flat_.nodes[static_cast<size_t>(self)];
      if (n.feature < 0) {
        f = FlatNode{0, NAN, self - 1};  // nothing is below NaN: always "right", i.e. itself
        flat_.leafOffset[static_cast<size_t>(self)] = static_cast<int>(flat_.leafValues.size());
        for (float v : t.leaves[static_cast<size_t>(n.leaf)]) flat_.leafValues.push_back(scale * v);
        flat_.leafValues.resize(flat_.leafValues.size() + static_cast<size_t>(flat_.leafStride - classes_), 0.0f);
      } else {
        f = FlatNode{n.feature, n.threshold, place[static_cast<size_t>(n.left)]};
      }
    }
    if (t.depth > kCompleteDepth) {
      flat_.slotStart.push_back(-1);
      flat_.leafOfStart.push_back(-1);
      continue;
    }
    const int first = static_cast<int>(flat_.slots.size()), lastLevel = (1 << t.depth) - 1;
    flat_.slotStart.push_back(first);
    flat_.leafOfStart.push_back(static_cast<int>(flat_.leafOfSlot.size()));
    flat_.slots.resize(flat_.slots.size() + static_cast<size_t>(2 * lastLevel + 1), Flat::Slot{NAN, 0});
    flat_.leafOfSlot.resize(flat_.leafOfSlot.size() + static_cast<size_t>(lastLevel + 1), -1);
    std::vector<std::pair<int, int>> pending = {{0, 0}};  // (node, slot)
    while (!pending.empty()) {
      const auto [i, slot] = pending.back();
      pending.pop_back();
      const Node& n = t.nodes[static_cast<size_t>(i)];
      if (slot >= lastLevel) {
        flat_.leafOfSlot[static_cast<size_t>(flat_.leafOfStart.back() + slot - lastLevel)] =
            flat_.leafOffset[static_cast<size_t>(place[static_cast<size_t>(i)])];
      } else if (n.feature < 0) {
        pending.push_back({i, 2 * slot + 2});  // the NaN slot sends every row right
      } else {
        flat_.slots[static_cast<size_t>(first + slot)] = Flat::Slot{n.threshold, n.feature};
        pending.push_back({n.left, 2 * slot + 1});
        pending.push_back({n.right, 2 * slot + 2});
      }
    }
  }
}

template <class Sink>
void RandomForest::predictBatches(const cv::Mat& features, Sink&& sink) const {
  if (features.type() != CV_32FC1 || features.cols != features_)
    throw InvalidArgumentError("prediction needs a CV_32FC1 matrix with " + std::to_string(features_) + " columns");
  const Flat& f = flat_;
  constexpr int kBatch = 64;  // independent traversals interleaved: their memory reads overlap
  tbb::parallel_for(tbb::blocked_range<int>(0, features.rows, 1024), [&](const tbb::blocked_range<int>& r) {
    int node[kBatch], leaf[kBatch];
    const size_t rowStep = features.step[0];
    const int stride = f.leafStride;
    std::vector<float> post(static_cast<size_t>(kBatch * stride));
    for (int b0 = r.begin(); b0 < r.end(); b0 += kBatch) {
      const int nb = std::min(kBatch, r.end() - b0);
      const char* rows = features.ptr<char>(b0);
      // Rows are read at scattered columns; fetching the next batch's rows whole while this one
      // is traversed hides the memory latency that otherwise dominates.
      // A share of them before each tree, so that the requests do not all queue up at once.
      const int next = b0 + kBatch, nextEnd = std::min(features.rows, next + kBatch);
      const size_t T = f.treeStart.size();
      std::fill(post.begin(), post.begin() + nb * stride, 0.0f);
      for (size_t t = 0; t < T; ++t) {
        for (int i = next + static_cast<int>(t); i < nextEnd; i += static_cast<int>(T)) {
          const char* p = reinterpret_cast<const char*>(features.ptr<float>(i));
          for (size_t off = 0; off < features.step[0]; off += 64) __builtin_prefetch(p + off);
        }
        // Right where !(value < threshold), NaN on either side included: the compare's mask (all
        // ones, -1 as an integer) is subtracted from the left child's index. The loops unrolled,
        // the row found by its stride, not a table: fewer instructions a step, 15-25 % faster than
        // the plain loop (measured in one process, alternating); the complete layout about 5 % more.
        if (f.slotStart[t] >= 0) {
          const Flat::Slot* slots = &f.slots[static_cast<size_t>(f.slotStart[t])];
          asm("" : "+r"(slots));  // GCC otherwise adds the tree's start to every slot index again
          std::fill_n(node, nb, 0);
          for (int d = 0; d < f.treeDepth[t]; ++d) {
            const char* row = rows;
#pragma GCC unroll 4
            for (int k = 0; k < nb; ++k, row += rowStep) {
              const Flat::Slot& n = slots[node[k]];
              const float value = reinterpret_cast<const float*>(row)[n.feature];
              const __m128 right = _mm_cmpnlt_ss(_mm_set_ss(value), _mm_set_ss(n.threshold));
              node[k] = 2 * node[k] + 1 - _mm_cvtsi128_si32(_mm_castps_si128(right));
            }
          }
          const int* leafOf = &f.leafOfSlot[static_cast<size_t>(f.leafOfStart[t])];
          const int lastLevel = (1 << f.treeDepth[t]) - 1;
          for (int k = 0; k < nb; ++k) leaf[k] = leafOf[node[k] - lastLevel];
        } else {
          std::fill_n(node, nb, f.treeStart[t]);
          for (int d = 0; d < f.treeDepth[t]; ++d) {
            const char* row = rows;
#pragma GCC unroll 4
            for (int k = 0; k < nb; ++k, row += rowStep) {
              const FlatNode& n = f.nodes[static_cast<size_t>(node[k])];
              const float value = reinterpret_cast<const float*>(row)[n.feature];
              const __m128 right = _mm_cmpnlt_ss(_mm_set_ss(value), _mm_set_ss(n.threshold));
              node[k] = n.children - _mm_cvtsi128_si32(_mm_castps_si128(right));
            }
          }
          for (int k = 0; k < nb; ++k) leaf[k] = f.leafOffset[static_cast<size_t>(node[k])];
        }
        // Four classes an addition (the same sums class by class; padding adds zeros).
        for (int k = 0; k < nb; ++k) {
          const float* values = &f.leafValues[static_cast<size_t>(leaf[k])];
          float* out = post.data() + static_cast<size_t>(k * stride);
          for (int c = 0; c < stride; c += 4) _mm_storeu_ps(out + c, _mm_add_ps(_mm_loadu_ps(out + c), _mm_loadu_ps(values + c)));
        }
      }
      sink(b0, nb, post.data(), stride);
    }
  });
}

cv::Mat RandomForest::predict(const cv::Mat& features) const {
  cv::Mat post(features.rows, classes_, CV_32FC1);
  predictBatches(features, [&](int first, int rows, const float* p, int stride) {
    for (int k = 0; k < rows; ++k) std::copy_n(p + static_cast<size_t>(k * stride), classes_, post.ptr<float>(first + k));
  });
  return post;
}

std::vector<int> RandomForest::classify(const cv::Mat& features) const {
  std::vector<int> out(static_cast<size_t>(features.rows));
  predictBatches(features, [&](int first, int rows, const float* p, int stride) {
    for (int k = 0; k < rows; ++k) {
      const float* row = p + static_cast<size_t>(k * stride);
      out[static_cast<size_t>(first + k)] = static_cast<int>(std::max_element(row, row + classes_) - row);
    }
  });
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
  flatten();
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
    // The depth batched prediction walks is measured, not taken from the stored value.
    std::vector<int> depth(static_cast<size_t>(n), 0);
    int deepest = 0;
    for (int i = 0; i < n; ++i) {
      const Node& node = t.nodes[static_cast<size_t>(i)];
      deepest = std::max(deepest, depth[static_cast<size_t>(i)]);
      if (node.feature < 0) continue;
      for (int child : {node.left, node.right})
        depth[static_cast<size_t>(child)] = std::max(depth[static_cast<size_t>(child)], depth[static_cast<size_t>(i)] + 1);
    }
    trees[ti].depth = deepest;
  }
  RandomForest f;
  f.classes_ = classes;
  f.features_ = features;
  f.trees_ = std::move(trees);
  f.flatten();
  return f;
}

double accuracy(const std::vector<int>& predicted, const std::vector<int>& labels) {
  if (predicted.size() != labels.size() || labels.empty()) throw InvalidArgumentError("accuracy: sizes differ or are zero");
  size_t right = 0;
  for (size_t i = 0; i < labels.size(); ++i) right += predicted[i] == labels[i];
  return static_cast<double>(right) / static_cast<double>(labels.size());
}

}  // namespace tof::forest
