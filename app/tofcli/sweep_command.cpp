// tofcli sweep: one forest per setting of one or two parameters (core/forest/sweep), each
// evaluated on held-out frames; the table printed as it goes, written as CSV/JSON, and plotted as
// SVG/PNG.

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "app/tofcli/cli_common.h"
#include "app/tofcli/sweep_plot.h"
#include "app/tofcli/training_options.h"
#include "app/tofcli/version.h"
#include "core/error/errors.h"
#include "core/features/recording_features.h"
#include "core/forest/sweep.h"
#include "core/io/image_io.h"
#include "core/project/project_lock.h"
#include "core/serial/atomic_file.h"

namespace tofcli {
namespace {

namespace fs = std::filesystem;
using tof::forest::SweepPoint;
using tof::forest::SweepProgress;

/// Ctrl+C asks the sweep to stop after the setting it trains: the finished ones are written.
tof::CancelToken* interruptToken = nullptr;
extern "C" void onInterrupt(int) {
  if (interruptToken) interruptToken->cancel();
}

std::string minutes(double s) {
  char b[32];
  if (s < 10) std::snprintf(b, sizeof b, "%.1f s", s);
  else if (s < 90) std::snprintf(b, sizeof b, "%.0f s", s);
  else if (s < 5400) std::snprintf(b, sizeof b, "%.1f min", s / 60);
  else std::snprintf(b, sizeof b, "%.1f h", s / 3600);
  return b;
}

}  // namespace

void registerSweep(CLI::App& app) {
  struct Options {
    std::string input, frames, csv, json, svg, png;
    std::vector<std::string> params;
    SettingsOptions settings;
    int holdOutEvery = 0, threads = 0;
    bool keepModels = false, quiet = false;
  };
  auto o = std::make_shared<Options>();
  std::string names;
  for (const auto& p : tof::forest::sweepParameters()) names += "\n  " + p.name + ": " + p.description + " (" + p.range + ")";
  CLI::App* cmd = app.add_subcommand("sweep", "Train one forest per parameter setting and compare them on held-out frames");
  cmd->footer(
      "Varies one or two parameters (--param NAME=V1,V2,... or NAME=FROM-TO[:STEP]) from the settings of\n"
      "--features/--settings and the other flags. A recording trains on its ground truth and needs\n"
      "--hold-out-every N; a project trains on its painted labels and is evaluated on its ground-truth frames\n"
      "without painted labels (as Evaluate Models), or on every n-th painted frame with --hold-out-every.\n"
      "Prints a row per setting as it finishes (accuracy with and without background, mean IoU, training s,\n"
      "prediction ms per frame) and the time the whole sweep will take after the first. Ctrl+C stops it: the\n"
      "settings finished are written (exit 130; no half-trained model is kept). Files are written atomically.\n"
      "For two parameters the plot is a heat map of class-average accuracy.\n"
      "Parameters:" + names + "\n"
      "Example: tofcli sweep demo-project --param trees=1-20 --svg trees.svg --csv trees.csv");
  cmd->add_option("input", o->input, "Recording or project folder")->required();
  cmd->add_option("--param", o->params, "NAME=V1,V2,... (once or twice)")
      ->required()
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--hold-out-every", o->holdOutEvery, "Hold out every n-th labelled frame (and do not train on it)")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--frames", o->frames, "Frames of each recording to use, e.g. 0-99 (default: all)");
  cmd->add_option("--csv", o->csv, "Write the table as CSV");
  cmd->add_option("--json", o->json, "Write the table as JSON");
  cmd->add_option("--svg", o->svg, "Write the plot as SVG");
  cmd->add_option("--png", o->png, "Write the plot as PNG");
  cmd->add_flag("--keep-models", o->keepModels, "Add each model to the project's models/ history (a project input only)");
  o->settings.add(cmd);
  cmd->add_flag("-q,--quiet", o->quiet, "No progress on stderr");
  addThreadsOption(cmd, o->threads);
  cmd->callback([o] {
    ThreadLimit limit(o->threads);
    const tof::forest::SweepSpec spec = tof::forest::SweepSpec::parse(o->params);
    tof::forest::SweepOptions options;
    options.base = o->settings.resolve();
    options.frames = parseFrameList(o->frames);
    options.holdOutEvery = o->holdOutEvery;
    options.software = softwareVersion("sweep");
    std::unique_ptr<tof::project::ProjectLock> lock;
    if (o->keepModels) {
      if (!tof::features::isProjectInput(o->input))
        throw tof::InvalidArgumentError("--keep-models keeps models in a project's models/, and " + o->input + " is not a project");
      options.keepModelsIn = o->input;
      lock = tof::project::lockProjectForWriting(o->input, "tofcli sweep --keep-models");  // held to the end
    }
    for (const auto* p : {&o->csv, &o->json, &o->svg, &o->png})
      if (!p->empty()) checkWritable(*p);
    if (!o->png.empty() && fs::path(o->png).extension() != ".png")
      throw tof::InvalidArgumentError("--png " + o->png + ": the file name must end in .png");
    const tof::forest::SweepPlan plan = tof::forest::planSweep(o->input, spec, options);
    std::printf("sweep of %s: %d setting(s), %d labelled frame(s), %d held out (%s)\n", spec.axes.size() == 1
                    ? spec.axes[0].parameter.c_str() : (spec.axes[0].parameter + " x " + spec.axes[1].parameter).c_str(),
                plan.points, plan.trainingFrames, plan.heldOutFrames, plan.heldOutRule.c_str());
    std::string head;
    for (const auto& a : spec.axes) {
      char b[64];
      std::snprintf(b, sizeof b, "%14s ", a.parameter.c_str());
      head += b;
    }
    std::printf("%s global  class-avg  global-nobg  class-avg-nobg  mean-IoU  train-s  predict-ms\n", head.c_str());
    std::fflush(stdout);
    tof::JobControl job;
    job.progress = stderrProgress(o->quiet);
    static tof::CancelToken cancel;
    job.cancel = &cancel;
    interruptToken = &cancel;
    std::signal(SIGINT, onInterrupt);
    const tof::forest::SweepResult r = tof::forest::runSweep(o->input, spec, options, job, [&](const SweepPoint& p, const SweepProgress& g) {
      std::string row;
      for (const auto& v : p.values) {
        char b[64];
        std::snprintf(b, sizeof b, "%14s ", v.c_str());
        row += b;
      }
      const auto& m = p.metrics;
      std::printf("%s %6.3f  %9.3f  %11.3f  %14.3f  %8.3f  %7.2f  %10.2f\n", row.c_str(), m.globalAccuracy, m.averageAccuracy,
                  m.globalAccuracyNoBackground, m.averageAccuracyNoBackground, m.meanIou, p.trainSeconds, p.predictMsPerFrame);
      if (g.done == 1 && g.total > 1)
        std::printf("  (the first setting took %s; the whole sweep about %s)\n", minutes(g.elapsedSeconds).c_str(),
                    minutes(g.estimatedTotalSeconds).c_str());
      std::fflush(stdout);
    });
    std::signal(SIGINT, SIG_DFL);
    if (r.cancelled) std::printf("cancelled: %zu of %d setting(s) finished\n", r.points.size(), spec.pointCount());
    const tof::forest::SweepPoint* best = nullptr;
    for (const SweepPoint& p : r.points)
      if (!best || p.metrics.averageAccuracy > best->metrics.averageAccuracy) best = &p;
    if (best)
      std::printf("best class average %.3f at %s (%d held-out frames); %d setting(s) in %s\n", best->metrics.averageAccuracy,
                  spec.describe(best->index).c_str(), r.heldOutFrames, static_cast<int>(r.points.size()), minutes(r.seconds).c_str());
    if (!options.keepModelsIn.empty()) std::printf("kept %zu model(s) in %s/models\n", r.points.size(), o->input.c_str());
    if (!o->csv.empty()) tof::serial::writeFileAtomic(o->csv, tof::forest::sweepCsv(r)), std::printf("wrote %s\n", o->csv.c_str());
    if (!o->json.empty()) tof::serial::writeFileAtomic(o->json, tof::forest::sweepJson(r)), std::printf("wrote %s\n", o->json.c_str());
    if (!o->svg.empty()) tof::serial::writeFileAtomic(o->svg, sweepPlotSvg(r)), std::printf("wrote %s\n", o->svg.c_str());
    if (!o->png.empty()) tof::io::writeImageAtomic(o->png, sweepPlotImage(r)), std::printf("wrote %s\n", o->png.c_str());
    if (r.cancelled) {
      std::fflush(stdout);
      std::exit(130);
    }
  });
}

}  // namespace tofcli
