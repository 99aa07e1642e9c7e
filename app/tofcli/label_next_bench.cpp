#include "app/tofcli/label_next_bench.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sys/resource.h>
#include <unistd.h>
#include <opencv2/core.hpp>
#include <vector>

#include "core/error/errors.h"
#include "core/features/frame_features.h"
#include "core/forest/label_next.h"
#include "core/forest/pixel_forest.h"
#include "core/io/recording.h"
#include "core/synth/generator.h"
#include "core/synth/objects.h"

namespace fs = std::filesystem;

namespace tofcli {
namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// CPU seconds this process has used (all threads): on a shared machine the wall time depends on
/// the other load, this does not.
double cpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

constexpr int kFrames = 500, kWidth = 640, kHeight = 480;

/// `folder` if it holds a recording of kFrames frames at 640x480, otherwise one made there.
std::string recordingIn(const std::string& folder) {
  try {
    const tof::io::RecordingReader r(folder);
    if (r.frameCount() >= kFrames && r.rig().tof.width() == kWidth && r.rig().tof.height() == kHeight) {
      std::printf("recording: %s (%d frames, reused)\n", folder.c_str(), r.frameCount());
      return folder;
    }
  } catch (const tof::Error&) {
  }
  tof::synth::SynthSettings s;
  s.kind = tof::synth::SceneKind::ObjectMix;
  s.frames = kFrames;
  s.seed = 3;
  s.tofWidth = kWidth;
  s.tofHeight = kHeight;
  const auto t0 = Clock::now();
  tof::synth::writeSyntheticRecording(s, folder, {}, true);
  std::printf("recording: %s (%d frames made in %.0f s)\n", folder.c_str(), kFrames, secondsSince(t0));
  return folder;
}

/// Ground truth in horizontal bands (16 rows of every 64), as strokes across a frame would label it.
cv::Mat strokesOf(const cv::Mat& truth) {
  cv::Mat l = cv::Mat::zeros(truth.size(), CV_16UC1);
  for (int y = 0; y < truth.rows; ++y)
    if ((y / 16) % 4 == 0) truth.row(y).copyTo(l.row(y));
  return l;
}

void rankOnce(const tof::io::RecordingReader& reader, const tof::features::FeatureSpec& spec, const char* what) {
  const std::vector<int> trainFrames = {0, kFrames / 2, kFrames - 1};
  std::vector<tof::features::FrameFeatures> prepared;
  std::vector<cv::Mat> labels;
  const auto tp = Clock::now();
  for (int f : trainFrames) {
    const tof::io::Frame frame = reader.readFrame(f);
    prepared.push_back(tof::features::prepareFrame(frame, reader.rig(), spec, {}));
    labels.push_back(strokesOf(frame.groundTruth));
  }
  const double prepS = secondsSince(tp);
  const auto tt = Clock::now();
  const tof::forest::PixelModel model =
      tof::forest::trainPixelModel(prepared, labels, tof::synth::tabletopClasses(), spec, {}, {});
  std::printf("\n-- %s: %s; forest on frames 0, %d, %d (%ld pixels): prepared in %.1f s, trained in %.1f s\n", what,
              spec.describe().c_str(), kFrames / 2, kFrames - 1, model.provenance.trainingPixels, prepS, secondsSince(tt));
  bool readsFpfh = false;
  for (const auto& fn : model.functions) readsFpfh = readsFpfh || fn.kind == tof::features::FeatureKind::Fpfh;
  std::printf("the trees read %zu node functions%s\n", model.functions.size(), readsFpfh ? ", FPFH among them" : ", no FPFH");

  // One frame's parts, on frames the forest has not seen.
  std::vector<double> read, prep, pred;
  for (int f : {1, 101, 201, 301, 401}) {
    auto t = Clock::now();
    const tof::io::Frame frame = reader.readFrame(f);
    read.push_back(secondsSince(t));
    t = Clock::now();
    const tof::features::FrameFeatures ff = tof::features::prepareFrame(frame, reader.rig(), tof::forest::predictionSpec(model), model.preprocess);
    prep.push_back(secondsSince(t));
    t = Clock::now();
    tof::forest::predictFrame(model, ff);
    pred.push_back(secondsSince(t));
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return 1000 * v[v.size() / 2];
  };
  const double perFrame = (median(read) + median(prep) + median(pred)) / 1000;
  std::printf("one frame (median of 5): read %.0f ms, prepare %.0f ms, predict %.0f ms; %d frames at that rate: %.0f s\n",
              median(read), median(prep), median(pred), kFrames, perFrame * kFrames);
  if (perFrame * kFrames > 600) {
    std::printf("(not ranked in full: over 10 minutes at that rate)\n");
    return;
  }
  for (int maxFrames : {200, kFrames}) {
    const auto t0 = Clock::now();
    const double cpu0 = cpuSeconds();
    const auto ranked = tof::forest::rankFramesForLabelling(model, reader, {}, maxFrames, 16, {});
    const double wall = secondsSince(t0), cpu = cpuSeconds() - cpu0;
    std::printf("rankFramesForLabelling, %3d of %d frames%s: %.1f s wall, %.1f s CPU (%.2f cores busy; most uncertain: frame %d, %.3f bits)\n",
                static_cast<int>(ranked.size()), reader.frameCount(), maxFrames == 200 ? " (the workbench's limit)" : "", wall, cpu,
                cpu / wall, ranked.empty() ? -1 : ranked.front().frame, ranked.empty() ? 0.0 : ranked.front().meanEntropyBits);
  }
}

}  // namespace

void benchLabelNext(const std::string& folder) {
  std::printf("\n== Label next over a %d-frame %dx%d recording (default preset texture-depth-0.1)\n", kFrames, kWidth, kHeight);
  if (double load[1]; getloadavg(load, 1) == 1) std::printf("load average at the start: %.1f\n", load[0]);
  const fs::path temp = fs::temp_directory_path() / ("tof-label-next-bench-" + std::to_string(::getpid()));
  const std::string where = folder.empty() ? temp.string() : folder;
  struct Cleanup {
    fs::path p;
    ~Cleanup() {
      std::error_code ec;
      if (!p.empty()) fs::remove_all(p, ec);
    }
  } cleanup{folder.empty() ? temp : fs::path()};
  const tof::io::RecordingReader reader(recordingIn(where));
  tof::features::FeatureSpec spec = tof::features::presetSpec("texture-depth-0.1");
  const bool defaultOn = spec.largeFrames.appliesTo(kWidth, kHeight);
  rankOnce(reader, spec, defaultOn ? "default spec (large frames on)" : "default spec (large frames off)");
  if (!defaultOn) {
    spec.largeFrames.abovePixels = 50000;  // the large-frame geometry above the SR4000's grid, default spacings
    rankOnce(reader, spec, "large frames on");
  }
}

}  // namespace tofcli
