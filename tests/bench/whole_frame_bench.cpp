// The whole frame from depth and colour to posteriors, stage by stage (issue 19 item 2), on the
// frames `tofcli bench predict` uses (the synthetic rig's object-mix scene at 640x480 or
// 1280x720, seed 21, the default preset texture-depth-0.1 with and without FPFH, pool 800, the
// large-frame default). Prints the medians of each stage and digests of the features and
// posteriors, so that two builds (before and after a change) can be compared in one sitting:
// the same digests mean the same results bit for bit. Not a test: nothing is asserted on time.
//
//   tof_whole_frame_bench [--width 640|1280] [--repeats N] [--threads N] [--no-fpfh] [--loop N] [--model FILE] [--cpu]
//
// --loop N: only prepare and predict the frame N times (for perf record), no stage timings.
// --cpu: every figure the process's CPU time (use with --threads 1 on a busy host).
// --model FILE: read the model from FILE if it exists, else train it and write it there (two
// builds then predict with the same forest, and a profile holds no training).
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/features/frame_features.h"
#include "core/forest/model_file.h"
#include "core/forest/pixel_forest.h"
#include "core/forest/pixel_predict.h"
#include "core/geometry/fpfh.h"
#include "core/geometry/point_cloud.h"
#include "core/geometry/surface.h"
#include "core/preprocess/preprocess.h"
#include "core/synth/generator.h"
#include "core/synth/objects.h"
#include "core/synth/synthetic_rig.h"

namespace {

using Clock = std::chrono::steady_clock;

bool cpuClock = false;  ///< --cpu: the process's CPU time instead of wall time (robust to a busy host on one thread)

double processCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return 1000.0 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

double medianMs(int repeats, const std::function<void()>& fn) {
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    const double c0 = processCpuMs();
    fn();
    t.push_back(cpuClock ? processCpuMs() - c0 : 1000 * std::chrono::duration<double>(Clock::now() - t0).count());
  }
  std::nth_element(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(t.size() / 2), t.end());
  return t[t.size() / 2];
}

std::uint64_t fnv(std::uint64_t h, const void* data, size_t bytes) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

std::uint64_t digestOf(const cv::Mat& m, std::uint64_t h = 1469598103934665603ull) {
  for (int y = 0; y < m.rows; ++y) h = fnv(h, m.ptr(y), m.cols * m.elemSize());
  return h;
}

/// Class-average accuracy of a prediction's labels against the frame's ground truth, over the
/// labelled pixels of the subsampling grid.
double classAverage(const cv::Mat& label, const cv::Mat& truth, int s) {
  std::map<int, std::pair<long, long>> perClass;  // right, all
  for (int y = 0; y < truth.rows; y += s)
    for (int x = 0; x < truth.cols; x += s) {
      const int t = truth.at<std::uint16_t>(y, x), l = label.at<std::uint16_t>(y, x);
      if (t == 0 || l == 0) continue;
      perClass[t].first += l == t;
      ++perClass[t].second;
    }
  double sum = 0;
  for (const auto& [c, n] : perClass) sum += static_cast<double>(n.first) / static_cast<double>(n.second);
  return perClass.empty() ? 0 : sum / static_cast<double>(perClass.size());
}

}  // namespace

int main(int argc, char** argv) {
  int width = 640, repeats = 7, threads = 2, loop = 0;
  bool fpfh = true;
  std::string modelFile;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto next = [&]() -> int {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return std::atoi(argv[++i]);
    };
    if (a == "--width") width = next();
    else if (a == "--repeats") repeats = std::max(1, next());
    else if (a == "--threads") threads = std::max(1, next());
    else if (a == "--loop") loop = next();
    else if (a == "--no-fpfh") fpfh = false;
    else if (a == "--cpu") cpuClock = true;
    else if (a == "--model" && i + 1 < argc) modelFile = argv[++i];
    else {
      std::fprintf(stderr, "unknown option %s (--width 640|1280, --repeats N, --threads N, --no-fpfh, --loop N, --model FILE, --cpu)\n", a.c_str());
      return 2;
    }
  }
  if (width != 640 && width != 1280) {
    std::fprintf(stderr, "--width is 640 or 1280\n");
    return 2;
  }
  tbb::global_control control(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
  tof::Rig rig = tof::synth::syntheticRig();
  rig.tof = tof::synth::tofCameraOfSize(rig, width, width == 640 ? 480 : 720);
  tof::synth::Renderer renderer(rig);
  tof::synth::SynthSettings s;
  s.kind = tof::synth::SceneKind::ObjectMix;
  s.seed = 21;
  s.frames = 4;
  std::vector<tof::io::Frame> frames;
  for (int i = 0; i < 4; ++i) frames.push_back(tof::synth::renderFrame(renderer, s, i));

  tof::features::FeatureSpec spec = tof::features::presetSpec("texture-depth-0.1");
  if (!fpfh) spec.groups.pop_back();
  spec.poolSize = 800;
  tof::forest::PixelModel model;
  if (!modelFile.empty() && std::filesystem::exists(modelFile)) {
    model = tof::forest::readPixelModel(modelFile);
  } else {
    std::vector<tof::features::FrameFeatures> train;
    std::vector<cv::Mat> truth;
    for (int i = 0; i < 3; ++i) {
      train.push_back(tof::features::prepareFrame(frames[static_cast<size_t>(i)], rig, spec, tof::preprocess::PreprocessSettings{}));
      truth.push_back(frames[static_cast<size_t>(i)].groundTruth);
    }
    model = tof::forest::trainPixelModel(train, truth, tof::synth::tabletopClasses(), spec, tof::preprocess::PreprocessSettings{}, {});
    if (!modelFile.empty()) tof::forest::writePixelModel(model, modelFile);
  }
  const tof::io::Frame& frame = frames[3];
  const std::string size = std::to_string(rig.tof.width()) + "x" + std::to_string(rig.tof.height());

  if (loop > 0) {
    for (int i = 0; i < loop; ++i) {
      const auto ff = tof::features::prepareFrame(frame, rig, spec, tof::preprocess::PreprocessSettings{});
      const auto p = tof::forest::predictFrame(model, ff);
      if (p.classified == 0) std::printf("nothing classified\n");
    }
    return 0;
  }

  tof::features::FrameFeatures ff;
  tof::forest::PixelPrediction pred;
  // The whole frame timed as one, then its stages each on their own.
  // Three frames first: the first frames' large allocations are slower (the kernel finds huge
  // pages for them), as every process's are.
  for (int i = 0; i < 3; ++i) pred = tof::forest::predictFrame(model, ff = tof::features::prepareFrame(frame, rig, spec, tof::preprocess::PreprocessSettings{}));
  const double whole = medianMs(repeats, [&] {
    ff = tof::features::prepareFrame(frame, rig, spec, tof::preprocess::PreprocessSettings{});
    pred = tof::forest::predictFrame(model, ff);
  });
  const double prep = medianMs(repeats, [&] { ff = tof::features::prepareFrame(frame, rig, spec, tof::preprocess::PreprocessSettings{}); });
  const double forest = medianMs(repeats, [&] { pred = tof::forest::predictFrame(model, ff); });
  tof::preprocess::PreprocessResult pre;
  cv::Mat pts;
  const double tPre = medianMs(repeats, [&] { pre = tof::preprocess::preprocessDepth(frame.depth, frame.amplitude, rig.tof, {}); });
  const double tBack = medianMs(repeats, [&] { pts = tof::geometry::backProject(pre.depth, rig.tof); });
  tof::geometry::SurfaceEvaluation e;
  if (ff.largeFrame) {
    e.latticeSpacing = spec.largeFrames.surfaceSpacing;
    if (spec.largeFrames.depthOnGrid) e.step = spec.subsampling;
  }
  tof::geometry::SurfaceGeometry g;
  const double tSurf = medianMs(repeats, [&] { g = tof::geometry::computeSurface(pts, rig.tof, spec.surface, e); });
  double tFpfh = 0;
  int lattice = 0;
  if (fpfh) {
    lattice = ff.largeFrame ? tof::features::fpfhLatticeStep(pts, g.normals, rig.tof, spec) : ff.fpfhStep;
    const auto how = spec.largeFrames.fpfhSpfhSites ? tof::geometry::FpfhLattice::SpfhSites : tof::geometry::FpfhLattice::SearchSurface;
    tFpfh = medianMs(repeats, [&] { tof::geometry::computeFpfh(pts, g.normals, rig.tof, spec.fpfhRadius, ff.fpfhStep, {}, lattice, how); });
  }
  const std::vector<tof::features::FrameFeatures> one = {ff};
  const tof::features::PixelSet grid = tof::features::gridPixels(one, spec.subsampling);
  cv::Mat fm;
  const double tFeatures = medianMs(repeats, [&] { fm = tof::features::featureMatrix(model.functions, one, grid); });
  // The same by kind of function (unary and binary apart): what one evaluation costs.
  std::string byKind;
  for (const auto kind : {tof::features::FeatureKind::Texture, tof::features::FeatureKind::StandardTexture, tof::features::FeatureKind::Shape,
                          tof::features::FeatureKind::Fpfh})
    for (const bool binary : {false, true}) {
      std::vector<tof::features::NodeFunction> some;
      for (const auto& f : model.functions)
        if (f.kind == kind && f.binary() == binary) some.push_back(f);
      if (some.empty()) continue;
      const double t = medianMs(repeats, [&] { tof::features::featureMatrix(some, one, grid); });
      static const char* names[] = {"texture", "standard texture", "shape", "FPFH"};
      char item[128];
      std::snprintf(item, sizeof item, "%s%s %s x%zu %.1f ns", byKind.empty() ? "" : ", ", names[static_cast<int>(kind)],
                    binary ? "binary" : "unary", some.size(), 1e6 * t / static_cast<double>(some.size() * grid.size()));
      byKind += item;
    }
  std::printf("%s (%s, %d threads) ", cpuClock ? "CPU time" : "wall time", size.c_str(), threads);
  std::printf("%s %s: whole frame %.2f ms (preparation %.2f + forest %.2f, timed apart: %.2f)\n", size.c_str(),
              fpfh ? "with FPFH" : "no FPFH", whole, prep, forest, prep + forest);
  std::printf("  preparation: preprocessing %.2f, back-projection %.2f, surface %.2f, FPFH %.2f (SPFHs every %d), the rest "
              "(CIELab, packing) %.2f ms\n",
              tPre, tBack, tSurf, tFpfh, lattice, prep - tPre - tBack - tSurf - tFpfh);
  std::printf("  every one of the model's %zu functions at the %zu grid pixels (the feature matrix): %.2f ms\n", model.functions.size(),
              grid.size(), tFeatures);
  std::printf("  one evaluation by kind (the feature matrix's time / evaluations): %s\n", byKind.c_str());
  {
    // The coarse-to-fine walk (tof::forest::PredictSettings), against the full grid in the same run.
    int walksFull = 0, walksCoarse = 0;
    tof::forest::PixelPrediction full, coarse;
    const double tFull = medianMs(repeats, [&] { full = tof::forest::predictFrame(model, ff, {}, &walksFull); });
    const double tCoarse = medianMs(repeats, [&] { coarse = tof::forest::predictFrame(model, ff, {true}, &walksCoarse); });
    long differ = 0, valid = 0;
    for (int y = 0; y < ff.height(); y += spec.subsampling)
      for (int x = 0; x < ff.width(); x += spec.subsampling) {
        const auto a = full.label.at<std::uint16_t>(y, x), b = coarse.label.at<std::uint16_t>(y, x);
        valid += a != 0, differ += a != b;
      }
    std::printf("  forest coarse-to-fine: every grid pixel %.2f ms (%d walks), coarse-to-fine %.2f ms (%d walks, %ld of %ld grid labels "
                "differ); class-average accuracy against the frame's ground truth %.4f / %.4f\n",
                tFull, walksFull, tCoarse, walksCoarse, differ, valid, classAverage(full.label, frame.groundTruth, spec.subsampling),
                classAverage(coarse.label, frame.groundTruth, spec.subsampling));
  }
  std::printf("  digests: features %016llx, posterior %016llx, labels %016llx, entropy %016llx, classified %d\n",
              static_cast<unsigned long long>(digestOf(fm)), static_cast<unsigned long long>(digestOf(pred.posterior)),
              static_cast<unsigned long long>(digestOf(pred.label)), static_cast<unsigned long long>(digestOf(pred.entropy)),
              pred.classified);
  return 0;
}
