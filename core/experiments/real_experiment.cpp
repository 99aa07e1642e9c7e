#include "core/experiments/real_experiment.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include <opencv2/core.hpp>

#include "core/error/errors.h"
#include "core/experiments/detail/experiment_common.h"
#include "core/evaluation/metrics.h"
#include "core/features/frame_features.h"
#include "core/forest/pixel_forest.h"
#include "core/importers/import_plan.h"
#include "core/serial/natural_order.h"

namespace fs = std::filesystem;

namespace tof::experiments {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct View {
  std::string name;
  features::FrameFeatures features;
  cv::Mat truth;
};

/// Background is scored near the object only: the turntable and table within `band` metres of the
/// object's median depth, as the first seed scores the table top and leaves the room unlabelled.
cv::Mat nearBackgroundOnly(const cv::Mat& truth, const cv::Mat& depth, std::uint16_t background, double band) {
  std::vector<float> objectDepths;
  for (int y = 0; y < truth.rows; ++y)
    for (int x = 0; x < truth.cols; ++x) {
      const float z = depth.at<float>(y, x);
      if (truth.at<std::uint16_t>(y, x) != background && truth.at<std::uint16_t>(y, x) != 0 && std::isfinite(z))
        objectDepths.push_back(z);
    }
  cv::Mat out = truth.clone();
  if (objectDepths.empty()) return out;
  std::nth_element(objectDepths.begin(), objectDepths.begin() + static_cast<long>(objectDepths.size() / 2), objectDepths.end());
  const float median = objectDepths[objectDepths.size() / 2];
  for (int y = 0; y < out.rows; ++y)
    for (int x = 0; x < out.cols; ++x) {
      const float z = depth.at<float>(y, x);
      if (out.at<std::uint16_t>(y, x) == background && !(std::isfinite(z) && std::abs(z - median) <= band))
        out.at<std::uint16_t>(y, x) = 0;
      if (!std::isfinite(z)) out.at<std::uint16_t>(y, x) = 0;  // no depth, no features: not scored
    }
  return out;
}

}  // namespace

RealExperimentReport runRealExperiment(const RealExperimentSettings& s, const JobControl& job) {
  s.forest.validate();
  if (s.testViews < 1) throw InvalidArgumentError("the real-frame experiment needs at least one held-out view per object");
  for (const auto& p : s.presets) features::presetSpec(p);  // unknown names fail before any work
  if (!fs::is_directory(s.folder))
    throw FileNotFoundError(s.folder, "no UW RGB-D Object folder here (rgbd-uncropped-dataset: CATEGORY/INSTANCE/*_depth.png)");
  const auto start = Clock::now();

  // The objects: one folder per instance, each imported as the dataset's format.
  std::vector<std::string> instances;
  for (const auto& category : fs::directory_iterator(s.folder))
    if (category.is_directory())
      for (const auto& instance : fs::directory_iterator(category.path()))
        if (instance.is_directory()) instances.push_back(instance.path().string());
  std::sort(instances.begin(), instances.end(), serial::naturalLess);
  if (instances.empty()) throw BadInputError(s.folder, "no object folders (CATEGORY/INSTANCE) inside");

  labels::ClassTable classes;
  const std::uint16_t background = classes.add("background", labels::Rgb{40, 40, 40});
  features::FeatureSpec all = features::presetSpec("all");
  all.subsampling = s.subsampling;
  all.largeFrames = s.largeFrames;
  all.validate();
  std::vector<View> train, test;
  RealExperimentReport report;
  double prepareSeconds = 0;
  int prepared = 0;
  long totalViews = 0;
  std::vector<importers::ImportPlan> plans;
  for (const auto& folder : instances) {
    importers::ImportOptions o;
    o.format = "washington";
    plans.push_back(importers::planImport(folder, o));
    if (!plans.back().info.hasGroundTruth) throw BadInputError(folder, "the object's frames have no masks (*_mask.png)");
    if (static_cast<int>(plans.back().frames.size()) <= s.testViews)
      throw BadInputError(folder, "needs more than " + std::to_string(s.testViews) + " views to hold some out");
    totalViews += static_cast<long>(plans.back().frames.size());
  }
  for (const auto& plan : plans) {
    // The plan's classes ("background" and the object's name) onto the experiment's table.
    std::map<std::uint16_t, std::uint16_t> toShared;
    for (const labels::ClassInfo& c : plan.info.classes.classes()) {
      const auto id = classes.idOf(c.name);
      toShared[c.id] = id ? *id : classes.add(c.name, labels::distinctClassColour(classes.size()));
    }
    const int n = static_cast<int>(plan.frames.size());
    for (int i = 0; i < n; ++i) {
      job.checkCancelled();
      const io::Frame f = importers::loadImportedFrame(plan, i);
      if (report.width == 0) report.width = f.depth.cols, report.height = f.depth.rows;
      cv::Mat truth(f.groundTruth.size(), CV_16UC1, cv::Scalar(0));
      for (int y = 0; y < truth.rows; ++y)
        for (int x = 0; x < truth.cols; ++x) {
          const auto it = toShared.find(f.groundTruth.at<std::uint16_t>(y, x));
          if (it != toShared.end()) truth.at<std::uint16_t>(y, x) = it->second;
        }
      const auto t0 = Clock::now();
      View v{fs::path(plan.frames[static_cast<size_t>(i)].depth).filename().string(),
             features::prepareFrame(f, plan.info.rig, all, preprocess::PreprocessSettings{}), {}};
      prepareSeconds += secondsSince(t0);
      ++prepared;
      cv::Mat z;  // after preprocessing: the points the features are computed on
      cv::extractChannel(v.features.points, z, 2);
      v.truth = nearBackgroundOnly(truth, z, background, 0.5);
      (i >= n - s.testViews ? report.testViews : report.trainViews).push_back(v.name);
      (i >= n - s.testViews ? test : train).push_back(std::move(v));
      job.report(prepared, totalViews, "reading and preparing the real frames");
    }
  }
  report.prepareSecondsPerFrame = prepareSeconds / std::max(1, prepared);
  for (const labels::ClassInfo& c : classes.classes()) report.classes.push_back(c.name);

  std::vector<features::FrameFeatures> trainFeatures, testFeatures;
  std::vector<cv::Mat> trainTruth, testTruth;
  for (const View& v : train) trainFeatures.push_back(v.features), trainTruth.push_back(v.truth);
  for (const View& v : test) testFeatures.push_back(v.features), testTruth.push_back(v.truth);

  long done = 0;
  for (const auto& preset : s.presets) {
    RealExperimentRow row;
    row.preset = preset;
    features::FeatureSpec spec = detail::rowSpec(preset, s.poolSize, s.subsampling, s.seed);
    spec.largeFrames = s.largeFrames;
    const JobControl quiet{{}, job.cancel};
    const auto t0 = Clock::now();
    const auto withBg = forest::trainPixelModel(trainFeatures, trainTruth, classes, spec, preprocess::PreprocessSettings{}, s.forest, quiet);
    const auto noBg = forest::trainPixelModel(trainFeatures, detail::withoutClass(trainTruth, background), classes, spec,
                                              preprocess::PreprocessSettings{}, s.forest, quiet);
    row.trainSeconds = secondsSince(t0);
    evaluation::ConfusionMatrix cm(classes);
    const auto p0 = Clock::now();
    for (size_t i = 0; i < testFeatures.size(); ++i) cm.add(testTruth[i], forest::predictFrame(withBg, testFeatures[i]).label);
    row.predictMsPerFrame = 1000 * secondsSince(p0) / static_cast<double>(std::max<size_t>(1, testFeatures.size()));
    const evaluation::Metrics m = evaluation::computeMetrics(cm);
    row.withBackground = {m.globalAccuracy, m.averageAccuracy};
    row.iou = m.iou;
    row.meanIou = m.meanIou;
    const evaluation::Metrics mo = evaluation::computeMetrics(forest::confusionOn(noBg, testFeatures, testTruth));
    row.withoutBackground = {mo.globalAccuracy, mo.averageAccuracy};
    report.rows.push_back(row);
    job.report(++done, static_cast<long>(s.presets.size()), "training and testing: " + preset);
  }
  report.seconds = secondsSince(start);
  return report;
}

std::string RealExperimentReport::markdown(const RealExperimentSettings& s, const std::string& command) const {
  std::ostringstream o;
  o << "# The per-pixel forest on real frames (UW RGB-D Object, Kinect, " << width << "x" << height << ")\n\n"
    << "Regenerate with:\n\n```\n" << command << "\n```\n\n"
    << "Data: the University of Washington RGB-D Object dataset's full frames in `" << s.folder << "` (Lai et al. 2011;"
    << " Kinect v1, depth registered to colour, f = 570.3 px), one object a frame on a turntable, with the dataset's"
    << " automatic foreground masks (not hand-painted: their edges are a few pixels off). Classes: "
    << classes.size() << " (";
  for (size_t i = 0; i < classes.size(); ++i) o << (i ? ", " : "") << classes[i];
  o << "). Background is scored within 0.5 m of the object's median depth (turntable and table); the room beyond and"
    << " pixels without depth are unlabelled and not scored.\n\n"
    << "Split: of each object's views the last " << s.testViews << " are held out. Training: " << trainViews.size()
    << " views (";
  for (size_t i = 0; i < trainViews.size(); ++i) o << (i ? ", " : "") << trainViews[i];
  o << "); test: " << testViews.size() << " views (";
  for (size_t i = 0; i < testViews.size(); ++i) o << (i ? ", " : "") << testViews[i];
  o << ").\n\nForest: " << s.forest.trees << " trees, depth " << s.forest.maxDepth << ", " << 100 * s.forest.sampleFraction
    << " % of the training pixels per tree, " << s.forest.candidateFeatures << " node functions and "
    << (s.forest.thresholdSearch == forest::ThresholdSearch::Histogram
            ? "every edge of " + std::to_string(s.forest.histogramBins) + " quantile bins"
            : std::to_string(s.forest.thresholds) + " random thresholds")
    << " per node from a pool of " << s.poolSize << ", subsampling " << s.subsampling << ", seed " << s.seed
    << ", large-frame geometry " << features::largeFrameParts(s.largeFrames)
    << ". \"w/o bg\": models trained without background, measured on object pixels. IoU from the model with background."
    << " Preparing a frame (every channel, FPFH included) took " << detail::cell(prepareSecondsPerFrame) << " s; whole run "
    << detail::cell(seconds / 60, 1) << " min.\n\n";
  o << "| features | with bg: global | with bg: average | w/o bg: global | w/o bg: average | mean IoU |";
  for (const auto& c : classes) o << " IoU " << c << " |";
  o << " training (s) | forest ms/frame |\n|---|---|---|---|---|---|";
  for (size_t i = 0; i < classes.size(); ++i) o << "---|";
  o << "---|---|\n";
  for (const auto& r : rows) {
    o << "| " << r.preset << " | " << detail::cell(r.withBackground.global, 3) << " | " << detail::cell(r.withBackground.average, 3) << " | "
      << detail::cell(r.withoutBackground.global, 3) << " | " << detail::cell(r.withoutBackground.average, 3) << " | " << detail::cell(r.meanIou, 3) << " |";
    for (size_t i = 0; i < classes.size(); ++i) o << " " << detail::cell(i < r.iou.size() ? r.iou[i] : NAN) << " |";
    o << " " << detail::cell(r.trainSeconds, 1) << " | " << detail::cell(r.predictMsPerFrame, 0) << " |\n";
  }
  if (!rows.empty()) {
    const auto best = std::max_element(rows.begin(), rows.end(), [](const RealExperimentRow& a, const RealExperimentRow& b) {
      return a.meanIou < b.meanIou;
    });
    // What to pick: within 0.01 mean IoU of the best, the one whose forest predicts fastest.
    const RealExperimentRow* pick = &*best;
    for (const auto& r : rows)
      if (r.meanIou >= best->meanIou - 0.01 && r.predictMsPerFrame < pick->predictMsPerFrame) pick = &r;
    o << "\nHighest mean IoU: " << best->preset << " (" << detail::cell(best->meanIou, 3) << "). Within 0.01 of it, the fastest"
      << " forest: " << pick->preset << " (" << detail::cell(pick->meanIou, 3) << ", " << detail::cell(pick->predictMsPerFrame, 0)
      << " ms a frame on prepared features).\n\n"
      << "How far this reaches: every frame shows one object on the dataset's turntable, and a held-out view is the"
      << " next turntable position of an object seen in training, so the table measures whether the features separate"
      << " real objects and their surroundings in real Kinect depth and colour (noise, holes, mask errors), not how they"
      << " generalise to unseen instances; global accuracy is dominated by the near background.\n";
  }
  return o.str();
}

}  // namespace tof::experiments
