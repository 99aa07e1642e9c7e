#include "core/forest/model_info.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>

#include "core/error/errors.h"
#include "core/features/frame_features.h"
#include "core/forest/pixel_forest.h"

namespace tof::forest {

using features::FeatureKind;
using features::Function;

std::string channelName(FeatureKind kind, int channel, Function fn) {
  const std::string k = features::kindName(kind);
  switch (kind) {
    case FeatureKind::Texture:
    case FeatureKind::StandardTexture: {
      static const char* lab[] = {"L", "a", "b"};
      return k + " " + (channel >= 0 && channel < 3 ? lab[channel] : "?");
    }
    case FeatureKind::Shape: {
      static const char* shape[] = {"curvature", "I1", "I2", "I3"};
      return k + " " + (channel >= 0 && channel < 4 ? shape[channel] : "?");
    }
    case FeatureKind::Fpfh:
      if (fn == Function::ChiSquared) return k + " chi-squared";
      return k + " f" + std::to_string(std::clamp(channel / 11, 0, 2) + 1);
  }
  return k;
}

double functionRadius(const features::FeatureSpec& spec, const features::NodeFunction& f) {
  // How far the function reaches: the larger offset (a StandardTexture patch per axis).
  auto reach = [&](const float o[3]) {
    if (f.kind == FeatureKind::StandardTexture) return std::max(std::abs(o[0]), std::abs(o[1]));
    return std::sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]);
  };
  const double r = std::max(reach(f.p), f.binary() ? reach(f.q) : 0.0f);
  double best = -1, largest = -1;
  for (const features::FeatureGroup& g : spec.groups) {
    if (g.kind != f.kind) continue;
    largest = std::max(largest, g.radius);
    if (r <= g.radius * (1 + 1e-5) + 1e-7 && (best < 0 || g.radius < best)) best = g.radius;
  }
  if (best >= 0) return best;
  if (largest >= 0) return largest;
  if (f.kind == FeatureKind::Fpfh) return spec.fpfhRadius;
  return spec.surface.radius;
}

std::string groupName(FeatureKind kind, double radius) {
  char text[64];
  if (kind == FeatureKind::StandardTexture)
    std::snprintf(text, sizeof text, "%s %g px", features::kindName(kind), radius);
  else
    std::snprintf(text, sizeof text, "%s %g m", features::kindName(kind), radius);
  return text;
}

namespace {

// Rows in a fixed order: first appearance in `order`, then counted.
class Table {
 public:
  void declare(const std::string& key) {
    if (!index_.count(key)) index_[key] = rows_.size(), rows_.push_back(UsageRow{key, 0, {}, 0, {}});
  }
  void add(const std::string& key, int depth, double gain) {
    declare(key);
    UsageRow& r = rows_[index_[key]];
    ++r.splits;
    if (static_cast<int>(r.perDepth.size()) <= depth) r.perDepth.resize(static_cast<size_t>(depth) + 1, 0);
    if (static_cast<int>(r.gainPerDepth.size()) <= depth) r.gainPerDepth.resize(static_cast<size_t>(depth) + 1, 0);
    ++r.perDepth[static_cast<size_t>(depth)];
    if (std::isfinite(gain)) r.gain += gain, r.gainPerDepth[static_cast<size_t>(depth)] += gain;
  }
  std::vector<UsageRow> rows(size_t depths, double trees) && {
    std::vector<UsageRow> out;
    for (UsageRow& r : rows_)
      if (r.splits > 0) {
        r.perDepth.resize(depths, 0), r.gainPerDepth.resize(depths, 0);
        r.gain /= trees;
        for (double& g : r.gainPerDepth) g /= trees;
        out.push_back(std::move(r));
      }
    return out;
  }

 private:
  std::vector<UsageRow> rows_;
  std::map<std::string, size_t> index_;
};

}  // namespace

ModelInfo modelInfo(const PixelModel& model) {
  ModelInfo info;
  const auto& trees = model.forest.trees();
  info.trees = static_cast<int>(trees.size());
  info.maxDepthSetting = model.forestSettings.maxDepth;
  Table group, kind, channel, function;
  for (const features::FeatureGroup& g : model.spec.groups) group.declare(groupName(g.kind, g.radius));
  for (FeatureKind k : {FeatureKind::Texture, FeatureKind::StandardTexture, FeatureKind::Shape, FeatureKind::Fpfh}) {
    kind.declare(features::kindName(k));
    for (int c = 0; c < features::channelCount(k); ++c) channel.declare(channelName(k, c, Function::Value));
    if (k == FeatureKind::Fpfh) channel.declare(channelName(k, 0, Function::ChiSquared));
  }
  for (int f = 0; f <= static_cast<int>(Function::ChiSquared); ++f) function.declare(features::functionName(static_cast<Function>(f)));

  info.hasGain = info.hasLeafPixels = !trees.empty();
  for (size_t t = 0; t < trees.size(); ++t) {
    const Tree& tree = trees[t];
    if (tree.nodes.empty()) continue;
    const int rootSamples = tree.nodes[0].samples;
    // Depth first from the root (fromTrees refused cycles and bad indices).
    std::vector<std::pair<int, int>> stack{{0, 0}};
    while (!stack.empty()) {
      const auto [n, depth] = stack.back();
      stack.pop_back();
      const Node& node = tree.nodes[static_cast<size_t>(n)];
      if (node.feature < 0) {
        ++info.leaves;
        if (node.samples < 0) info.hasLeafPixels = false;
        info.leafPixels.push_back(node.samples);
        if (static_cast<int>(info.leafDepths.size()) <= depth) info.leafDepths.resize(static_cast<size_t>(depth) + 1, 0);
        ++info.leafDepths[static_cast<size_t>(depth)];
        info.deepestLeaf = std::max(info.deepestLeaf, depth);
        continue;
      }
      const features::NodeFunction& f = model.functions.at(static_cast<size_t>(node.feature));
      SplitInfo s;
      s.tree = static_cast<int>(t), s.node = n, s.depth = depth, s.function = node.feature;
      s.kind = f.kind, s.radius = functionRadius(model.spec, f), s.channel = f.channel, s.fn = f.fn;
      s.threshold = node.threshold;
      s.gain = node.gain, s.samples = node.samples;
      if (std::isfinite(node.gain) && node.samples >= 0 && rootSamples > 0)
        s.weightedGain = static_cast<double>(node.gain) * node.samples / rootSamples;
      else
        info.hasGain = false;
      if (node.samples < 0) info.hasLeafPixels = false;
      info.splits.push_back(s);
      if (static_cast<int>(info.gainPerDepth.size()) <= depth) info.gainPerDepth.resize(static_cast<size_t>(depth) + 1, 0);
      if (std::isfinite(s.weightedGain)) info.gainPerDepth[static_cast<size_t>(depth)] += s.weightedGain, info.totalGain += s.weightedGain;
      ++info.splitNodes;
      if (static_cast<int>(info.splitsPerDepth.size()) <= depth) info.splitsPerDepth.resize(static_cast<size_t>(depth) + 1, 0);
      ++info.splitsPerDepth[static_cast<size_t>(depth)];
      group.add(groupName(f.kind, s.radius), depth, s.weightedGain);
      kind.add(features::kindName(f.kind), depth, s.weightedGain);
      channel.add(channelName(f.kind, f.channel, f.fn), depth, s.weightedGain);
      function.add(features::functionName(f.fn), depth, s.weightedGain);
      stack.push_back({node.right, depth + 1});
      stack.push_back({node.left, depth + 1});
    }
  }
  std::sort(info.splits.begin(), info.splits.end(),
            [](const SplitInfo& a, const SplitInfo& b) { return a.tree != b.tree ? a.tree < b.tree : a.node < b.node; });
  info.leafDepths.resize(static_cast<size_t>(info.deepestLeaf) + 1, 0);
  info.splitsPerDepth.resize(static_cast<size_t>(info.deepestLeaf), 0);
  const size_t depths = info.splitsPerDepth.size();
  const double perTree = std::max(1, info.trees);
  info.gainPerDepth.resize(depths, 0);
  for (double& g : info.gainPerDepth) g /= perTree;
  info.totalGain /= perTree;
  info.byGroup = std::move(group).rows(depths, perTree);
  info.byKind = std::move(kind).rows(depths, perTree);
  info.byChannel = std::move(channel).rows(depths, perTree);
  info.byFunction = std::move(function).rows(depths, perTree);
  if (!info.hasGain) {  // a partly known gain would mislead: none then
    info.totalGain = 0;
    std::fill(info.gainPerDepth.begin(), info.gainPerDepth.end(), 0.0);
    for (auto* rows : {&info.byGroup, &info.byKind, &info.byChannel, &info.byFunction})
      for (UsageRow& r : *rows) r.gain = 0, std::fill(r.gainPerDepth.begin(), r.gainPerDepth.end(), 0.0);
  }
  if (info.hasLeafPixels) {
    for (long p : info.leafPixels) {
      size_t k = 0;
      while ((2L << k) <= p) ++k;
      if (info.leafPixelHistogram.size() <= k) info.leafPixelHistogram.resize(k + 1, 0);
      ++info.leafPixelHistogram[k];
    }
  } else {
    info.leafPixels.clear();
  }
  return info;
}

DecisionPath decisionPath(const PixelModel& model, const features::FrameFeatures& frame, int x, int y) {
  const int W = frame.width(), H = frame.height(), step = std::max(1, model.spec.subsampling);
  if (x < 0 || y < 0 || x >= W || y >= H)
    throw InvalidArgumentError("pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") is outside the " +
                               std::to_string(W) + "x" + std::to_string(H) + " frame");
  if (static_cast<int>(model.functions.size()) != model.forest.featureCount())
    throw InvalidArgumentError("the model's node functions do not match its forest");
  DecisionPath out;
  out.x = x - x % step, out.y = y - y % step;
  // As predictFrame: the cell's grid pixel speaks for it, and a pixel without depth is not classified.
  if (!std::isfinite(frame.points.at<cv::Vec3f>(out.y, out.x)[2]) || !std::isfinite(frame.points.at<cv::Vec3f>(y, x)[2]))
    return out;
  out.classified = true;
  const int C = model.classCount();
  out.posterior.assign(static_cast<size_t>(C), 0.0f);
  std::vector<float> value(model.functions.size(), 0.0f);
  std::vector<char> known(model.functions.size(), 0);
  auto valueOf = [&](int k) {
    const auto i = static_cast<size_t>(k);
    if (!known[i]) known[i] = 1, value[i] = features::evaluate(model.functions[i], frame, out.x, out.y);
    return value[i];
  };
  const auto& trees = model.forest.trees();
  const float scale = 1.0f / static_cast<float>(trees.size());
  for (const Tree& t : trees) {
    TreePath path;
    int n = 0, depth = 0;
    while (t.nodes[static_cast<size_t>(n)].feature >= 0) {
      const Node& node = t.nodes[static_cast<size_t>(n)];
      PathStep s;
      s.depth = depth, s.node = n, s.function = node.feature;
      s.description = features::describe(model.functions[static_cast<size_t>(node.feature)]);
      s.value = valueOf(node.feature), s.threshold = node.threshold;
      s.left = s.value < node.threshold;  // NaN goes right, as in RandomForest::accumulatePosterior
      path.steps.push_back(std::move(s));
      n = path.steps.back().left ? node.left : node.right;
      ++depth;
    }
    path.leafNode = n, path.leafDepth = depth;
    path.leaf = t.leaves[static_cast<size_t>(t.nodes[static_cast<size_t>(n)].leaf)];
    for (int c = 0; c < C; ++c) out.posterior[static_cast<size_t>(c)] += scale * path.leaf[static_cast<size_t>(c)];
    out.trees.push_back(std::move(path));
  }
  return out;
}

}  // namespace tof::forest
