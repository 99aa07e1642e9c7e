#pragma once
// Shared pieces of tofcli's subcommands.
#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "core/calib/checkerboard.h"
#include "core/task/progress.h"

namespace tofcli {

/// Progress on stderr as one self-overwriting line (plain lines when stderr is not a terminal).
tof::ProgressSink stderrProgress(bool quiet);

/// Parses --board (inner corners "COLSxROWS") and --square (mm) into a validated board spec.
tof::calib::CheckerboardSpec parseBoard(const std::string& board, double squareMm);

/// Parses a frame list like "0-9,15,20-22" (empty: all frames).
std::vector<int> parseFrameList(const std::string& text);

/// Fails early, before any work, if `path` cannot be created: its folder must exist and be
/// writable (WriteError naming the path).
void checkWritable(const std::string& path);

/// Adds --threads to a subcommand; the value limits TBB's worker count when the command runs.
void addThreadsOption(CLI::App* cmd, int& threads);

/// Holds TBB's thread limit while a command runs (0: all cores).
class ThreadLimit {
 public:
  explicit ThreadLimit(int threads);
  ~ThreadLimit();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

void registerSynth(CLI::App& app);
void registerRecordingCommands(CLI::App& app);
void registerImport(CLI::App& app);
void registerExport(CLI::App& app);
void registerLabels(CLI::App& app);  // a project's painted labels as indexed PNGs
void registerProject(CLI::App& app);  // new, add, remove, relocate, list
void registerModels(CLI::App& app);   // a project's models/ folder: list, --export N FILE
void registerModelInfo(CLI::App& app);  // model-info: what a model's forest uses (model_info_command.cpp)
void registerDemo(CLI::App& app);
void registerCalibrate(CLI::App& app);
void registerApplyRig(CLI::App& app);
void registerDepthCheck(CLI::App& app);
void registerForestBench(CLI::App& app);
void registerForestCommands(CLI::App& app);
void registerSweep(CLI::App& app);  // sweep: one forest per parameter setting (sweep_command.cpp)
void registerBench(CLI::App& app);
void registerExperiment(CLI::App& app);  // train, predict, evaluate, features
void registerObjects(CLI::App& app);     // objects segment (whole objects on a table)
/// objects describe / train / crossval / predict (objects_model_commands.cpp), under `objects`.
void registerObjectModelCommands(CLI::App* objects);
void registerObjectTrackCommand(CLI::App* objects);  // objects track (objects_track_command.cpp)

}  // namespace tofcli
