// The forest engine in tabular mode: it learns what it should (against OpenCV's RTrees on the
// same data, same trees and depth, in the same run), is reproducible bit for bit whatever the
// thread count, balances rare classes, and refuses impossible settings before any work.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <opencv2/ml.hpp>
#include <random>

#include "core/error/errors.h"
#include "core/forest/forest.h"
#include "core/forest/model_file.h"
#include "core/serial/digest.h"
#include "tests/support/test_support.h"

namespace tof::forest {
namespace {

/// Three interleaved spiral arms in the first two columns plus `noise` uninformative columns.
TabularData spirals(int n, int noise, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> jitter(0, 0.08f);
  std::uniform_real_distribution<float> u(0, 1);
  TabularData d;
  d.classes = 3;
  d.features.create(n, 2 + noise, CV_32FC1);
  for (int i = 0; i < n; ++i) {
    const int c = i % 3;
    const float t = u(rng) * 3.0f;
    const float a = t * 2.0f + c * 2.094f;
    d.features.at<float>(i, 0) = t * std::cos(a) + jitter(rng);
    d.features.at<float>(i, 1) = t * std::sin(a) + jitter(rng);
    for (int k = 0; k < noise; ++k) d.features.at<float>(i, 2 + k) = u(rng);
    d.labels.push_back(c);
  }
  return d;
}

/// XXH3-64 of every tree's nodes and leaves, as stored: equal digests, equal forests.
std::uint64_t forestDigest(const RandomForest& f) {
  std::uint64_t h = 0;
  for (const Tree& t : f.trees()) {
    for (const Node& n : t.nodes) {
      const std::int32_t fields[4] = {n.feature, n.left, n.right, n.leaf};
      h = serial::xxh3(fields, sizeof fields, h);
      h = serial::xxh3(&n.threshold, sizeof n.threshold, h);
    }
    for (const auto& leaf : t.leaves) h = serial::xxh3(leaf.data(), leaf.size() * sizeof(float), h);
  }
  return h;
}

TEST(Forest, TrainingGivesTheSameForestsAsBeforeOnEitherScoringPath) {
  // A node fills its candidates' histograms example by example (each example's row read once)
  // or candidate by candidate (a column at a time), whichever reads fewer cache lines: with many
  // candidates mostly the first, with few the second, at sparse (deep) nodes the first. Both
  // must choose exactly the splits of the plain per-candidate loop they replaced: these
  // digests were computed with that loop (2026-12-13, before the change); training was already
  // bit-reproducible, so any difference here is a changed forest, not noise.
  TabularData d = spirals(3000, 38, 5);
  std::mt19937 rng(9);
  for (int i = 0; i < d.features.rows; ++i)  // missing values in a few columns
    if (rng() % 20 == 0) d.features.at<float>(i, static_cast<int>(rng() % 40)) = NAN;
  struct Case { int candidates, thresholds, minLeaf; Growth growth; std::uint64_t digest; };
  const Case cases[] = {
      {40, 5, 1, Growth::DepthFirst, 0x2f0077c87020e73eull},    // by example, the seed's 5 thresholds
      {12, 3, 3, Growth::BreadthFirst, 0x5922c60c3f508c20ull},  // both, 3 thresholds, larger leaves
      {6, 5, 1, Growth::DepthFirst, 0x56db4d72665e9e30ull},     // candidate by candidate near the root
      {2, 5, 1, Growth::DepthFirst, 0x6cce11b835f81940ull},     // candidate by candidate throughout
  };
  for (const Case& c : cases) {
    ForestSettings s;
    s.trees = 3;
    s.maxDepth = 9;
    s.candidateFeatures = c.candidates;
    s.thresholds = c.thresholds;
    s.minSamplesLeaf = c.minLeaf;
    s.growth = c.growth;
    s.seed = 17;
    const RandomForest f = RandomForest::train(d, s);
    EXPECT_EQ(forestDigest(f), c.digest) << c.candidates << " candidates, " << c.thresholds << " thresholds";
  }
}

TEST(Forest, LearnsSpiralsAtLeastAsWellAsOpenCVsRandomTrees) {
  const TabularData train = spirals(20000, 8, 1), test = spirals(5000, 8, 2);
  ForestSettings s;  // the seed's configuration: 5 trees, depth 10, 25 % per tree
  s.candidateFeatures = 10;
  s.thresholds = 10;
  const RandomForest f = RandomForest::train(train, s);
  const double ours = accuracy(f.classify(test.features), test.labels);

  auto rt = cv::ml::RTrees::create();
  rt->setMaxDepth(10);
  rt->setMinSampleCount(2);
  rt->setActiveVarCount(4);
  rt->setCalculateVarImportance(false);
  rt->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER, 5, 0));
  rt->train(cv::ml::TrainData::create(train.features, cv::ml::ROW_SAMPLE, cv::Mat(train.labels, true)));
  cv::Mat out;
  rt->predict(test.features, out);
  std::vector<int> theirs(static_cast<size_t>(out.rows));
  for (int i = 0; i < out.rows; ++i) theirs[static_cast<size_t>(i)] = static_cast<int>(std::lround(out.at<float>(i)));
  const double peer = accuracy(theirs, test.labels);
  std::printf("held-out accuracy on three spirals: ours %.3f, OpenCV RTrees %.3f (5 trees, depth 10)\n", ours, peer);
  EXPECT_GT(ours, 0.85);
  EXPECT_GE(ours, peer - 0.02);
  // Independent draws: the out-of-bag estimate from training agrees with the held-out figure
  // (each example is out of bag for 1 - 0.25 of the trees, so its OOB vote uses ~4 of 5 trees).
  std::printf("out-of-bag accuracy %.3f (class average %.3f) vs held-out %.3f\n", f.oobAccuracy(), f.oobClassAverage(), ours);
  EXPECT_NEAR(f.oobAccuracy(), ours, 0.03);
  EXPECT_NEAR(f.oobClassAverage(), ours, 0.03);
}

TEST(Forest, SameSeedSameForestWhateverTheThreadCount) {
  const TabularData d = spirals(6000, 4, 3);
  ForestSettings s;
  s.seed = 77;
  auto trainWith = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
    return RandomForest::train(d, s);
  };
  const RandomForest a = trainWith(1), b = trainWith(2);
  ASSERT_EQ(a.trees().size(), b.trees().size());
  for (size_t t = 0; t < a.trees().size(); ++t) {
    const auto &ta = a.trees()[t], &tb = b.trees()[t];
    ASSERT_EQ(ta.nodes.size(), tb.nodes.size()) << "tree " << t;
    for (size_t n = 0; n < ta.nodes.size(); ++n) {
      EXPECT_EQ(ta.nodes[n].feature, tb.nodes[n].feature);
      EXPECT_EQ(ta.nodes[n].threshold, tb.nodes[n].threshold);
    }
    EXPECT_EQ(ta.leaves, tb.leaves);
  }
  EXPECT_EQ(cv::norm(a.predict(d.features), b.predict(d.features), cv::NORM_INF), 0.0);
  ForestSettings other = s;
  other.seed = 78;
  EXPECT_GT(cv::norm(a.predict(d.features), RandomForest::train(d, other).predict(d.features), cv::NORM_L1), 0.0);
}

TEST(Forest, BatchPredictionIsTheTreeWalkOfEveryRow) {
  // The batch path (both flat layouts, interleaved rows) against the plain walk of each tree, on
  // a trained forest plus hand-made trees: a lone leaf, leaves at different depths, a chain 14
  // levels deep, with NaN values (never below a threshold: they go right).
  const TabularData d = spirals(3000, 4, 9);
  ForestSettings s;
  s.trees = 4;
  s.maxDepth = 9;
  s.seed = 5;
  const RandomForest trained = RandomForest::train(d, s);
  Tree lone;
  lone.nodes = {Node{}};
  lone.nodes[0].leaf = 0;
  lone.leaves = {{0.2f, 0.5f, 0.3f}};
  Tree uneven;  // root: col 0 < 0 -> leaf A, else (col 1 < 0.5 -> leaf B, else leaf C)
  uneven.nodes.resize(5);
  uneven.nodes[0] = Node{0, 0.0f, 1, 2, -1};
  uneven.nodes[1] = Node{-1, 0, -1, -1, 0};
  uneven.nodes[2] = Node{1, 0.5f, 3, 4, -1};
  uneven.nodes[3] = Node{-1, 0, -1, -1, 1};
  uneven.nodes[4] = Node{-1, 0, -1, -1, 2};
  uneven.leaves = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  uneven.depth = 2;
  // Deeper than the complete layout takes (12 levels): walked in the compact one. A chain: at
  // level d, column d % 4 below a threshold that rises with d ends in a leaf, else on to level
  // d + 1; the last node's right child is the last leaf.
  Tree deep;
  constexpr int kDeep = 14;
  for (int level = 0; level < kDeep; ++level) {
    const int self = static_cast<int>(deep.nodes.size());
    deep.nodes.push_back(Node{level % 4, -1.0f + 0.15f * static_cast<float>(level), self + 1, self + 2, -1});
    deep.nodes.push_back(Node{-1, 0, -1, -1, level});
    deep.leaves.push_back({0.1f * static_cast<float>(level % 3), 0.5f, 0.5f - 0.1f * static_cast<float>(level % 3)});
  }
  deep.nodes.push_back(Node{-1, 0, -1, -1, kDeep});
  deep.leaves.push_back({0.9f, 0.05f, 0.05f});
  std::vector<Tree> trees = trained.trees();
  trees.push_back(lone);
  trees.push_back(uneven);
  trees.push_back(deep);
  const RandomForest forest = RandomForest::fromTrees(3, d.features.cols, trees);
  cv::Mat x = d.features.clone();
  for (int i = 0; i < x.rows; i += 7) x.at<float>(i, i % 2) = NAN;
  const cv::Mat batch = forest.predict(x);
  const std::vector<int> classes = forest.classify(x);
  for (int i = 0; i < x.rows; ++i) {
    float walk[3] = {0, 0, 0};
    forest.accumulatePosterior([&](int k) { return x.at<float>(i, k); }, walk);
    for (int c = 0; c < 3; ++c) ASSERT_NEAR(batch.at<float>(i, c), walk[c], 1e-6f) << "row " << i << " class " << c;
    const float* row = batch.ptr<float>(i);
    ASSERT_EQ(classes[static_cast<size_t>(i)], static_cast<int>(std::max_element(row, row + 3) - row)) << "row " << i;
  }
}

TEST(Forest, ClassBalancingFindsTheRareClass) {
  // 97 % of the examples are class 0; class 1 lives in a small corner of the feature space.
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0, 1);
  TabularData d;
  d.classes = 2;
  d.features.create(20000, 2, CV_32FC1);
  for (int i = 0; i < d.features.rows; ++i) {
    const bool rare = i % 33 == 0;
    d.features.at<float>(i, 0) = rare ? 0.8f + 0.25f * u(rng) : u(rng);
    d.features.at<float>(i, 1) = rare ? 0.8f + 0.25f * u(rng) : u(rng);
    d.labels.push_back(rare ? 1 : 0);
  }
  auto rareRecall = [&](bool balance) {
    ForestSettings s;
    s.maxDepth = 3;
    s.balanceClasses = balance;
    const RandomForest f = RandomForest::train(d, s);
    const auto p = f.classify(d.features);
    int found = 0, total = 0;
    for (size_t i = 0; i < p.size(); ++i)
      if (d.labels[i] == 1) {
        ++total;
        found += p[i] == 1;
      }
    return static_cast<double>(found) / total;
  };
  const double with = rareRecall(true), without = rareRecall(false);
  std::printf("rare-class recall at depth 3: balanced %.3f, unbalanced %.3f\n", with, without);
  EXPECT_GT(with, 0.9);
  EXPECT_GT(with, without);
}

TEST(Forest, ImpossibleSettingsAndDataAreRefusedBeforeTraining) {
  const TabularData d = spirals(300, 0, 4);
  auto message = [&](ForestSettings s, TabularData data) {
    try {
      RandomForest::train(data, s);
    } catch (const InvalidArgumentError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  ForestSettings depth0;
  depth0.maxDepth = 0;
  EXPECT_NE(message(depth0, d).find("maximum depth"), std::string::npos);
  ForestSettings fraction;
  fraction.sampleFraction = 1.5;
  EXPECT_NE(message(fraction, d).find("sample fraction"), std::string::npos);
  TabularData missing = d;
  missing.classes = 4;  // class 3 has no examples
  EXPECT_NE(message(ForestSettings{}, missing).find("class 3 has no examples"), std::string::npos);
  TabularData short_ = d;
  short_.labels.pop_back();
  EXPECT_NE(message(ForestSettings{}, short_).find("labels for"), std::string::npos);
}

TEST(Forest, CancellingStopsTraining) {
  const TabularData d = spirals(20000, 8, 6);
  CancelToken cancel;
  cancel.cancel();
  JobControl job;
  job.cancel = &cancel;
  EXPECT_THROW(RandomForest::train(d, ForestSettings{}, job), CancelledError);
}

TEST(Forest, MissingValuesGoRightAndNeverBecomeThresholds) {
  // Column 0 is missing (NaN) for class 1 and a uniform value for class 0; column 1 is noise.
  // Per-pixel features are NaN where a query falls off the data, so this case is the common one.
  TabularData d;
  d.classes = 2;
  d.features.create(4000, 2, CV_32FC1);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0, 1);
  for (int i = 0; i < d.features.rows; ++i) {
    const int c = i % 2;
    d.features.at<float>(i, 0) = c == 1 ? NAN : u(rng);
    d.features.at<float>(i, 1) = u(rng);
    d.labels.push_back(c);
  }
  ForestSettings s;
  s.trees = 3;
  s.maxDepth = 4;
  s.candidateFeatures = 2;
  const RandomForest f = RandomForest::train(d, s);
  for (const Tree& t : f.trees())
    for (const Node& n : t.nodes)
      if (n.feature >= 0) {
        EXPECT_TRUE(std::isfinite(n.threshold));
      }
  // Thresholds come from class-0 values, so each split peels off the class-0 values below it;
  // the few above every drawn threshold stay with the NaNs (measured 0.981). If missing values
  // went either way, accuracy would fall towards 0.5.
  EXPECT_GT(accuracy(f.classify(d.features), d.labels), 0.95);
}

TEST(Forest, BreadthFirstGrowthLearnsAsWellAndStoresNodesLevelByLevel) {
  const TabularData train = spirals(6000, 4, 5), test = spirals(2000, 4, 6);
  ForestSettings s;
  s.trees = 4;
  s.maxDepth = 9;
  s.candidateFeatures = 6;
  const RandomForest depthFirst = RandomForest::train(train, s);
  s.growth = Growth::BreadthFirst;
  const RandomForest breadthFirst = RandomForest::train(train, s), again = RandomForest::train(train, s);
  const double a = accuracy(depthFirst.classify(test.features), test.labels);
  const double b = accuracy(breadthFirst.classify(test.features), test.labels);
  EXPECT_NEAR(a, b, 0.03) << "depth-first " << a << ", breadth-first " << b;
  EXPECT_EQ(cv::norm(breadthFirst.predict(test.features), again.predict(test.features), cv::NORM_INF), 0.0);
  // Level order: a node's depth never decreases along storage order.
  for (const Tree& t : breadthFirst.trees()) {
    std::vector<int> depth(t.nodes.size(), 0);
    int last = 0;
    for (size_t i = 0; i < t.nodes.size(); ++i) {
      EXPECT_GE(depth[i], last);
      last = depth[i];
      if (t.nodes[i].feature >= 0) depth[static_cast<size_t>(t.nodes[i].left)] = depth[static_cast<size_t>(t.nodes[i].right)] = depth[i] + 1;
    }
  }
}

ForestSettings histogramSettings(int bins = 64) {
  ForestSettings s;
  s.thresholdSearch = ThresholdSearch::Histogram;
  s.histogramBins = bins;
  return s;
}

TEST(ForestHistogram, FindsTheExactBestSplitWhereOneRandomThresholdDoesNot) {
  // One column 0..59, the top ten are class 1: the only perfect split lies between 49 and 50.
  // With fewer distinct values than bins every gap is an edge, so the histogram search must find
  // it; one random threshold (a drawn example's value) hits it only if it draws the value 50.
  TabularData d;
  d.classes = 2;
  d.features.create(60, 1, CV_32FC1);
  for (int i = 0; i < d.features.rows; ++i) {
    d.features.at<float>(i, 0) = static_cast<float>(i);
    d.labels.push_back(i >= 50 ? 1 : 0);
  }
  ForestSettings s = histogramSettings(64);
  s.trees = 1;
  s.maxDepth = 1;
  s.sampleFraction = 1.0;
  s.thresholds = 1;
  s.seed = 3;
  const auto separates = [&](const RandomForest& f) {
    const Node& root = f.trees()[0].nodes[0];
    if (root.feature != 0) return false;
    for (int i = 0; i < d.features.rows; ++i)
      if ((d.features.at<float>(i, 0) < root.threshold) != (d.labels[static_cast<size_t>(i)] == 0)) return false;
    return true;
  };
  const RandomForest h = RandomForest::train(d, s);
  ASSERT_TRUE(separates(h)) << "threshold " << h.trees()[0].nodes[0].threshold;
  EXPECT_EQ(h.trees()[0].nodes[0].threshold, 49.5f);  // half way between the values it separates
  EXPECT_EQ(accuracy(h.classify(d.features), d.labels), 1.0);
  s.thresholdSearch = ThresholdSearch::Random;
  const RandomForest r = RandomForest::train(d, s);
  EXPECT_FALSE(separates(r)) << "seed 3 drew the one separating value; choose another seed for this test";
}

TEST(ForestHistogram, SameSeedSameForestOnEitherReadingPathAndThreadCount) {
  // Many candidates: the nodes read rows (by example); few: columns (by candidate). Either way,
  // and on one thread or two, a seed gives the same forest bit for bit; the digests pin the
  // forests of this commit (a change of them is a changed search, not noise). The two reading
  // paths were also checked against each other by forcing each for every node: the same digests.
  TabularData d = spirals(3000, 38, 5);
  std::mt19937 rng(9);
  for (int i = 0; i < d.features.rows; ++i)
    if (rng() % 20 == 0) d.features.at<float>(i, static_cast<int>(rng() % 40)) = NAN;
  struct Case { int candidates, bins; std::uint64_t digest; };
  const Case cases[] = {{40, 64, 0xbe97ccb91eabdaf0ull}, {12, 32, 0xfa4197cdca6909feull}, {2, 256, 0xe2f2e40167b42883ull}};
  for (const Case& c : cases) {
    ForestSettings s = histogramSettings(c.bins);
    s.trees = 3;
    s.maxDepth = 9;
    s.candidateFeatures = c.candidates;
    s.seed = 17;
    auto trainWith = [&](int threads) {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
      return RandomForest::train(d, s);
    };
    const std::uint64_t one = forestDigest(trainWith(1)), two = forestDigest(trainWith(2));
    EXPECT_EQ(one, two) << c.candidates << " candidates";
    EXPECT_EQ(one, c.digest) << c.candidates << " candidates, " << c.bins << " bins";
    ForestSettings random = s;
    random.thresholdSearch = ThresholdSearch::Random;
    EXPECT_NE(forestDigest(RandomForest::train(d, random)), one);
  }
}

TEST(ForestHistogram, LearnsSpiralsAtLeastAsWellAsRandomThresholds) {
  const TabularData train = spirals(20000, 8, 1), test = spirals(5000, 8, 2);
  ForestSettings s;
  s.candidateFeatures = 10;
  s.thresholds = 10;
  const double random = accuracy(RandomForest::train(train, s).classify(test.features), test.labels);
  s.thresholdSearch = ThresholdSearch::Histogram;
  const RandomForest f = RandomForest::train(train, s);
  const double histogram = accuracy(f.classify(test.features), test.labels);
  std::printf("held-out accuracy on three spirals: histogram search %.3f, 10 random thresholds %.3f\n", histogram, random);
  EXPECT_GT(histogram, 0.85);
  EXPECT_GE(histogram, random - 0.02);
  EXPECT_NEAR(f.oobAccuracy(), histogram, 0.03);
}

TEST(ForestHistogram, MissingValuesGoRightAndNeverBecomeThresholds) {
  // As for random thresholds: column 0 is NaN for class 1. The NaNs go right of every edge, and
  // where a node has any, its last edge is the largest float: "missing or not" is a split of its
  // own, which puts every class-0 value left (random thresholds leave the largest drawn value and
  // those above it with the NaNs: 0.981 above).
  TabularData d;
  d.classes = 2;
  d.features.create(4000, 2, CV_32FC1);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0, 1);
  for (int i = 0; i < d.features.rows; ++i) {
    const int c = i % 2;
    d.features.at<float>(i, 0) = c == 1 ? NAN : u(rng);
    d.features.at<float>(i, 1) = u(rng);
    d.labels.push_back(c);
  }
  TabularData allNan = d;  // and a column with no value at all: never chosen
  allNan.features.col(1).setTo(NAN);
  for (const TabularData* data : {&d, &allNan}) {
    ForestSettings s = histogramSettings(32);
    s.trees = 3;
    s.maxDepth = 4;
    s.candidateFeatures = 2;
    const RandomForest f = RandomForest::train(*data, s);
    for (const Tree& t : f.trees())
      for (const Node& n : t.nodes)
        if (n.feature >= 0) {
          EXPECT_TRUE(std::isfinite(n.threshold));
          if (data == &allNan) {
            EXPECT_EQ(n.feature, 0);
          }
        }
    EXPECT_EQ(accuracy(f.classify(data->features), data->labels), 1.0);
  }
}

TEST(ForestHistogram, BadSettingsAreRefusedNamingTheSetting) {
  const TabularData d = spirals(300, 0, 4);
  auto message = [&](const ForestSettings& s) {
    try {
      RandomForest::train(d, s);
    } catch (const InvalidArgumentError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  for (int bins : {0, 1, 257, 1000}) EXPECT_NE(message(histogramSettings(bins)).find("histogram bins must be 2..256"), std::string::npos) << bins;
  ForestSettings badSearch;
  badSearch.thresholdSearch = static_cast<ThresholdSearch>(7);
  EXPECT_NE(message(badSearch).find("threshold search"), std::string::npos);
  EXPECT_EQ(message(histogramSettings(2)), "(accepted)");
  EXPECT_EQ(message(histogramSettings(256)), "(accepted)");
  EXPECT_EQ(thresholdSearchFromName("histogram"), ThresholdSearch::Histogram);
  EXPECT_EQ(thresholdSearchFromName(thresholdSearchName(ThresholdSearch::Random)), ThresholdSearch::Random);
  try {
    thresholdSearchFromName("exhaustive");
    FAIL() << "an unknown search was accepted";
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("threshold search 'exhaustive' (random, histogram)"), std::string::npos) << e.what();
  }
}

TEST(ForestHistogram, ModelAndSettingsFilesKeepTheSearchAndOldFilesReadAsRandom) {
  test::TempDir dir;
  PixelModel m;
  m.spec = features::presetSpec("texture-0.1");
  m.classes.add(labels::ClassInfo{1, "cup", {200, 30, 30}});
  m.classes.add(labels::ClassInfo{2, "bowl", {30, 30, 200}});
  m.functions.resize(1);
  Tree stump;
  stump.nodes = {Node{0, 0.5f, 1, 2, -1}, Node{-1, 0, -1, -1, 0}, Node{-1, 0, -1, -1, 1}};
  stump.leaves = {{1, 0}, {0, 1}};
  m.forest = RandomForest::fromTrees(2, 1, {stump});
  m.provenance.createdUtc = "2026-12-16T00:00:00Z";
  m.provenance.software = "test";
  m.provenance.dataDigest = "xxh3:0000000000000000";

  // Random (the default): the file has no new field, as every file before the option.
  forest::writePixelModel(m, dir.str("random.tofforest"));
  EXPECT_EQ(test::fileBytes(dir.str("random.tofforest")).find("thresholdSearch"), std::string::npos);
  EXPECT_EQ(forest::readPixelModel(dir.str("random.tofforest")).forestSettings.thresholdSearch, ThresholdSearch::Random);

  m.forestSettings.thresholdSearch = ThresholdSearch::Histogram;
  m.forestSettings.histogramBins = 128;
  forest::writePixelModel(m, dir.str("histogram.tofforest"));
  const PixelModel back = forest::readPixelModel(dir.str("histogram.tofforest"));
  EXPECT_EQ(back.forestSettings.thresholdSearch, ThresholdSearch::Histogram);
  EXPECT_EQ(back.forestSettings.histogramBins, 128);
  EXPECT_EQ(back.forestSettings.thresholds, m.forestSettings.thresholds);

  forest::TrainingSettings t;
  t.forest = m.forestSettings;
  forest::writeTrainingSettings(t, dir.str("settings.json"));
  const forest::TrainingSettings tBack = forest::readTrainingSettings(dir.str("settings.json"));
  EXPECT_EQ(tBack.forest.thresholdSearch, ThresholdSearch::Histogram);
  EXPECT_EQ(tBack.forest.histogramBins, 128);
  // A settings file names the search and the bins, and is checked like the flags.
  const auto refusal = [&](const std::string& forestJson) {
    std::ofstream(dir.str("bad.json")) << R"({"forest": )" << forestJson << "}";
    try {
      forest::readTrainingSettings(dir.str("bad.json"));
    } catch (const BadInputError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_NE(refusal(R"({"thresholdSearch": "exhaustive"})").find("threshold search 'exhaustive'"), std::string::npos);
  EXPECT_NE(refusal(R"({"thresholdSearch": "histogram", "histogramBins": 1})").find("histogram bins must be 2..256"), std::string::npos);
  EXPECT_EQ(refusal(R"({"thresholdSearch": "histogram", "histogramBins": 32})"), "(accepted)");
  EXPECT_EQ(refusal(R"({"trees": 3})"), "(accepted)");
}

}  // namespace
}  // namespace tof::forest
