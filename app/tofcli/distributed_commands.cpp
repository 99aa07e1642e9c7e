// tofcli train / predict / evaluate --mpi: frames split across the processes of an MPI launch by
// contiguous blocks (process r of N takes frames [F r / N, F (r + 1) / N) of the F in order), every
// step that can fail on one process checked on all of them (distributed::agree) so that all end
// with one message, printed by rank 0, and a failure inside a collective ending every process
// (MPI_Abort). Rank 0 alone writes and prints progress.
#include "app/tofcli/distributed_commands.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "app/tofcli/cli_common.h"
#include "app/tofcli/version.h"
#include "core/distributed/collective_batch.h"
#include "core/distributed/communicator.h"
#include "core/error/errors.h"
#include "core/evaluation/metrics.h"
#include "core/features/recording_features.h"
#include "core/forest/batch_predict.h"
#include "core/forest/model_card.h"
#include "core/forest/sharded_training.h"
#include "core/io/recording.h"
#include "core/project/project.h"
#include "core/serial/atomic_file.h"
#include "core/serial/digest.h"
#ifdef TOF_HAVE_MPI
#include "core/distributed/mpi_communicator.h"
#endif

namespace tofcli {
namespace {

namespace fs = std::filesystem;
namespace dist = tof::distributed;

dist::Communicator& world(const std::string& what) {
#ifdef TOF_HAVE_MPI
  return dist::mpiWorld(what);
#else
  throw tof::InvalidArgumentError(what + ": this tofcli was built without MPI (CMake option TOF_WITH_MPI; Debian: libopenmpi-dev)");
#endif
}

std::string readWhole(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return {};
  std::string s;
  char buf[1 << 16];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) s.append(buf, n);
  std::fclose(f);
  return s;
}

/// Runs `body` on every process. A SharedFailure (every process knows it) is reported by rank 0
/// as tofcli reports errors, the others exit 1 quietly; any other failure is this process's
/// alone while the others may wait in a collective: it ends them all, with its message.
void collectively(dist::Communicator& comm, const std::string& command, const std::function<void()>& body) {
  try {
    // Every process must run the same program with the same arguments: a digest of the
    // executable and the command line, compared at the start.
    const std::string exe = readWhole("/proc/self/exe"), args = readWhole("/proc/self/cmdline");
    const std::uint64_t mine = tof::serial::xxh3(args.data(), args.size(), tof::serial::xxh3(exe.data(), exe.size()));
    const std::vector<std::int64_t> all = comm.allgather(static_cast<std::int64_t>(mine));
    std::exception_ptr differs;
    for (int r = 1; r < comm.size(); ++r)
      if (all[static_cast<size_t>(r)] != all[0] && comm.rank() == r)
        differs = std::make_exception_ptr(tof::InvalidArgumentError(
            "started with another program or command line than process 0 (the digest of tofcli and its arguments differs): "
            "start every process with the same tofcli build and the same arguments"));
    dist::agree(comm, differs);
    body();
  } catch (const dist::SharedFailure& e) {
    if (comm.rank() == 0) throw tof::Error(command + ": " + e.what());
    std::fflush(stdout);
    std::exit(1);
  } catch (const std::exception& e) {
    comm.abort("error: " + command + ": process " + std::to_string(comm.rank()) + " of " + std::to_string(comm.size()) + ": " +
                   e.what(),
               1);
  }
}

/// [first, last) of `count` items for this process.
std::pair<size_t, size_t> blockOf(const dist::Communicator& comm, size_t count) {
  const auto r = static_cast<size_t>(comm.rank()), n = static_cast<size_t>(comm.size());
  return {count * r / n, count * (r + 1) / n};
}

/// One labelled frame of the inputs, in the order prepareLabelled reads them.
struct Unit {
  std::string recording;   ///< folder
  int frame = 0;
  std::string projectFolder, recordingId;  ///< painted labels of a project; empty: ground truth
};
struct Plan {
  std::vector<Unit> units;
  tof::labels::ClassTable classes;
  std::vector<std::string> sources;
};

/// What loadAll (forest_commands.cpp) would read from `inputs`, without reading a frame: the
/// frames, the class table and the sources named as prepareLabelled names them.
Plan planLabelled(const std::vector<std::string>& inputs, const std::vector<int>& frames) {
  tof::features::LabelledFrames merged;
  Plan plan;
  for (const std::string& in : inputs) {
    tof::features::LabelledFrames one;
    if (tof::features::isProjectInput(in)) {
      const tof::project::Project project = tof::project::loadProject(in);
      one.classes = project.classes;
      size_t before = plan.units.size();
      for (const tof::project::ProjectRecording& r : project.recordings) {
        const tof::io::RecordingReader reader(project.recordingPath(r));
        std::vector<int> chosen, candidates = frames;
        if (candidates.empty())
          for (int i = 0; i < reader.frameCount(); ++i) candidates.push_back(i);
        for (int i : candidates) {
          if (i < 0 || i >= reader.frameCount()) continue;
          const cv::Mat l = tof::project::loadLabels(project, r.id, i, reader.rig().tof.width(), reader.rig().tof.height());
          if (cv::countNonZero(l) == 0) continue;
          chosen.push_back(i);
          plan.units.push_back({reader.folder(), i, in, r.id});
        }
        if (!chosen.empty())
          one.sources.push_back(reader.folder() + " frames " + tof::features::describeFrames(chosen) + " (painted labels)");
      }
      if (plan.units.size() == before)
        throw tof::InvalidArgumentError("project " + in + " has no painted labels" +
                                        (frames.empty() ? std::string() : " in frames " + tof::features::describeFrames(frames)));
    } else {
      const tof::io::RecordingReader reader(in);
      std::vector<int> chosen = frames;
      if (chosen.empty())
        for (int i = 0; i < reader.frameCount(); ++i) chosen.push_back(i);
      for (int i : chosen) {
        if (i < 0 || i >= reader.frameCount())
          throw tof::InvalidArgumentError("frame " + std::to_string(i) + " is outside " + reader.folder() + " (" +
                                          std::to_string(reader.frameCount()) + " frames)");
        plan.units.push_back({reader.folder(), i, {}, {}});
      }
      one.classes = reader.info().classes;
      one.sources.push_back(reader.folder() + " frames " + tof::features::describeFrames(chosen) + " (ground truth)");
    }
    tof::features::appendLabelled(merged, std::move(one));
  }
  plan.classes = merged.classes;
  plan.sources = merged.sources;
  return plan;
}

/// Reads and prepares `units` (consecutive frames of one recording together), with their labels.
tof::features::LabelledFrames prepareUnits(const std::vector<Unit>& units, const tof::labels::ClassTable& classes,
                                           const tof::features::FeatureSpec& spec, const tof::preprocess::PreprocessSettings& pre,
                                           const tof::JobControl& job) {
  tof::features::LabelledFrames out;
  out.classes = classes;
  for (size_t a = 0; a < units.size();) {
    size_t b = a;
    std::vector<int> frames;
    while (b < units.size() && units[b].recording == units[a].recording && units[b].projectFolder == units[a].projectFolder)
      frames.push_back(units[b++].frame);
    const tof::io::RecordingReader reader(units[a].recording);
    tof::features::PreparedFrames p = tof::features::prepareRecording(reader, frames, spec, pre, job);
    if (units[a].projectFolder.empty()) {
      for (size_t k = 0; k < frames.size(); ++k)
        if (p.groundTruth[k].empty())
          throw tof::InvalidArgumentError("frame " + std::to_string(frames[k]) + " of " + units[a].recording +
                                          " has no ground truth; paint labels in a project to train on it");
      for (auto& l : p.groundTruth) out.labels.push_back(std::move(l));
    } else {
      const tof::project::Project project = tof::project::loadProject(units[a].projectFolder);
      for (int i : frames)
        out.labels.push_back(tof::project::loadLabels(project, units[a].recordingId, i, reader.rig().tof.width(), reader.rig().tof.height()));
    }
    for (auto& f : p.features) out.features.push_back(std::move(f));
    a = b;
  }
  return out;
}

/// The confusion matrices of all processes summed (counts and skipped pixels, exactly).
tof::evaluation::ConfusionMatrix reduceConfusion(dist::Communicator& comm, const tof::evaluation::ConfusionMatrix& local) {
  const int n = local.size();
  std::vector<std::int64_t> counts(static_cast<size_t>(n * n + 1));
  for (int t = 0; t < n; ++t)
    for (int p = 0; p < n; ++p) counts[static_cast<size_t>(t * n + p)] = local.at(t, p);
  counts.back() = local.skipped();
  comm.allreduceSum(counts.data(), counts.size());
  tof::evaluation::ConfusionMatrix all(local.classes());
  for (int t = 0; t < n; ++t)
    for (int p = 0; p < n; ++p)
      if (counts[static_cast<size_t>(t * n + p)]) all.add(t, p, static_cast<long>(counts[static_cast<size_t>(t * n + p)]));
  if (counts.back() > 0) {
    // ConfusionMatrix counts skipped pixels only from images: a row of truth pixels of an id
    // outside the table, predicted as one inside it.
    std::uint16_t outside = 1;
    while (local.classes().find(outside)) ++outside;
    const cv::Mat truth(1, static_cast<int>(counts.back()), CV_16UC1, cv::Scalar(outside));
    const cv::Mat predicted(1, static_cast<int>(counts.back()), CV_16UC1, cv::Scalar(local.classes().classes()[0].id));
    all.add(truth, predicted);
  }
  return all;
}

tof::ProgressSink rootProgress(const dist::Communicator& comm, bool quiet) { return stderrProgress(quiet || comm.rank() != 0); }

}  // namespace

void applySourceDateEpoch(tof::forest::Provenance& p) {
  const char* epoch = std::getenv("SOURCE_DATE_EPOCH");
  if (!epoch || !*epoch) return;
  char* end = nullptr;
  const long long t = std::strtoll(epoch, &end, 10);
  if (*end != '\0' || t < 0) throw tof::InvalidArgumentError("SOURCE_DATE_EPOCH is seconds since 1970, not '" + std::string(epoch) + "'");
  const std::time_t tt = static_cast<std::time_t>(t);
  std::tm tm{};
  gmtime_r(&tt, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  p.createdUtc = buf;
  p.trainingSeconds = 0;
}

void trainMpi(const TrainRequest& r) {
  dist::Communicator& comm = world("tofcli train --mpi");
  dist::BatchMode mode;
  mode.combine = r.collectives != "per-node";
  mode.reduceScatter = r.collectives == "reduce-scatter";
  dist::setBatchMode(mode);
  collectively(comm, "tofcli train --mpi", [&] {
    const auto start = std::chrono::steady_clock::now();
    const tof::forest::TrainingSettings& s = r.settings;
    const bool root = comm.rank() == 0;
    tof::JobControl job;
    job.progress = rootProgress(comm, r.quiet);
    Plan plan;
    std::vector<Unit> train, held;
    std::exception_ptr failed;
    try {
      if (root) {
        checkWritable(r.out);
        if (!r.card.empty()) checkWritable(r.card);
      }
      plan = planLabelled(r.inputs, parseFrameList(r.frames));
      if (!r.classes.empty()) tof::features::checkClassList(plan.classes, r.classes);
      for (size_t i = 0; i < plan.units.size(); ++i)
        (r.holdoutEvery > 0 && static_cast<int>(i) % r.holdoutEvery == r.holdoutEvery - 1 ? held : train).push_back(plan.units[i]);
      if (r.holdoutEvery > 0 && train.empty())
        throw tof::InvalidArgumentError("holding out every " + std::to_string(r.holdoutEvery) + " frame leaves no frame to train on");
      if (r.treeGroups < 1 || r.treeGroups > comm.size() || r.treeGroups > s.forest.trees)
        throw tof::InvalidArgumentError("--tree-groups " + std::to_string(r.treeGroups) + ": at most one group per process (" +
                                        std::to_string(comm.size()) + ") and per tree (" + std::to_string(s.forest.trees) + ")");
      const size_t perGroup = static_cast<size_t>((comm.size() + r.treeGroups - 1) / r.treeGroups);  // the largest group
      if (train.size() < perGroup)
        throw tof::InvalidArgumentError(std::to_string(train.size()) + " training frame(s) for " + std::to_string(perGroup) +
                                        " processes" + (r.treeGroups > 1 ? " a group" : std::string()) +
                                        ": each process trains on whole frames; start at most " + std::to_string(train.size()) +
                                        (r.treeGroups > 1 ? " a group" : " (mpirun -np " + std::to_string(train.size()) + ")"));
    } catch (...) {
      failed = std::current_exception();
    }
    dist::agree(comm, failed);
    // Groups: processes r G / N, contiguous (neighbours share a node), each a world of its own
    // that holds all the frames; group g grows trees g, g + G, ...
    const int groupIndex = comm.rank() * r.treeGroups / comm.size();
    std::unique_ptr<dist::Communicator> split;
    if (r.treeGroups > 1) split = comm.split(groupIndex, comm.rank());
    dist::Communicator& group = split ? *split : comm;
    const tof::forest::TreeGroups groups{&comm, groupIndex, r.treeGroups};
    if (root && !r.quiet)
      std::fprintf(stderr, "tofcli train --mpi: %zu training frame(s) on %d processes%s (%zu to %zu a process)\n", train.size(),
                   comm.size(), r.treeGroups > 1 ? (" in " + std::to_string(r.treeGroups) + " groups").c_str() : "",
                   train.size() / static_cast<size_t>(group.size()),
                   (train.size() + static_cast<size_t>(group.size()) - 1) / static_cast<size_t>(group.size()));

    // This process's frames, read and prepared here only.
    tof::features::LabelledFrames mine, mineHeld;
    try {
      const auto [a, b] = blockOf(group, train.size());
      mine = prepareUnits({train.begin() + static_cast<long>(a), train.begin() + static_cast<long>(b)}, plan.classes, s.features,
                          s.preprocess, job);
      const auto [ha, hb] = blockOf(comm, held.size());
      mineHeld = prepareUnits({held.begin() + static_cast<long>(ha), held.begin() + static_cast<long>(hb)}, plan.classes, s.features,
                              s.preprocess, tof::JobControl{});
      if (!r.classes.empty()) {
        tof::features::restrictToClasses(mine, r.classes, s.features.subsampling, false);
        if (!mineHeld.features.empty()) tof::features::restrictToClasses(mineHeld, r.classes, s.features.subsampling, false);
      }
    } catch (...) {
      failed = std::current_exception();
    }
    dist::agree(comm, failed);
    if (!r.classes.empty()) {  // each named class has examples on some process (restrictToClasses' check, over all)
      const tof::features::PixelSet px = tof::features::gridPixels(mine.features, s.features.subsampling, &mine.labels);
      std::vector<std::int64_t> count(mine.classes.size(), 0);
      for (size_t i = 0; i < px.size(); ++i) {
        const std::uint16_t id = mine.labels[static_cast<size_t>(px.frame[i])].at<std::uint16_t>(px.y[i], px.x[i]);
        for (size_t c = 0; c < mine.classes.size(); ++c) count[c] += mine.classes.classes()[c].id == id;
      }
      group.allreduceSum(count.data(), count.size());
      for (size_t c = 0; c < count.size(); ++c)
        if (count[c] == 0)
          throw dist::SharedFailure(0, "class '" + mine.classes.classes()[c].name +
                                           "' has no labelled pixel with valid depth in the training frames");
    }
    const double prepared = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const dist::Traffic before = group.traffic();
    const auto trainStart = std::chrono::steady_clock::now();
    tof::forest::PixelModel model = tof::forest::trainPixelModelSharded(mine.features, mine.labels, mine.classes, s.features,
                                                                        s.preprocess, s.forest, group, job, groups);
    // What the training cost (figures for docs/scale-out.md): each process's time preparing its
    // frames and training, and what went through the collectives, by tree level.
    std::vector<double> times(4 * static_cast<size_t>(comm.size()), 0.0);
    const auto me = 4 * static_cast<size_t>(comm.rank());
    times[me] = prepared;
    times[me + 1] = std::chrono::duration<double>(std::chrono::steady_clock::now() - trainStart).count();
    times[me + 2] = static_cast<double>(std::clock()) / CLOCKS_PER_SEC;  // the process's CPU time
    times[me + 3] = group.traffic().cpuSeconds + (split ? comm.traffic().cpuSeconds : 0);  // of which inside collectives
    comm.allreduceSum(times.data(), times.size());
    if (root && !r.quiet) {
      const dist::Traffic& t = group.traffic();  // rank 0's group
      std::string perProcess;
      for (int p = 0; p < comm.size(); ++p) {
        char buf[128];
        const auto at = 4 * static_cast<size_t>(p);
        std::snprintf(buf, sizeof buf, "%s%.2f + %.2f (CPU %.2f, %.2f of it in collectives)", p ? ", " : "", times[at], times[at + 1],
                      times[at + 2], times[at + 3]);
        perProcess += buf;
      }
      std::fprintf(stderr, "tofcli train --mpi: wall seconds preparing frames + training (process CPU seconds), by process: %s\n", perProcess.c_str());
      std::fprintf(stderr,
                   "tofcli train --mpi: training%s: %ld collectives, %.3f MB sent by rank 0, %.2f s inside them (transfer and waiting)\n",
                   split ? " (rank 0's group)" : "", t.calls - before.calls, static_cast<double>(t.bytes - before.bytes) / 1e6, t.seconds - before.seconds);
      for (size_t l = 0; l < t.bytesByLevel.size(); ++l)
        std::fprintf(stderr, "tofcli train --mpi: tree level %zu: %ld collectives, %.3f MB\n", l, t.callsByLevel[l],
                     static_cast<double>(t.bytesByLevel[l]) / 1e6);
    }
    model.provenance.software = softwareVersion("train");
    model.provenance.sources = plan.sources;
    model.provenance.trainingSeconds += prepared;
    applySourceDateEpoch(model.provenance);
    std::unique_ptr<tof::evaluation::ConfusionMatrix> heldCm;
    if (!held.empty()) {
      const auto cm = reduceConfusion(comm, tof::forest::confusionOn(model, mineHeld.features, mineHeld.labels));
      heldCm = std::make_unique<tof::evaluation::ConfusionMatrix>(cm);
      const auto m = tof::evaluation::computeMetrics(cm);
      model.provenance.heldOut = {{"frames", static_cast<double>(held.size())},
                                  {"globalAccuracy", m.globalAccuracy},
                                  {"averageAccuracy", m.averageAccuracy},
                                  {"globalAccuracyNoBackground", m.globalAccuracyNoBackground},
                                  {"averageAccuracyNoBackground", m.averageAccuracyNoBackground},
                                  {"meanIou", m.meanIou}};
    }
    try {
      if (root) {
        std::printf("trained %d trees on %ld pixels of %d frames, %d classes, %zu node functions used, %.1f s (%d processes)\n",
                    s.forest.trees, model.provenance.trainingPixels, model.provenance.trainingFrames, model.classCount(),
                    model.functions.size(), model.provenance.trainingSeconds, comm.size());
        if (heldCm)
          std::printf("held out (%zu frames):\n%s", held.size(),
                      tof::evaluation::formatMetrics(*heldCm, tof::evaluation::computeMetrics(*heldCm)).c_str());
        tof::forest::writePixelModel(model, r.out);
        std::printf("wrote %s\n", r.out.c_str());
        if (!r.card.empty()) {
          tof::serial::writeFileAtomic(r.card, tof::forest::modelCardMarkdown(model, fs::path(r.out).filename().string(), heldCm.get()));
          std::printf("wrote %s\n", r.card.c_str());
        }
        std::fflush(stdout);
      }
    } catch (...) {
      failed = std::current_exception();
    }
    dist::agree(comm, failed);
  });
}

void evaluateMpi(const EvaluateRequest& r) {
  dist::Communicator& comm = world("tofcli evaluate --mpi");
  collectively(comm, "tofcli evaluate --mpi", [&] {
    tof::JobControl job;
    job.progress = rootProgress(comm, r.quiet);
    tof::forest::PixelModel model;
    Plan plan;
    std::exception_ptr failed;
    try {
      model = tof::forest::readPixelModel(r.model);
      if (comm.rank() == 0)
        for (const auto& p : {r.json, r.csv})
          if (!p.empty()) checkWritable(p);
      plan = planLabelled(r.inputs, parseFrameList(r.frames));
    } catch (...) {
      failed = std::current_exception();
    }
    dist::agree(comm, failed);
    tof::features::LabelledFrames mine;
    std::unique_ptr<tof::evaluation::ConfusionMatrix> local;
    try {
      const auto [a, b] = blockOf(comm, plan.units.size());
      mine = prepareUnits({plan.units.begin() + static_cast<long>(a), plan.units.begin() + static_cast<long>(b)}, plan.classes,
                          tof::forest::predictionSpec(model), model.preprocess, job);
      local = std::make_unique<tof::evaluation::ConfusionMatrix>(tof::forest::confusionOn(model, mine.features, mine.labels));
    } catch (...) {
      failed = std::current_exception();
    }
    dist::agree(comm, failed);
    const auto cm = reduceConfusion(comm, *local);
    try {
      if (comm.rank() == 0) {
        const auto m = tof::evaluation::computeMetrics(cm);
        std::printf("%zu frames\n%s", plan.units.size(), tof::evaluation::formatMetrics(cm, m).c_str());
        if (!r.json.empty()) tof::evaluation::writeMetricsJson(r.json, cm, m);
        if (!r.csv.empty()) tof::evaluation::writeConfusionCsv(r.csv, cm);
        std::fflush(stdout);
      }
    } catch (...) {
      failed = std::current_exception();
    }
    dist::agree(comm, failed);
  });
}

void predictMpi(const PredictRequest& r) {
  dist::Communicator& comm = world("tofcli predict --mpi");
  collectively(comm, "tofcli predict --mpi", [&] {
    tof::JobControl job;
    job.progress = rootProgress(comm, r.quiet);
    const fs::path out = fs::absolute(r.out);
    // Each process writes its frames into its own folder inside one staging folder; rank 0 then
    // gathers them into the layout one process writes and moves it into place.
    const fs::path staging = out.parent_path() / ("." + out.filename().string() + ".mpi-partial");
    tof::forest::PixelModel model;
    std::unique_ptr<tof::io::RecordingReader> reader;
    std::vector<int> frames;
    std::exception_ptr failed;
    try {
      model = tof::forest::readPixelModel(r.model);
      if (fs::exists(out) && !r.overwrite) throw tof::WriteError(r.out, "exists; pass --overwrite to replace it");
      if (comm.rank() == 0) checkWritable(out.string());
      reader = std::make_unique<tof::io::RecordingReader>(r.recording);
      frames = parseFrameList(r.frames);
      if (frames.empty())
        for (int i = 0; i < reader->frameCount(); ++i) frames.push_back(i);
      for (int f : frames) (void)reader->indexEntry(f);
      if (frames.size() < static_cast<size_t>(comm.size()))
        throw tof::InvalidArgumentError(std::to_string(frames.size()) + " frame(s) for " + std::to_string(comm.size()) +
                                        " processes: start at most " + std::to_string(frames.size()));
      if (comm.rank() == 0) {
        std::error_code ec;
        fs::remove_all(staging, ec);
        fs::create_directories(staging, ec);
        if (ec) throw tof::WriteError(staging.string(), "cannot create folder: " + ec.message());
      }
    } catch (...) {
      failed = std::current_exception();
    }
    // Rank 0 removes the staging folder however this ends (moved into place, it is gone already).
    struct RemoveStaging {
      fs::path path;
      ~RemoveStaging() {
        std::error_code ec;
        if (!path.empty()) fs::remove_all(path, ec);
      }
    } removeStaging{comm.rank() == 0 && !failed ? staging : fs::path()};
    dist::agree(comm, failed);
    tof::forest::BatchPredictResult mine;
    try {
      const auto [a, b] = blockOf(comm, frames.size());
      tof::forest::BatchPredictOptions options;
      options.frames.assign(frames.begin() + static_cast<long>(a), frames.begin() + static_cast<long>(b));
      options.posteriors = r.posteriors;
      options.modelName = r.model;
      mine = tof::forest::predictRecording(model, *reader, (staging / ("rank-" + std::to_string(comm.rank()))).string(), options, job);
    } catch (...) {
      failed = std::current_exception();
    }
    dist::agree(comm, failed);
    double ms = mine.forestMsPerFrame * mine.frames;
    comm.allreduceSum(&ms, 1);
    try {
      if (comm.rank() == 0) {
        const fs::path whole = staging / "whole";
        for (const char* sub : {"labels", "posteriors", "entropy"}) fs::create_directories(whole / sub);
        for (int p = 0; p < comm.size(); ++p) {
          const fs::path part = staging / ("rank-" + std::to_string(p));
          for (const char* sub : {"labels", "posteriors", "entropy"})
            for (const auto& e : fs::directory_iterator(part / sub)) fs::rename(e.path(), whole / sub / e.path().filename());
        }
        // classes.json as one process writes it (batch_predict.cpp): every frame.
        nlohmann::json classes = nlohmann::json::array();
        for (const tof::labels::ClassInfo& c : model.classes.classes())
          classes.push_back({{"id", c.id}, {"name", c.name}, {"colour", {c.colour.r, c.colour.g, c.colour.b}}});
        tof::serial::writeFileAtomic((whole / "classes.json").string(),
                                     nlohmann::json({{"posteriorChannels", classes}, {"model", r.model}, {"recording", reader->folder()},
                                             {"frames", frames}})
                                     .dump(2) +
                                 "\n");
        if (fs::exists(out)) fs::remove_all(out);
        std::error_code ec;
        fs::rename(whole, out, ec);
        if (ec) throw tof::WriteError(r.out, "cannot move the predictions into place: " + ec.message());
        fs::remove_all(staging, ec);
        std::printf("segmented %zu frames into %s (forest %.1f ms per frame, %d processes)\n", frames.size(), r.out.c_str(),
                    ms / static_cast<double>(frames.size()), comm.size());
        std::fflush(stdout);
      }
    } catch (...) {
      failed = std::current_exception();
    }
    dist::agree(comm, failed);
  });
}

}  // namespace tofcli
