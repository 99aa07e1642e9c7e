// tofcli train / predict / evaluate / features: the per-pixel forest of the first seed on
// recordings and projects, without the GUI.

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "app/tofcli/cli_common.h"
#include "app/tofcli/distributed_commands.h"
#include "app/tofcli/training_options.h"
#include "app/tofcli/version.h"
#include "core/error/errors.h"
#include "core/evaluation/metrics.h"
#include "core/features/recording_features.h"
#include "core/forest/batch_predict.h"
#include "core/forest/model_card.h"
#include "core/forest/model_file.h"
#include "core/serial/atomic_file.h"
#include "core/io/indexed_png.h"
#include "core/io/npy.h"

namespace tofcli {
namespace {

namespace fs = std::filesystem;
using tof::forest::TrainingSettings;

/// Training data, built the one way the workbench's is too (forest::LiveTrainer prepares its
/// frames with the same features::prepareRecording and trains with the same trainPixelModel).
tof::features::LabelledFrames loadAll(const std::vector<std::string>& inputs, const std::vector<int>& frames,
                                      const tof::features::FeatureSpec& spec, const tof::preprocess::PreprocessSettings& pre,
                                      const tof::JobControl& job) {
  tof::features::LabelledFrames all;
  for (const auto& in : inputs) tof::features::appendLabelled(all, tof::features::prepareLabelled(in, frames, spec, pre, job));
  return all;
}

void registerTrain(CLI::App& app) {
  struct Options {
    std::vector<std::string> inputs;
    std::string out, frames, card;
    std::vector<std::string> classes;
    SettingsOptions settings;
    int holdoutEvery = 0, threads = 0, treeGroups = 1;
    std::string collectives = "allreduce";
    bool quiet = false, mpi = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("train", "Train a per-pixel forest on labelled recordings or projects");
  cmd->footer(
      "Inputs are recording folders (trained on their ground truth) or project folders (on the painted labels).\n"
      "The model file holds the forest, the feature and preprocessing settings, the classes and provenance;\n"
      "`tofcli predict` needs only it and a recording. Nothing is written if training fails or is cancelled.\n"
      "With --mpi under mpirun -np N (or srun) the frames are split across the N processes and the model file is\n"
      "the one a single process writes (docs/scale-out.md). With SOURCE_DATE_EPOCH set the file records that time\n"
      "as created and no training time, so that the same data and settings give the same bytes.\n"
      "Example: tofcli train views/ --features texture-depth-0.1 --holdout-every 4 -o views.tofforest");
  cmd->add_option("inputs", o->inputs, "Recording or project folders")->required();
  cmd->add_option("-o,--out", o->out, "Model file to write")->required();
  cmd->add_option("--frames", o->frames, "Frames to use from each input, e.g. 0-99,120 (default: all)");
  cmd->add_option("--holdout-every", o->holdoutEvery, "Hold out every n-th frame and report accuracy on it (0: none)")
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--card", o->card, "Also write a model card (Markdown: classes, settings, data digest, held-out figures)");
  cmd->add_option("--classes", o->classes,
                  "Train exactly these classes, in this order (names, comma-separated); other labels are left out. "
                  "Each must have labelled pixels in the training frames")
      ->delimiter(',');
  o->settings.add(cmd);
  cmd->add_flag("-q,--quiet", o->quiet, "No progress on stderr");
  cmd->add_flag("--mpi", o->mpi, "Train on the processes of an MPI launch (mpirun -np N, srun), frames split across them");
  cmd->add_option("--tree-groups", o->treeGroups,
                  "With --mpi: split the processes into this many groups, each reading all the frames and growing its share "
                  "of the trees (default 1: every process grows every tree on its share of the frames)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--mpi-collectives", o->collectives,
                  "With --mpi: allreduce (default: a tree level's counts summed on every process in one message), "
                  "reduce-scatter (each process sums and scores a share of the level's nodes, then the splits are shared) "
                  "or per-node (one message per node and step, as before; for comparison)")
      ->check(CLI::IsMember({"allreduce", "reduce-scatter", "per-node"}));
  addThreadsOption(cmd, o->threads);
  cmd->callback([o] {
    ThreadLimit limit(o->threads);
    const TrainingSettings s = o->settings.resolve();
    if (o->mpi) return trainMpi({o->inputs, o->classes, o->out, o->frames, o->card, s, o->holdoutEvery, o->quiet, o->treeGroups,
                                o->collectives});
    if (o->treeGroups != 1) throw tof::InvalidArgumentError("--tree-groups needs --mpi");
    checkWritable(o->out);
    if (!o->card.empty()) checkWritable(o->card);
    tof::JobControl job;
    job.progress = stderrProgress(o->quiet);
    const auto start = std::chrono::steady_clock::now();
    if (!o->classes.empty()) {  // names first, before any frame is read
      tof::labels::ClassTable all;
      for (const auto& in : o->inputs) {
        const tof::labels::ClassTable classes = tof::features::classesOfInput(in);
        for (const tof::labels::ClassInfo& c : classes.classes())
          if (!all.find(c.id)) all.add(c);
      }
      tof::features::checkClassList(all, o->classes);
    }
    tof::features::LabelledFrames data = loadAll(o->inputs, parseFrameList(o->frames), s.features, s.preprocess, job);
    tof::features::LabelledFrames held;
    if (o->holdoutEvery > 0) held = tof::features::holdOutEveryNth(data, o->holdoutEvery);
    if (!o->classes.empty()) {
      tof::features::restrictToClasses(data, o->classes, s.features.subsampling, true);
      if (!held.features.empty()) tof::features::restrictToClasses(held, o->classes, s.features.subsampling, false);
    }
    const double prepared = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    tof::forest::PixelModel model =
        tof::forest::trainPixelModel(data.features, data.labels, data.classes, s.features, s.preprocess, s.forest, job);
    model.provenance.software = softwareVersion("train");
    model.provenance.sources = data.sources;
    model.provenance.trainingSeconds += prepared;
    applySourceDateEpoch(model.provenance);
    std::printf("trained %d trees on %ld pixels of %d frames, %d classes, %zu node functions used, %.1f s\n", s.forest.trees,
                model.provenance.trainingPixels, model.provenance.trainingFrames, model.classCount(), model.functions.size(),
                model.provenance.trainingSeconds);
    std::unique_ptr<tof::evaluation::ConfusionMatrix> heldCm;
    if (!held.features.empty()) {
      const auto cm = tof::forest::confusionOn(model, held.features, held.labels);
      heldCm = std::make_unique<tof::evaluation::ConfusionMatrix>(cm);
      const auto m = tof::evaluation::computeMetrics(cm);
      model.provenance.heldOut = {{"frames", static_cast<double>(held.features.size())},
                                  {"globalAccuracy", m.globalAccuracy},
                                  {"averageAccuracy", m.averageAccuracy},
                                  {"globalAccuracyNoBackground", m.globalAccuracyNoBackground},
                                  {"averageAccuracyNoBackground", m.averageAccuracyNoBackground},
                                  {"meanIou", m.meanIou}};
      std::printf("held out (%zu frames):\n%s", held.features.size(), tof::evaluation::formatMetrics(cm, m).c_str());
    }
    tof::forest::writePixelModel(model, o->out);
    std::printf("wrote %s\n", o->out.c_str());
    if (!o->card.empty()) {
      tof::serial::writeFileAtomic(o->card, tof::forest::modelCardMarkdown(model, fs::path(o->out).filename().string(), heldCm.get()));
      std::printf("wrote %s\n", o->card.c_str());
    }
  });
}

void registerPredict(CLI::App& app) {
  struct Options {
    std::string model, recording, out, frames;
    bool noPosteriors = false, overwrite = false, quiet = false, mpi = false;
    int threads = 0;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("predict", "Segment a recording with a trained model");
  cmd->footer(
      "Writes, per frame NNNNNN: labels/NNNNNN.png (indexed PNG: pixel value = class id, palette = class colours),\n"
      "posteriors/NNNNNN.npy (float32 H x W x C, channel order in classes.json) and entropy/NNNNNN.npy (float32\n"
      "H x W, bits; NaN where depth is invalid). The output folder appears only when every frame is done.");
  cmd->add_option("model", o->model, "Model file from tofcli train")->required()->check(CLI::ExistingFile);
  cmd->add_option("recording", o->recording, "Recording folder")->required();
  cmd->add_option("-o,--out", o->out, "Output folder")->required();
  cmd->add_option("--frames", o->frames, "Frames, e.g. 0-9 (default: all)");
  cmd->add_flag("--no-posteriors", o->noPosteriors, "Write labels and entropy only");
  cmd->add_flag("--overwrite", o->overwrite, "Replace an existing output folder");
  cmd->add_flag("-q,--quiet", o->quiet, "No progress on stderr");
  cmd->add_flag("--mpi", o->mpi, "Split the frames across the processes of an MPI launch (mpirun -np N, srun)");
  addThreadsOption(cmd, o->threads);
  cmd->callback([o] {
    ThreadLimit limit(o->threads);
    if (o->mpi) return predictMpi({o->model, o->recording, o->out, o->frames, !o->noPosteriors, o->overwrite, o->quiet});
    const tof::forest::PixelModel model = tof::forest::readPixelModel(o->model);
    if (fs::exists(o->out) && !o->overwrite) throw tof::WriteError(o->out, "exists; pass --overwrite to replace it");
    checkWritable(fs::absolute(o->out).string());
    const tof::io::RecordingReader reader(o->recording);
    tof::JobControl job;
    job.progress = stderrProgress(o->quiet);
    std::vector<int> frames = parseFrameList(o->frames);
    if (frames.empty())
      for (int i = 0; i < reader.frameCount(); ++i) frames.push_back(i);
    tof::forest::BatchPredictOptions options;
    options.frames = frames;
    options.posteriors = !o->noPosteriors;
    options.overwrite = o->overwrite;
    options.modelName = o->model;
    const tof::forest::BatchPredictResult r = tof::forest::predictRecording(model, reader, o->out, options, job);
    std::printf("segmented %d frames into %s (forest %.1f ms per frame)\n", r.frames, o->out.c_str(), r.forestMsPerFrame);
  });
}

void registerEvaluate(CLI::App& app) {
  struct Options {
    std::string model, frames, json, csv;
    std::vector<std::string> inputs;
    int threads = 0;
    bool quiet = false, mpi = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("evaluate", "Accuracy of a model on labelled recordings or projects");
  cmd->footer("Prints global and class-average accuracy with and without background, per-class accuracy and IoU,\n"
              "and the confusion matrix, over every labelled pixel with valid depth.");
  cmd->add_option("model", o->model, "Model file")->required()->check(CLI::ExistingFile);
  cmd->add_option("inputs", o->inputs, "Recording (ground truth) or project (painted labels) folders")->required();
  cmd->add_option("--frames", o->frames, "Frames, e.g. 0-9 (default: all)");
  cmd->add_option("--json", o->json, "Also write the figures as JSON");
  cmd->add_option("--csv", o->csv, "Also write the confusion matrix as CSV");
  cmd->add_flag("-q,--quiet", o->quiet, "No progress on stderr");
  cmd->add_flag("--mpi", o->mpi, "Split the frames across the processes of an MPI launch (mpirun -np N, srun)");
  addThreadsOption(cmd, o->threads);
  cmd->callback([o] {
    ThreadLimit limit(o->threads);
    if (o->mpi) return evaluateMpi({o->model, o->frames, o->json, o->csv, o->inputs, o->quiet});
    const tof::forest::PixelModel model = tof::forest::readPixelModel(o->model);
    for (const auto& p : {o->json, o->csv})
      if (!p.empty()) checkWritable(p);
    tof::JobControl job;
    job.progress = stderrProgress(o->quiet);
    const auto data = loadAll(o->inputs, parseFrameList(o->frames), tof::forest::predictionSpec(model), model.preprocess, job);
    const auto cm = tof::forest::confusionOn(model, data.features, data.labels);
    const auto m = tof::evaluation::computeMetrics(cm);
    std::printf("%zu frames\n%s", data.features.size(), tof::evaluation::formatMetrics(cm, m).c_str());
    if (!o->json.empty()) tof::evaluation::writeMetricsJson(o->json, cm, m);
    if (!o->csv.empty()) tof::evaluation::writeConfusionCsv(o->csv, cm);
  });
}

void registerFeatures(CLI::App& app) {
  struct Options {
    std::string recording, out, frames;
    SettingsOptions settings;
    bool allPixels = false, quiet = false;
    int threads = 0;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("features", "Dump the per-pixel feature matrix of frames as .npy for outside tools");
  cmd->footer(
      "Writes features.npy (float32, one row per pixel of the subsampling grid, one column per node function of\n"
      "the pool; NaN where a query falls off the data), labels.npy (int32 class ids, 0 unlabelled), frame.npy,\n"
      "x.npy, y.npy (int32, where each row comes from) and columns.json (what each column computes).");
  cmd->add_option("recording", o->recording, "Recording folder")->required();
  cmd->add_option("-o,--out", o->out, "Output folder (created)")->required();
  cmd->add_option("--frames", o->frames, "Frames, e.g. 0-9 (default: all)");
  cmd->add_flag("--all-pixels", o->allPixels, "Every grid pixel with valid depth, not only labelled ones");
  o->settings.add(cmd, /*forest=*/false);
  cmd->add_flag("-q,--quiet", o->quiet, "No progress on stderr");
  addThreadsOption(cmd, o->threads);
  cmd->callback([o] {
    ThreadLimit limit(o->threads);
    const TrainingSettings s = o->settings.resolve();
    const tof::io::RecordingReader reader(o->recording);
    tof::JobControl job;
    job.progress = stderrProgress(o->quiet);
    const auto p = tof::features::prepareRecording(reader, parseFrameList(o->frames), s.features, s.preprocess, job);
    std::vector<cv::Mat> labels = p.groundTruth;
    for (auto& l : labels)
      if (l.empty()) l = cv::Mat::zeros(reader.rig().tof.height(), reader.rig().tof.width(), CV_16UC1);
    const tof::features::PixelSet pixels =
        tof::features::gridPixels(p.features, s.features.subsampling, o->allPixels ? nullptr : &labels);
    if (pixels.size() == 0)
      throw tof::InvalidArgumentError("no " + std::string(o->allPixels ? "valid" : "labelled") +
                                      " pixel in the chosen frames (use --all-pixels for unlabelled recordings)");
    const auto pool = tof::features::drawPool(s.features);
    const cv::Mat m = tof::features::featureMatrix(pool, p.features, pixels, job);
    fs::create_directories(o->out);
    std::vector<std::int32_t> lab, frame, xs, ys;
    for (size_t i = 0; i < pixels.size(); ++i) {
      lab.push_back(labels[static_cast<size_t>(pixels.frame[i])].at<std::uint16_t>(pixels.y[i], pixels.x[i]));
      frame.push_back(p.index[static_cast<size_t>(pixels.frame[i])]);
      xs.push_back(pixels.x[i]);
      ys.push_back(pixels.y[i]);
    }
    const fs::path out(o->out);
    tof::io::writeNpy((out / "features.npy").string(), m);
    tof::io::writeNpy((out / "labels.npy").string(), lab);
    tof::io::writeNpy((out / "frame.npy").string(), frame);
    tof::io::writeNpy((out / "x.npy").string(), xs);
    tof::io::writeNpy((out / "y.npy").string(), ys);
    nlohmann::json cols = nlohmann::json::array();
    for (const auto& f : pool) cols.push_back(tof::features::describe(f));
    tof::serial::writeFileAtomic((out / "columns.json").string(),
                                 nlohmann::json({{"features", s.features.describe()}, {"columns", cols}}).dump(1) + "\n");
    std::printf("%d pixels x %d node functions (%s) -> %s\n", m.rows, m.cols, s.features.describe().c_str(), o->out.c_str());
  });
}

}  // namespace

void registerForestCommands(CLI::App& app) {
  registerTrain(app);
  registerPredict(app);
  registerEvaluate(app);
  registerFeatures(app);
}

}  // namespace tofcli
