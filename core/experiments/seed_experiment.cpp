#include "core/experiments/seed_experiment.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/error/errors.h"
#include "core/experiments/detail/experiment_common.h"
#include "core/evaluation/metrics.h"
#include "core/features/frame_features.h"
#include "core/forest/pixel_forest.h"
#include "core/synth/generator.h"
#include "core/synth/synthetic_rig.h"

namespace tof::experiments {
namespace {

using features::FrameFeatures;

struct FrameSet {
  std::vector<FrameFeatures> features;
  std::vector<cv::Mat> truth;
};

/// Renders and prepares frames with every feature the presets read (texture, standard texture,
/// shape, FPFH), so one preparation serves every row.
FrameSet makeSet(const Rig& rig, synth::SynthSettings s, const std::vector<int>& indices, const features::FeatureSpec& all,
                 const JobControl& job, const std::string& what) {
  synth::Renderer renderer(rig, s.tof);
  FrameSet out;
  for (size_t k = 0; k < indices.size(); ++k) {
    job.checkCancelled();
    const io::Frame f = synth::renderFrame(renderer, s, indices[k]);
    out.features.push_back(features::prepareFrame(f, rig, all, preprocess::PreprocessSettings{}));
    // The seed segments objects from the table top they stand on: background is the table-top
    // region (0.9 x 0.7 m around the centre, up to 0.4 m high); the room beyond stays unlabelled.
    const Eigen::Isometry3d worldFromTof = synth::makeScene(s, indices[k]).worldFromTof;
    cv::Mat truth = f.groundTruth.clone();
    const cv::Mat& pts = out.features.back().points;
    for (int y = 0; y < truth.rows; ++y)
      for (int x = 0; x < truth.cols; ++x) {
        const cv::Vec3f p = pts.at<cv::Vec3f>(y, x);
        const Eigen::Vector3d w = worldFromTof * Eigen::Vector3d(p[0], p[1], p[2]);
        const bool tableTop = std::abs(w.x()) < 0.45 && std::abs(w.y()) < 0.35 && w.z() > -0.01 && w.z() < 0.4;
        if (!tableTop) truth.at<std::uint16_t>(y, x) = 0;  // NaN points fail the test too
      }
    out.truth.push_back(truth);
    job.report(static_cast<long>(k + 1), static_cast<long>(indices.size()), what);
  }
  return out;
}

Accuracies measure(const forest::PixelModel& m, const FrameSet& test) {
  const evaluation::Metrics r = evaluation::computeMetrics(forest::confusionOn(m, test.features, test.truth));
  // A model trained without background does not have it in its class table, so background
  // pixels are skipped: its figures are over object pixels, as the seed's "w/o backgr." columns.
  return {r.globalAccuracy, r.averageAccuracy};
}

SeedExperimentRow runRow(const std::string& preset, const SeedExperimentSettings& s, const FrameSet& train, const FrameSet& test,
                         const labels::ClassTable& classes, std::uint16_t background, const JobControl& job) {
  SeedExperimentRow row;
  row.preset = preset;
  const features::FeatureSpec spec = detail::rowSpec(preset, s.poolSize, s.subsampling, s.seed);
  const auto t0 = std::chrono::steady_clock::now();
  const JobControl quiet{{}, job.cancel};
  const auto withBg = forest::trainPixelModel(train.features, train.truth, classes, spec, preprocess::PreprocessSettings{}, s.forest, quiet);
  row.withBackground = measure(withBg, test);
  const auto noBg = forest::trainPixelModel(train.features, detail::withoutClass(train.truth, background), classes, spec,
                                            preprocess::PreprocessSettings{}, s.forest, quiet);
  row.withoutBackground = measure(noBg, test);
  row.trainSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return row;
}

}  // namespace

SeedExperimentReport runSeedExperiment(const SeedExperimentSettings& s, const JobControl& job) {
  s.forest.validate();
  if (s.objectViewFrames < 8 || s.objectMixFrames < 1 || s.testYawEvery < 2)
    throw InvalidArgumentError("the experiment needs at least 8 object views, 1 object-mix frame and a test split");
  for (const auto& p : s.presets) features::presetSpec(p);  // unknown names fail before any work
  const auto start = std::chrono::steady_clock::now();
  const Rig rig = synth::syntheticRig();
  const labels::ClassTable classes = synth::tabletopClasses();
  const std::uint16_t background = *classes.idOf("background");
  features::FeatureSpec all = features::presetSpec("all");
  all.subsampling = s.subsampling;

  synth::SynthSettings views;
  views.kind = synth::SceneKind::ObjectViews;
  views.seed = s.seed;
  views.frames = s.objectViewFrames;
  std::vector<int> trainIdx, testIdx, allIdx;
  for (int i = 0; i < s.objectViewFrames; ++i) {
    // The generator walks category fastest, then instance, then the yaw round k = i / 28.
    const int round = i / 28;
    (round % s.testYawEvery == s.testYawEvery - 1 ? testIdx : trainIdx).push_back(i);
    allIdx.push_back(i);
  }
  SeedExperimentReport report;
  const long rows = static_cast<long>(s.presets.size()) * (s.scaleTest ? 3 : 2);
  long done = 0;
  {  // Tables I and II; their frames are released before the scale test's are made.
    const FrameSet viewSet = makeSet(rig, views, allIdx, all, job, "rendering and preparing object views");
    FrameSet train, test;
    for (int i : trainIdx)
      train.features.push_back(viewSet.features[static_cast<size_t>(i)]), train.truth.push_back(viewSet.truth[static_cast<size_t>(i)]);
    for (int i : testIdx)
      test.features.push_back(viewSet.features[static_cast<size_t>(i)]), test.truth.push_back(viewSet.truth[static_cast<size_t>(i)]);
    report.trainFrames = static_cast<int>(train.features.size());
    report.testFrames = static_cast<int>(test.features.size());
    for (const auto& p : s.presets) {
      report.objectViews.push_back(runRow(p, s, train, test, classes, background, job));
      job.report(++done, rows, "Table I: " + p);
    }
    train = {}, test = {};
    synth::SynthSettings mix;
    mix.kind = synth::SceneKind::ObjectMix;
    mix.seed = s.seed + 1000;
    mix.frames = s.objectMixFrames;
    std::vector<int> mixIdx;
    for (int i = 0; i < s.objectMixFrames; ++i) mixIdx.push_back(i);
    const FrameSet mixSet = makeSet(rig, mix, mixIdx, all, job, "rendering and preparing object-mix frames");
    for (const auto& p : s.presets) {
      report.objectMix.push_back(runRow(p, s, viewSet, mixSet, classes, background, job));
      job.report(++done, rows, "Table II: " + p);
    }
  }
  if (s.scaleTest) {
    synth::SynthSettings nearS = views, farS = views;
    nearS.cameraDistanceMin = s.nearMin, nearS.cameraDistanceMax = s.nearMax;
    farS.cameraDistanceMin = s.farMin, farS.cameraDistanceMax = s.farMax;
    farS.seed = s.seed + 2000;
    std::vector<int> idx;
    for (int i = 0; i < s.scaleFrames; ++i) idx.push_back(i);
    const FrameSet nearSet = makeSet(rig, nearS, idx, all, job, "rendering near object views");
    const FrameSet farSet = makeSet(rig, farS, idx, all, job, "rendering far object views");
    for (const auto& p : s.presets) {
      report.scale.push_back(runRow(p, s, nearSet, farSet, classes, background, job));
      job.report(++done, rows, "scale test: " + p);
    }
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

std::string SeedExperimentReport::markdown(const SeedExperimentSettings& s, const std::string& command) const {
  std::ostringstream o;
  auto table = [&](const std::vector<SeedExperimentRow>& rows) {
    o << "| features | with bg: global | with bg: average | w/o bg: global | w/o bg: average | training (s) |\n"
      << "|---|---|---|---|---|---|\n";
    for (const auto& r : rows)
      o << "| " << r.preset << " | " << detail::cell(r.withBackground.global) << " | " << detail::cell(r.withBackground.average) << " | "
        << detail::cell(r.withoutBackground.global) << " | " << detail::cell(r.withoutBackground.average) << " | " << detail::cell(r.trainSeconds) << " |\n";
    o << "\n";
  };
  o << "# The first seed's experiment on the synthetic rig\n\n"
    << "Regenerate with:\n\n```\n" << command << "\n```\n\n"
    << "Settings: " << s.forest.trees << " trees, depth " << s.forest.maxDepth << ", " << 100 * s.forest.sampleFraction
    << " % of the training pixels per tree, " << s.forest.candidateFeatures << " node functions and " << s.forest.thresholds
    << " thresholds per node (drawn from a pool of " << s.poolSize << " per model), subsampling " << s.subsampling
    << ", seed " << s.seed << ". Background is the table top (0.9 x 0.7 m around its centre); the room beyond is"
    << " unlabelled and not scored. Pixels weighted by inverse class frequency. \"w/o bg\" columns come from models trained"
    << " without the background class and are measured on object pixels, as in the seed. Total run time "
    << detail::cell(seconds / 60) << " min.\n\n"
    << "## Table I: held-out object views\n\n" << trainFrames << " object views for training, " << testFrames
    << " held out (every " << s.testYawEvery << "th yaw round).\n\n";
  table(objectViews);
  o << "## Table II: object-mix set\n\nTrained on all " << s.objectViewFrames << " object views, tested on " << s.objectMixFrames
    << " object-mix frames (2-3 objects at random poses).\n\n";
  table(objectMix);
  if (!scale.empty()) {
    o << "## Scale test\n\nTrained on " << s.scaleFrames << " object views with the rig " << s.nearMin << "-" << s.nearMax
      << " m from the table, tested on " << s.scaleFrames << " others at " << s.farMin << "-" << s.farMax
      << " m. Depth-normalised features keep their metric extent; the standard texture's pixel offsets do not.\n\n";
    table(scale);
  }
  return o.str();
}

}  // namespace tof::experiments
