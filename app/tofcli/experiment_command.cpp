// tofcli experiment seed1: the first seed's Tables I and II and the scale test, regenerated on
// the synthetic rig.
#include <cstdio>

#include "app/tofcli/cli_common.h"
#include "core/error/errors.h"
#include "core/experiments/real_experiment.h"
#include "core/experiments/seed_experiment.h"
#include "core/serial/atomic_file.h"

namespace tofcli {

void registerExperiment(CLI::App& app) {
  struct Options {
    std::string name, out, thresholdSearch, largeFrames;
    tof::experiments::SeedExperimentSettings s;
    std::string data = "../shared/data/washington_rgbd_samples/rgbd-uncropped-dataset";
    int testViews = 1;
    bool quick = false, noScale = false, quiet = false;
    int threads = 0;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("experiment", "Reproduce a seed paper's experiment on synthetic data, or measure on real frames");
  cmd->footer(
      "seed1: Stuckler & Behnke's Tables I (held-out object views) and II (object-mix), six feature\n"
      "configurations with and without background, and a scale test (train near, test far). The full run renders\n"
      "and prepares about 480 frames and trains 36 forests: about half an hour and 15 GB of memory on 2 cores.\n"
      "--quick runs a small version (minutes) to check the machinery, not to report figures.\n"
      "real: the same feature configurations on real 640x480 Kinect frames (UW RGB-D Object dataset, --data), each\n"
      "object's last views held out: accuracies and per-class IoU (docs/experiments/real.md). About 15 minutes.");
  cmd->add_option("name", o->name, "Experiment: seed1 or real")->required()->check(CLI::IsMember({"seed1", "real"}));
  cmd->add_option("--data", o->data, "real: the UW RGB-D Object dataset's rgbd-uncropped-dataset folder")->capture_default_str();
  cmd->add_option("--test-views", o->testViews, "real: views of each object held out")->check(CLI::Range(1, 100))->capture_default_str();
  cmd->add_option("-o,--out", o->out, "Write the tables as Markdown here");
  cmd->add_option("--object-views", o->s.objectViewFrames, "Object-view frames")->check(CLI::Range(8, 5000))->capture_default_str();
  cmd->add_option("--object-mix", o->s.objectMixFrames, "Object-mix frames")->check(CLI::Range(1, 5000))->capture_default_str();
  cmd->add_option("--pool", o->s.poolSize, "Node functions drawn per model")->check(CLI::Range(1, 100000))->capture_default_str();
  cmd->add_option("--seed", o->s.seed, "Scenes and models")->capture_default_str();
  cmd->add_option("--threshold-search", o->thresholdSearch, "Forest thresholds: random (the seed's, default) or histogram")
      ->check(CLI::IsMember({"random", "histogram"}));
  cmd->add_option("--bins", o->s.forest.histogramBins, "Quantile bins per node function for the histogram search (2..256)")
      ->capture_default_str();
  cmd->add_option("--large-frames", o->largeFrames,
                  "real: geometry on large frames: on (default), off, or parts surface[=M],fpfh[=M],fpfh-sites[=M],grid,coarse (see tofcli train --help)");
  cmd->add_flag("--no-scale-test", o->noScale, "Skip the scale test");
  cmd->add_flag("--quick", o->quick, "A small run: 112 views, 8 mix frames, two configurations, small forests");
  cmd->add_flag("-q,--quiet", o->quiet, "No progress on stderr");
  addThreadsOption(cmd, o->threads);
  cmd->callback([o] {
    ThreadLimit limit(o->threads);
    auto& s = o->s;
    if (o->quick) {
      s.objectViewFrames = 112, s.objectMixFrames = 8, s.scaleFrames = 28, s.poolSize = 200;
      s.forest.candidateFeatures = 100;
      s.presets = {"standard-texture", "texture-0.1"};
    }
    s.scaleTest = !o->noScale;
    if (!o->thresholdSearch.empty()) s.forest.thresholdSearch = tof::forest::thresholdSearchFromName(o->thresholdSearch);
    const tof::features::LargeFrameGeometry largeFrames =
        tof::features::largeFramesFromParts(o->largeFrames.empty() ? "on" : o->largeFrames);
    if (!o->largeFrames.empty() && largeFrames.abovePixels > 0 && o->name != "real")
      throw tof::InvalidArgumentError("--large-frames applies to the real experiment: seed1's 176x144 frames are below its " +
                                      std::to_string(tof::features::kLargeFrameAbovePixels) + " pixels");
    if (!o->out.empty()) checkWritable(o->out);
    tof::JobControl job;
    job.progress = stderrProgress(o->quiet);
    // The command that regenerates the table, with the options that change it.
    std::string command = "tofcli experiment " + o->name;
    if (o->name == "real") command += " --data " + o->data;
    if (o->quick) command += " --quick";
    if (o->noScale && o->name == "seed1") command += " --no-scale-test";
    if (s.forest.thresholdSearch == tof::forest::ThresholdSearch::Histogram)
      command += " --threshold-search histogram --bins " + std::to_string(s.forest.histogramBins);
    if (o->name == "real" && !(largeFrames == tof::features::LargeFrameGeometry{}))
      command += " --large-frames " + tof::features::largeFrameParts(largeFrames);
    if (!o->out.empty()) command += " -o " + o->out;
    std::string md;
    if (o->name == "real") {
      tof::experiments::RealExperimentSettings r;
      r.folder = o->data;
      r.testViews = o->testViews;
      r.presets = s.presets;
      r.forest = s.forest;
      r.poolSize = s.poolSize;
      r.seed = s.seed;
      r.largeFrames = largeFrames;
      md = tof::experiments::runRealExperiment(r, job).markdown(r, command);
    } else {
      md = tof::experiments::runSeedExperiment(s, job).markdown(s, command);
    }
    std::printf("%s", md.c_str());
    if (!o->out.empty()) tof::serial::writeFileAtomic(o->out, md);
  });
}

}  // namespace tofcli
