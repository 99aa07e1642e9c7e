// tofcli forest-bench: the forest engine's training and prediction speed and accuracy on a
// tabular problem, beside OpenCV's RTrees in the same run; writes the data as .npy so that
// scripts/compare-forest-peers.sh can run scikit-learn on exactly the same matrices.
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_reduce.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <opencv2/ml.hpp>
#include <random>

#include "app/tofcli/cli_common.h"
#include "core/forest/forest.h"
#include "core/io/npy.h"

namespace tofcli {
namespace {

/// Classes as mixtures of two Gaussian clusters in `informative` dimensions; the other columns
/// are noise (like scikit-learn's make_classification).
tof::forest::TabularData makeProblem(int rows, int cols, int classes, std::uint32_t seed) {
  const int informative = std::min(cols, 10);
  std::mt19937 centres(1234), rng(seed);
  std::normal_distribution<float> g(0, 1);
  std::vector<std::vector<float>> centre(static_cast<size_t>(2 * classes), std::vector<float>(static_cast<size_t>(informative)));
  for (auto& c : centre)
    for (auto& v : c) v = 1.6f * g(centres);
  tof::forest::TabularData d;
  d.classes = classes;
  d.features.create(rows, cols, CV_32FC1);
  for (int i = 0; i < rows; ++i) {
    const int label = i % classes, cluster = 2 * label + static_cast<int>(rng() % 2);
    float* row = d.features.ptr<float>(i);
    for (int k = 0; k < cols; ++k) row[k] = g(rng) + (k < informative ? centre[static_cast<size_t>(cluster)][static_cast<size_t>(k)] : 0.0f);
    d.labels.push_back(label);
  }
  return d;
}

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// The sum of every value of `m`, rows on all threads: reads the matrix once, as prediction must.
double sumAll(const cv::Mat& m) {
  return tbb::parallel_reduce(
      tbb::blocked_range<int>(0, m.rows, 256), 0.0,
      [&](const tbb::blocked_range<int>& r, double acc) {
        for (int i = r.begin(); i != r.end(); ++i) {
          const float* p = m.ptr<float>(i);
          float a[8] = {};
          int j = 0;
          for (; j + 8 <= m.cols; j += 8)
            for (int k = 0; k < 8; ++k) a[k] += p[j + k];
          for (; j < m.cols; ++j) a[0] += p[j];
          for (float v : a) acc += v;
        }
        return acc;
      },
      std::plus<double>());
}

}  // namespace

void registerForestBench(CLI::App& app) {
  struct Options {
    int rows = 200000, testRows = 40000, cols = 100, classes = 8, threads = 2, repeats = 3;
    bool noOpenCv = false;
    std::string out, thresholdSearch = "random";
    tof::forest::ForestSettings forest;
  };
  auto o = std::make_shared<Options>();
  o->forest.candidateFeatures = 10;  // as scikit-learn's max_features='sqrt' of 100 columns
  CLI::App* cmd = app.add_subcommand("forest-bench", "Time the forest engine on a tabular problem beside OpenCV RTrees");
  cmd->footer("Reports the best of --repeats runs. With --out, writes train_x/train_y/test_x/test_y.npy there for\n"
              "scripts/compare-forest-peers.sh, which runs scikit-learn on the same data.");
  cmd->add_option("--rows", o->rows, "Training rows")->check(CLI::Range(100, 5000000))->capture_default_str();
  cmd->add_option("--test-rows", o->testRows, "Held-out rows")->check(CLI::Range(100, 5000000))->capture_default_str();
  cmd->add_option("--cols", o->cols, "Columns")->check(CLI::Range(2, 10000))->capture_default_str();
  cmd->add_option("--classes", o->classes, "Classes")->check(CLI::Range(2, 256))->capture_default_str();
  cmd->add_option("--trees", o->forest.trees, "Trees")->capture_default_str();
  cmd->add_option("--depth", o->forest.maxDepth, "Maximum depth")->capture_default_str();
  cmd->add_option("--fraction", o->forest.sampleFraction, "Fraction of rows per tree")->capture_default_str();
  cmd->add_option("--candidates", o->forest.candidateFeatures, "Candidate columns per node")->capture_default_str();
  cmd->add_option("--thresholds", o->forest.thresholds, "Random thresholds per candidate")->capture_default_str();
  cmd->add_option("--threshold-search", o->thresholdSearch, "random (--thresholds drawn values) or histogram (every edge of --bins bins)")
      ->check(CLI::IsMember({"random", "histogram"}))
      ->capture_default_str();
  cmd->add_option("--bins", o->forest.histogramBins, "Quantile bins per candidate for the histogram search (2..256)")
      ->capture_default_str();
  cmd->add_option("--repeats", o->repeats, "Runs to take the best of")->check(CLI::Range(1, 50))->capture_default_str();
  cmd->add_option("--seed", o->forest.seed, "Forest seed")->capture_default_str();
  cmd->add_flag("--no-opencv", o->noOpenCv, "Skip OpenCV RTrees (time only this engine)");
  cmd->add_option("--out", o->out, "Folder for the .npy files");
  addThreadsOption(cmd, o->threads);
  cmd->callback([o] {
    ThreadLimit limit(o->threads);
    o->forest.thresholdSearch = tof::forest::thresholdSearchFromName(o->thresholdSearch);
    o->forest.validate();
    const auto train = makeProblem(o->rows, o->cols, o->classes, 1), test = makeProblem(o->testRows, o->cols, o->classes, 2);
    if (!o->out.empty()) {
      std::filesystem::create_directories(o->out);
      tof::io::writeNpy(o->out + "/train_x.npy", train.features);
      tof::io::writeNpy(o->out + "/train_y.npy", std::vector<std::int32_t>(train.labels.begin(), train.labels.end()));
      tof::io::writeNpy(o->out + "/test_x.npy", test.features);
      tof::io::writeNpy(o->out + "/test_y.npy", std::vector<std::int32_t>(test.labels.begin(), test.labels.end()));
    }
    // Best time of the repeats; accuracy is the mean over them, each with its own seed (one
    // forest of 5 trees varies by a few points from seed to seed).
    double bestTrain = 1e9, bestPredict = 1e9, bestRead = 1e9, acc = 0;
    for (int r = 0; r < o->repeats; ++r) {
      tof::forest::ForestSettings settings = o->forest;
      settings.seed = o->forest.seed + static_cast<std::uint64_t>(r);
      auto t0 = std::chrono::steady_clock::now();
      const auto f = tof::forest::RandomForest::train(train, settings);
      bestTrain = std::min(bestTrain, seconds(t0));
      t0 = std::chrono::steady_clock::now();
      const auto p = f.classify(test.features);
      bestPredict = std::min(bestPredict, seconds(t0));
      acc += tof::forest::accuracy(p, test.labels) / o->repeats;
      // What memory alone costs prediction: the held-out matrix read once, after the training
      // matrix (as prediction finds it after training; here it is then still mostly cached).
      volatile double sink = sumAll(train.features);
      t0 = std::chrono::steady_clock::now();
      sink = sumAll(test.features);
      bestRead = std::min(bestRead, seconds(t0));
      (void)sink;
    }
    const std::string search = o->forest.thresholdSearch == tof::forest::ThresholdSearch::Histogram
                                   ? "histogram search, " + std::to_string(o->forest.histogramBins) + " bins"
                                   : std::to_string(o->forest.thresholds) + " random thresholds";
    std::printf("data: %d x %d float32, %d classes, %d held out; %d trees, depth %d, %.0f %% per tree, %d candidates, %s, %d threads\n",
                o->rows, o->cols, o->classes, o->testRows, o->forest.trees, o->forest.maxDepth, 100 * o->forest.sampleFraction,
                o->forest.candidateFeatures, search.c_str(), o->threads);
    std::printf("tof forest     train %.3f s  predict %.1f ms (%.3f us/row)  mean held-out accuracy %.4f\n", bestTrain,
                1000 * bestPredict, 1e6 * bestPredict / o->testRows, acc);
    std::printf("               reading the held-out matrix once (prediction's memory floor): %.1f ms\n", 1000 * bestRead);
    if (o->noOpenCv) return;
    // OpenCV's RTrees: same trees and depth, same candidate count; it always bootstraps all rows.
    double cvTrain = 1e9, cvPredict = 1e9, cvAcc = 0;  // RTrees is seeded by OpenCV's global RNG, which advances
    for (int r = 0; r < o->repeats; ++r) {
      auto rt = cv::ml::RTrees::create();
      rt->setMaxDepth(o->forest.maxDepth);
      rt->setMinSampleCount(2);
      rt->setActiveVarCount(o->forest.candidateFeatures);
      rt->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER, o->forest.trees, 0));
      auto t0 = std::chrono::steady_clock::now();
      rt->train(cv::ml::TrainData::create(train.features, cv::ml::ROW_SAMPLE, cv::Mat(train.labels, true)));
      cvTrain = std::min(cvTrain, seconds(t0));
      cv::Mat out;
      t0 = std::chrono::steady_clock::now();
      rt->predict(test.features, out);
      cvPredict = std::min(cvPredict, seconds(t0));
      int right = 0;
      for (int i = 0; i < out.rows; ++i) right += static_cast<int>(std::lround(out.at<float>(i))) == test.labels[static_cast<size_t>(i)];
      cvAcc += static_cast<double>(right) / out.rows / o->repeats;
    }
    std::printf("opencv rtrees  train %.3f s  predict %.1f ms (%.3f us/row)  mean held-out accuracy %.4f\n", cvTrain, 1000 * cvPredict,
                1e6 * cvPredict / o->testRows, cvAcc);
  });
}

}  // namespace tofcli
