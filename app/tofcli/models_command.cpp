// tofcli models: the models a project keeps (its models/ folder: the project session's model
// history, as the workbench shows it), and a copy of one with its model card, as File > Export
// Model writes.
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/tofcli/cli_common.h"
#include "core/error/errors.h"
#include "core/forest/model_history.h"
#include "core/project/label_store.h"
#include "core/project/project.h"
#include "core/session/project_session.h"

namespace fs = std::filesystem;

namespace tofcli {
namespace {

std::string utcText(std::int64_t ms) {
  if (ms < 0) return "-";
  const std::time_t secs = static_cast<std::time_t>(ms / 1000);
  std::tm t{};
  ::gmtime_r(&secs, &t);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S", &t);
  return text;
}

std::string classNames(const tof::forest::PixelModel& m) {
  std::string names;
  for (const auto& c : m.classes.classes()) names += (names.empty() ? "" : ",") + c.name;
  return names;
}

/// The project in `folder` as the workbench opens it (its models are the session's history);
/// FileNotFoundError unless `folder` holds a project. Only read here: `writer` is never given anything.
std::unique_ptr<tof::session::ProjectSession> openProject(const std::string& folder, tof::project::LabelWriter& writer) {
  if (!fs::is_regular_file(tof::project::projectManifestPath(folder)))
    throw tof::FileNotFoundError(folder, "not a project (no project.json; tofcli project new makes one)");
  return std::make_unique<tof::session::ProjectSession>(tof::project::loadProject(folder), writer);
}

void list(const std::string& folder) {
  tof::project::InlineWriter writer;
  const auto session = openProject(folder, writer);
  const std::string& name = session->project().name;
  tof::forest::ModelHistory& history = session->models();
  const std::string models = tof::forest::ModelHistory::modelsFolder(folder);
  if (history.empty()) {
    std::printf("project '%s' has no models yet in %s (the workbench keeps every forest it trains there)\n", name.c_str(),
                models.c_str());
    return;
  }
  std::printf("project '%s': %d model(s) in %s, oldest first\n", name.c_str(), history.size(), models.c_str());
  std::printf("  %3s  %-34s  %-19s  %-5s  %s\n", "#", "file", "trained (UTC)", "kind", "classes: summary");
  for (int i = 0; i < history.size(); ++i) {
    const auto& e = history.entry(i);
    std::string what;
    std::string when = utcText(e.trainedMs);
    try {
      const auto m = history.model(i);
      what = classNames(*m) + ": " + tof::forest::modelSummary(*m);
      if (when == "-" && !m->provenance.createdUtc.empty()) when = m->provenance.createdUtc;
    } catch (const tof::Error& err) {
      what = std::string("UNREADABLE: ") + err.what();
    }
    std::printf("  %3d  %-34s  %-19s  %-5s  %s\n", i, fs::path(e.file).filename().string().c_str(), when.c_str(),
                e.live ? "live" : "train", what.c_str());
  }
}

int parseIndex(const std::string& text, const tof::forest::ModelHistory& history, const std::string& folder) {
  if (history.empty()) throw tof::InvalidArgumentError("project " + folder + " has no models to export yet");
  if (text == "last") return history.size() - 1;
  size_t used = 0;
  int index = -1;
  try {
    index = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || text[0] == '-' || text[0] == '+')
    throw tof::InvalidArgumentError("--export: '" + text + "' is not a model index (a number tofcli models " + folder +
                                    " lists, or last)");
  if (index >= history.size())
    throw tof::InvalidArgumentError("--export: project " + folder + " has no model " + text + ": it has " +
                                    std::to_string(history.size()) + " (0-" + std::to_string(history.size() - 1) +
                                    "; tofcli models " + folder + " lists them)");
  return index;
}

void exportModel(const std::string& folder, const std::string& indexText, const std::string& out, bool overwrite) {
  tof::project::InlineWriter writer;
  const auto session = openProject(folder, writer);
  tof::forest::ModelHistory& history = session->models();
  const int index = parseIndex(indexText, history, folder);
  const std::string card = out + ".md";
  for (const std::string& path : {out, card}) {
    if (fs::is_directory(path)) throw tof::WriteError(path, "is a folder; give a file name for the model");
    if (fs::exists(path) && !overwrite) throw tof::WriteError(path, "exists; pass --overwrite to replace it");
    checkWritable(path);
  }
  history.exportTo(index, out);
  std::printf("wrote model %d (%s) to %s and its model card to %s\n", index, history.entry(index).name.c_str(), out.c_str(),
              card.c_str());
}

}  // namespace

void registerModels(CLI::App& app) {
  struct Options {
    std::string project;
    std::vector<std::string> exportArgs;
    bool overwrite = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("models", "List the models a project keeps, or export one with its model card");
  cmd->footer(
      "The workbench keeps every forest it trains in PROJECT/models (Live mode only its newest 10), named by the\n"
      "time of training (UTC). The list shows, oldest first: index, file, time, kind (train or live), the classes\n"
      "and pixels trained on. --export N FILE writes model N (or the newest: last) to FILE and its Markdown\n"
      "model card to FILE.md, as File > Export Model does.\n"
      "Examples: tofcli models myproject\n"
      "          tofcli models myproject --export last cups.tofforest");
  cmd->add_option("project", o->project, "Project folder (with project.json)")->required();
  cmd->add_option("--export", o->exportArgs, "Write model N (index from the list, or last) to FILE, with FILE.md")
      ->expected(2)
      ->type_name("N FILE");
  cmd->add_flag("--overwrite", o->overwrite, "Replace FILE and FILE.md if they exist");
  cmd->callback([o] {
    if (o->exportArgs.empty())
      list(o->project);
    else
      exportModel(o->project, o->exportArgs[0], o->exportArgs[1], o->overwrite);
  });
}

}  // namespace tofcli
