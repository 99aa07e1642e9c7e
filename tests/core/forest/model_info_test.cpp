// What a forest uses (core/forest/model_info): the tables of a hand-built forest, exactly; on a
// forest trained on synthetic frames, every table sums to the split nodes, leaves end within the
// maximum depth, the per-channel counts are those of a plain walk over the stored nodes, the
// tables survive the model file, and a pixel's decision path ends in the leaves predictFrame
// reads (the same posterior).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>

#include "core/error/errors.h"
#include "core/features/frame_features.h"
#include "core/forest/model_file.h"
#include "core/forest/model_info.h"
#include "core/forest/pixel_forest.h"
#include "core/synth/objects.h"
#include "tests/core/features/object_mix_frames.h"
#include "tests/support/test_support.h"

namespace tof {
namespace {

using features::FeatureKind;
using features::Function;

long sumOf(const std::vector<forest::UsageRow>& rows) {
  long n = 0;
  for (const auto& r : rows) {
    n += r.splits;
    EXPECT_EQ(std::accumulate(r.perDepth.begin(), r.perDepth.end(), 0L), r.splits) << r.key;
  }
  return n;
}

long splitsOf(const std::vector<forest::UsageRow>& rows, const std::string& key) {
  for (const auto& r : rows)
    if (r.key == key) return r.splits;
  return 0;
}

// Two trees over three functions:
//   tree 0: root texture L (value) -> left leaf (depth 1); right shape I1 (difference) -> two leaves (depth 2)
//   tree 1: root fpfh chi-squared -> two leaves (depth 1)
forest::PixelModel handBuiltModel() {
  forest::PixelModel m;
  m.spec = features::presetSpec("texture-depth-0.1");
  m.forestSettings.maxDepth = 4;
  m.classes.add(labels::ClassInfo{1, "background", {}});
  m.classes.add(labels::ClassInfo{2, "cup", {}});
  features::NodeFunction texL;
  texL.kind = FeatureKind::Texture, texL.channel = 0, texL.fn = Function::Value, texL.p[0] = 0.05f;
  features::NodeFunction shapeI1;
  shapeI1.kind = FeatureKind::Shape, shapeI1.channel = 1, shapeI1.fn = Function::Difference;
  shapeI1.p[2] = 0.03f, shapeI1.q[1] = -0.02f;
  features::NodeFunction chi;
  chi.kind = FeatureKind::Fpfh, chi.channel = 0, chi.fn = Function::ChiSquared, chi.q[0] = 0.04f;
  m.functions = {texL, shapeI1, chi};
  forest::Tree a;
  a.nodes = {{0, 50.f, 1, 2, -1}, {-1, 0, -1, -1, 0}, {1, 0.1f, 3, 4, -1}, {-1, 0, -1, -1, 1}, {-1, 0, -1, -1, 2}};
  a.leaves = {{1, 0}, {0.25f, 0.75f}, {0, 1}};
  a.depth = 2;
  forest::Tree b;
  b.nodes = {{2, 3.f, 1, 2, -1}, {-1, 0, -1, -1, 0}, {-1, 0, -1, -1, 1}};
  b.leaves = {{0.5f, 0.5f}, {0.1f, 0.9f}};
  b.depth = 1;
  m.forest = forest::RandomForest::fromTrees(2, 3, {a, b});
  return m;
}

TEST(ModelInfo, TablesOfAHandBuiltForest) {
  const forest::ModelInfo info = forest::modelInfo(handBuiltModel());
  EXPECT_EQ(info.trees, 2);
  EXPECT_EQ(info.splitNodes, 3);
  EXPECT_EQ(info.leaves, 5);
  EXPECT_EQ(info.deepestLeaf, 2);
  EXPECT_EQ(info.leafDepths, (std::vector<long>{0, 3, 2}));
  EXPECT_EQ(info.splitsPerDepth, (std::vector<long>{2, 1}));
  EXPECT_FALSE(info.hasGain);
  EXPECT_FALSE(info.hasLeafPixels);
  ASSERT_EQ(info.splits.size(), 3u);
  EXPECT_EQ(info.splits[1].tree, 0);
  EXPECT_EQ(info.splits[1].node, 2);
  EXPECT_EQ(info.splits[1].depth, 1);
  EXPECT_EQ(info.splits[1].kind, FeatureKind::Shape);
  EXPECT_DOUBLE_EQ(info.splits[1].radius, 0.07);
  EXPECT_FLOAT_EQ(info.splits[1].threshold, 0.1f);
  // The spec's groups in its order (texture 0.1 m, shape 0.07 m, fpfh 0.07 m), each used once.
  ASSERT_EQ(info.byGroup.size(), 3u);
  EXPECT_EQ(info.byGroup[0].key, "texture 0.1 m");
  EXPECT_EQ(info.byGroup[0].perDepth, (std::vector<long>{1, 0}));
  EXPECT_EQ(info.byGroup[1].key, "shape 0.07 m");
  EXPECT_EQ(info.byGroup[1].perDepth, (std::vector<long>{0, 1}));
  EXPECT_EQ(info.byGroup[2].key, "fpfh 0.07 m");
  ASSERT_EQ(info.byChannel.size(), 3u);
  EXPECT_EQ(info.byChannel[0].key, "texture L");
  EXPECT_EQ(info.byChannel[1].key, "shape I1");
  EXPECT_EQ(info.byChannel[2].key, "fpfh chi-squared");
  ASSERT_EQ(info.byFunction.size(), 3u);
  EXPECT_EQ(info.byFunction[0].key, "value");
  EXPECT_EQ(info.byFunction[1].key, "difference");
  EXPECT_EQ(info.byFunction[2].key, "chi-squared");
  EXPECT_EQ(splitsOf(info.byKind, "texture"), 1);
  EXPECT_EQ(splitsOf(info.byKind, "standard-texture"), 0);
}

TEST(ModelInfo, GainsAreWeightedByTheShareOfTheTreesPixels) {
  forest::PixelModel m = handBuiltModel();
  std::vector<forest::Tree> trees = m.forest.trees();
  // tree 0: 100 pixels at the root (gain 0.5), 40 go right (gain 0.25) and split 30 / 10.
  const int a[] = {100, 60, 40, 30, 10};
  const float ga[] = {0.5f, NAN, 0.25f, NAN, NAN};
  for (int i = 0; i < 5; ++i) trees[0].nodes[static_cast<size_t>(i)].samples = a[i], trees[0].nodes[static_cast<size_t>(i)].gain = ga[i];
  const int b[] = {50, 20, 30};
  for (int i = 0; i < 3; ++i) trees[1].nodes[static_cast<size_t>(i)].samples = b[i];
  trees[1].nodes[0].gain = 0.125f;
  m.forest = forest::RandomForest::fromTrees(2, 3, trees);
  const forest::ModelInfo info = forest::modelInfo(m);
  EXPECT_TRUE(info.hasGain);
  EXPECT_TRUE(info.hasLeafPixels);
  EXPECT_DOUBLE_EQ(info.splits[1].weightedGain, 0.25 * 40 / 100);
  // Mean per tree: (0.5 + 0.1 + 0.125) / 2.
  EXPECT_DOUBLE_EQ(info.totalGain, (0.5 + 0.1 + 0.125) / 2);
  EXPECT_DOUBLE_EQ(info.byGroup[0].gain, 0.5 / 2);
  EXPECT_DOUBLE_EQ(info.byGroup[1].gain, 0.1 / 2);
  EXPECT_EQ(info.byGroup[1].gainPerDepth, (std::vector<double>{0, 0.05}));
  EXPECT_EQ(info.gainPerDepth, (std::vector<double>{(0.5 + 0.125) / 2, 0.05}));
  EXPECT_EQ(info.leafPixels, (std::vector<long>{60, 30, 10, 20, 30}));
  // 60 and 30 (twice) in [32, 64) and [16, 32), 10 in [8, 16), 20 in [16, 32).
  EXPECT_EQ(info.leafPixelHistogram, (std::vector<long>{0, 0, 0, 1, 3, 1}));
  // One node without its gain: no gains at all, rather than a part.
  trees[1].nodes[0].gain = NAN;
  m.forest = forest::RandomForest::fromTrees(2, 3, trees);
  const forest::ModelInfo partial = forest::modelInfo(m);
  EXPECT_FALSE(partial.hasGain);
  EXPECT_DOUBLE_EQ(partial.totalGain, 0);
  EXPECT_DOUBLE_EQ(partial.byGroup[0].gain, 0);
  EXPECT_TRUE(partial.hasLeafPixels);
}

TEST(ModelInfo, RadiusIsTheSmallestGroupOfTheKindThatHoldsTheOffsets) {
  features::FeatureSpec spec;
  spec.groups = {{FeatureKind::Texture, 0.1, 1}, {FeatureKind::Texture, 0.025, 1}, {FeatureKind::StandardTexture, 8, 1}};
  features::NodeFunction f;
  f.kind = FeatureKind::Texture, f.fn = Function::Sum, f.p[0] = 0.01f, f.q[1] = 0.02f;
  EXPECT_DOUBLE_EQ(forest::functionRadius(spec, f), 0.025);
  f.q[1] = 0.05f;
  EXPECT_DOUBLE_EQ(forest::functionRadius(spec, f), 0.1);
  f.fn = Function::Value;  // q is not read
  EXPECT_DOUBLE_EQ(forest::functionRadius(spec, f), 0.025);
  f.kind = FeatureKind::StandardTexture, f.p[0] = -8, f.p[1] = 7;
  EXPECT_DOUBLE_EQ(forest::functionRadius(spec, f), 8);
  EXPECT_EQ(forest::groupName(FeatureKind::StandardTexture, 8), "standard-texture 8 px");
}

class ModelInfoTrained : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    spec_ = new features::FeatureSpec(features::presetSpec("texture-depth-0.1"));
    spec_->poolSize = 300;
    frames_ = new std::vector<features::FrameFeatures>(test::prepareObjectMix(*spec_, 2, 5));
    const std::vector<features::FrameFeatures> train(frames_->begin(), frames_->begin() + 2);
    forest::ForestSettings fs = test::quickForest();
    fs.maxDepth = 9;
    model_ = new forest::PixelModel(forest::trainPixelModel(train, test::objectMixTruth(2, 4), synth::tabletopClasses(), *spec_,
                                                            preprocess::PreprocessSettings{}, fs));
  }
  static void TearDownTestSuite() {
    delete model_, delete frames_, delete spec_;
    model_ = nullptr, frames_ = nullptr, spec_ = nullptr;
  }
  static features::FeatureSpec* spec_;
  static std::vector<features::FrameFeatures>* frames_;
  static forest::PixelModel* model_;
};
features::FeatureSpec* ModelInfoTrained::spec_ = nullptr;
std::vector<features::FrameFeatures>* ModelInfoTrained::frames_ = nullptr;
forest::PixelModel* ModelInfoTrained::model_ = nullptr;

TEST_F(ModelInfoTrained, TablesSumToTheSplitNodesAndLeavesEndWithinTheMaximumDepth) {
  const forest::PixelModel& m = *model_;
  const forest::ModelInfo info = forest::modelInfo(m);
  long inner = 0, leaves = 0;
  for (const forest::Tree& t : m.forest.trees())
    for (const forest::Node& n : t.nodes) (n.feature >= 0 ? inner : leaves)++;
  std::printf("%ld split nodes, %ld leaves, deepest leaf %d\n", info.splitNodes, info.leaves, info.deepestLeaf);
  ASSERT_GT(inner, 0);
  EXPECT_EQ(info.splitNodes, inner);
  EXPECT_EQ(info.leaves, leaves);
  EXPECT_EQ(static_cast<long>(info.splits.size()), inner);
  EXPECT_EQ(sumOf(info.byGroup), inner);
  EXPECT_EQ(sumOf(info.byKind), inner);
  EXPECT_EQ(sumOf(info.byChannel), inner);
  EXPECT_EQ(sumOf(info.byFunction), inner);
  EXPECT_EQ(std::accumulate(info.splitsPerDepth.begin(), info.splitsPerDepth.end(), 0L), inner);
  EXPECT_EQ(std::accumulate(info.leafDepths.begin(), info.leafDepths.end(), 0L), leaves);
  EXPECT_LE(info.deepestLeaf, m.forestSettings.maxDepth);
  EXPECT_EQ(static_cast<int>(info.leafDepths.size()), info.deepestLeaf + 1);
  EXPECT_GT(info.leafDepths.back(), 0);
  // A binary tree: one leaf more than split nodes, per tree.
  EXPECT_EQ(info.leaves, info.splitNodes + info.trees);
  for (const forest::SplitInfo& s : info.splits) EXPECT_LT(s.depth, m.forestSettings.maxDepth);
  // Texture, shape and FPFH are all chosen on these frames.
  EXPECT_GE(info.byKind.size(), 2u);
  // Training kept each node's pixels and gain: a split's pixels are its children's, a tree's
  // leaves hold its root's pixels, and every split gains something.
  EXPECT_TRUE(info.hasGain);
  EXPECT_TRUE(info.hasLeafPixels);
  long leafPixels = 0, rootPixels = 0;
  for (const forest::Tree& t : m.forest.trees()) {
    rootPixels += t.nodes[0].samples;
    for (const forest::Node& n : t.nodes)
      if (n.feature >= 0) {
        EXPECT_EQ(n.samples, t.nodes[static_cast<size_t>(n.left)].samples + t.nodes[static_cast<size_t>(n.right)].samples);
        EXPECT_GT(n.gain, 0);
      }
  }
  for (long p : info.leafPixels) leafPixels += p;
  EXPECT_EQ(leafPixels, rootPixels);
  EXPECT_EQ(std::accumulate(info.leafPixelHistogram.begin(), info.leafPixelHistogram.end(), 0L), info.leaves);
  double rows = 0, depths = 0;
  for (const auto& r : info.byChannel) rows += r.gain;
  for (double g : info.gainPerDepth) depths += g;
  EXPECT_NEAR(rows, info.totalGain, 1e-9);
  EXPECT_NEAR(depths, info.totalGain, 1e-9);
  // The root's entropy (class-weighted: log2 of the class count at most) bounds what a tree gains.
  EXPECT_GT(info.totalGain, 0.5);
  EXPECT_LE(info.totalGain, std::log2(static_cast<double>(m.classCount())) + 1e-6);
  std::printf("gain %.3f bits per tree\n", info.totalGain);
}

TEST_F(ModelInfoTrained, PerChannelCountsMatchAWalkOverTheStoredNodes) {
  const forest::PixelModel& m = *model_;
  std::map<std::string, long> channel, group, fn;
  for (const forest::Tree& t : m.forest.trees())
    for (const forest::Node& n : t.nodes) {
      if (n.feature < 0) continue;
      const features::NodeFunction& f = m.functions[static_cast<size_t>(n.feature)];
      ++channel[forest::channelName(f.kind, f.channel, f.fn)];
      ++group[forest::groupName(f.kind, forest::functionRadius(m.spec, f))];
      ++fn[features::functionName(f.fn)];
    }
  const forest::ModelInfo info = forest::modelInfo(m);
  auto asMap = [](const std::vector<forest::UsageRow>& rows) {
    std::map<std::string, long> out;
    for (const auto& r : rows) out[r.key] = r.splits;
    return out;
  };
  EXPECT_EQ(asMap(info.byChannel), channel);
  EXPECT_EQ(asMap(info.byGroup), group);
  EXPECT_EQ(asMap(info.byFunction), fn);
}

TEST_F(ModelInfoTrained, TheModelFileKeepsTheTables) {
  test::TempDir dir;
  const std::string path = dir.str("model_info.tofforest");
  forest::writePixelModel(*model_, path);
  const forest::ModelInfo a = forest::modelInfo(*model_), b = forest::modelInfo(forest::readPixelModel(path));
  EXPECT_EQ(a.splitNodes, b.splitNodes);
  EXPECT_EQ(a.leafDepths, b.leafDepths);
  EXPECT_TRUE(b.hasGain);
  EXPECT_EQ(a.totalGain, b.totalGain);
  EXPECT_EQ(a.leafPixels, b.leafPixels);
  ASSERT_EQ(a.byChannel.size(), b.byChannel.size());
  for (size_t i = 0; i < a.byChannel.size(); ++i) {
    EXPECT_EQ(a.byChannel[i].key, b.byChannel[i].key);
    EXPECT_EQ(a.byChannel[i].perDepth, b.byChannel[i].perDepth);
  }
}

TEST_F(ModelInfoTrained, AModelWithoutNodeStatisticsIsWrittenAndReadAsBefore) {
  // A model read from a file of before 2026-12-24 has no gains or node pixels: written again, its
  // trees have no such arrays (the same file as before), and it reads back without them.
  forest::PixelModel old = *model_;
  std::vector<forest::Tree> trees = old.forest.trees();
  for (forest::Tree& t : trees)
    for (forest::Node& n : t.nodes) n.gain = NAN, n.samples = -1;
  old.forest = forest::RandomForest::fromTrees(old.classCount(), old.forest.featureCount(), trees);
  test::TempDir dir;
  const std::string path = dir.str("old.tofforest");
  forest::writePixelModel(old, path);
  EXPECT_EQ(test::fileBytes(path).find("\"samples\""), std::string::npos);
  const forest::ModelInfo info = forest::modelInfo(forest::readPixelModel(path));
  EXPECT_FALSE(info.hasGain);
  EXPECT_FALSE(info.hasLeafPixels);
  EXPECT_TRUE(info.leafPixels.empty());
  EXPECT_EQ(info.splitNodes, forest::modelInfo(*model_).splitNodes);
  // A model trained now has them.
  const std::string now = dir.str("new.tofforest");
  forest::writePixelModel(*model_, now);
  EXPECT_NE(test::fileBytes(now).find("\"samples\""), std::string::npos);
}

TEST_F(ModelInfoTrained, ADecisionPathEndsInTheLeavesPredictionReads) {
  const forest::PixelModel& m = *model_;
  const features::FrameFeatures& frame = (*frames_)[2];  // held out
  const forest::PixelPrediction pred = forest::predictFrame(m, frame);
  const int C = m.classCount();
  int checked = 0, unclassified = 0;
  for (int y = 0; y < frame.height(); y += 7)
    for (int x = 0; x < frame.width(); x += 5) {
      const forest::DecisionPath path = forest::decisionPath(m, frame, x, y);
      EXPECT_EQ(path.x, x - x % m.spec.subsampling);
      EXPECT_EQ(path.y, y - y % m.spec.subsampling);
      if (!path.classified) {
        EXPECT_EQ(pred.label.at<std::uint16_t>(y, x), 0) << x << "," << y;
        ++unclassified;
        continue;
      }
      ASSERT_EQ(path.trees.size(), m.forest.trees().size());
      const float* expected = pred.posterior.ptr<float>(y) + C * x;
      for (int c = 0; c < C; ++c) ASSERT_EQ(path.posterior[static_cast<size_t>(c)], expected[c]) << x << "," << y << " class " << c;
      for (size_t t = 0; t < path.trees.size(); ++t) {
        const forest::TreePath& tp = path.trees[t];
        const forest::Tree& tree = m.forest.trees()[t];
        EXPECT_EQ(tp.leafDepth, static_cast<int>(tp.steps.size()));
        EXPECT_LE(tp.leafDepth, m.forestSettings.maxDepth);
        EXPECT_LT(tree.nodes[static_cast<size_t>(tp.leafNode)].feature, 0);
        for (size_t s = 0; s < tp.steps.size(); ++s) {
          const forest::PathStep& st = tp.steps[s];
          EXPECT_EQ(st.depth, static_cast<int>(s));
          const float v = features::evaluate(m.functions[static_cast<size_t>(st.function)], frame, path.x, path.y);
          EXPECT_TRUE(v == st.value || (std::isnan(v) && std::isnan(st.value)));
          EXPECT_EQ(st.left, st.value < st.threshold);
          const forest::Node& node = tree.nodes[static_cast<size_t>(st.node)];
          const int next = s + 1 < tp.steps.size() ? tp.steps[s + 1].node : tp.leafNode;
          EXPECT_EQ(next, st.left ? node.left : node.right);
          EXPECT_FALSE(st.description.empty());
        }
      }
      ++checked;
    }
  std::printf("%d pixels checked, %d without depth\n", checked, unclassified);
  EXPECT_GT(checked, 100);
  EXPECT_THROW(forest::decisionPath(m, frame, frame.width(), 0), InvalidArgumentError);
  EXPECT_THROW(forest::decisionPath(m, frame, 0, -1), InvalidArgumentError);
}

}  // namespace
}  // namespace tof
