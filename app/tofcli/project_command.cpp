// tofcli project: make a project, add and remove recordings, list what it holds (the same
// functions as the workbench's File > New Project, Add Recording and Remove Recording).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "app/tofcli/cli_common.h"
#include "core/error/errors.h"
#include "core/io/recording.h"
#include "core/project/project.h"
#include "core/project/project_lock.h"
#include "core/session/project_session.h"
#include "core/project/project_setup.h"

namespace tofcli {
namespace {

std::vector<std::string> splitNames(const std::string& text) {
  std::vector<std::string> names;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ',')) names.push_back(item);
  if (!text.empty() && text.back() == ',') names.push_back("");
  return names;
}

std::string presetHelp() {
  std::string h = "Class preset when --classes is not given:";
  for (const auto& p : tof::project::classPresets()) h += "\n  " + p.id + ": " + p.description;
  return h;
}

void list(const std::string& folder) {
  const tof::project::Project p = tof::project::loadProject(folder);
  std::printf("project '%s' in %s\n", p.name.c_str(), folder.c_str());
  std::printf("classes (%zu):", p.classes.size());
  for (const auto& c : p.classes.classes()) std::printf(" %u=%s", static_cast<unsigned>(c.id), c.name.c_str());
  std::printf("\n");
  const auto status = tof::project::recordingStatus(p);
  std::printf("recordings (%zu):\n", status.size());
  int missing = 0;
  for (const auto& s : status) {
    if (s.found)
      std::printf("  %-20s %5d frames  %dx%d  %d labelled  %s\n", s.id.c_str(), s.frames, s.width, s.height,
                  s.labelledFrames, s.path.c_str());
    else
      std::printf("  %-20s MISSING: %s (%d labelled frames kept)\n", s.id.c_str(), s.problem.c_str(), s.labelledFrames), ++missing;
  }
  for (const auto& r : p.removedRecordings)
    std::printf("  (removed: %s, its labels kept in %s)\n", r.id.c_str(), tof::project::labelFolder(p, r.id).c_str());
  if (missing > 0)
    std::printf("%d recording(s) cannot be found: move them back, or point the project at them with\n"
                "  tofcli project relocate %s ID NEW_FOLDER\n",
                missing, folder.c_str());
}

}  // namespace

void registerProject(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("project", "Make a project and add or remove its recordings");
  cmd->require_subcommand(1);
  cmd->footer(
      "A project is a folder with project.json, its painted labels (labels/ID/) and trained models (models/);\n"
      "recordings are referred to by path (docs/projects.md). Examples:\n"
      "  tofcli project new mylabels --classes background,cup,bowl\n"
      "  tofcli project add mylabels recordings/kitchen recordings/office\n"
      "  tofcli project list mylabels");

  struct NewArgs {
    std::string folder, name, classes, preset = "seed";
  };
  auto n = std::make_shared<NewArgs>();
  CLI::App* create = cmd->add_subcommand("new", "Make a new project in an empty or new folder");
  create->add_option("folder", n->folder, "Project folder (new, or empty)")->required();
  create->add_option("--name", n->name, "Project name (default: the folder's name)");
  create->add_option("--classes", n->classes, "Class names to start with, comma-separated (\"background,cup,bowl\")");
  create->add_option("--preset", n->preset, presetHelp())->capture_default_str();
  create->callback([n] {
    const tof::labels::ClassTable classes = n->classes.empty() ? tof::project::classPreset(n->preset) : tof::project::classesFromNames(splitNames(n->classes));
    const tof::project::Project p = tof::project::createProject(n->folder, n->name, classes);
    std::printf("made project '%s' in %s with %zu classes\n", p.name.c_str(), n->folder.c_str(), p.classes.size());
  });

  struct AddArgs {
    std::string folder;
    std::vector<std::string> recordings;
  };
  auto a = std::make_shared<AddArgs>();
  CLI::App* add = cmd->add_subcommand("add", "Add recordings (folders with recording.json) to a project");
  add->add_option("folder", a->folder, "Project folder")->required();
  add->add_option("recordings", a->recordings, "Recording folders (tofcli import makes them from other formats)")->required();
  add->footer("Every recording is checked before the project changes; a recording removed earlier gets its labels back.");
  add->callback([a] {
    // Not while a workbench (or another tofcli) writes the project: ProjectInUseError names it.
    const auto lock = tof::project::lockProjectForWriting(a->folder, "tofcli project add");
    tof::project::InlineWriter writer;
    tof::session::ProjectSession session(tof::project::loadProject(a->folder), writer);
    const tof::project::Project& p = session.project();
    // Open them all first, and refuse one given twice, so that a bad list leaves the project as it was.
    std::set<std::string> seen;
    for (const auto& r : a->recordings) {
      (void)tof::io::RecordingReader(r);
      std::error_code ec;
      const std::string key = std::filesystem::weakly_canonical(std::filesystem::absolute(r), ec).string();
      if (!seen.insert(key).second) throw tof::InvalidArgumentError(r + " is given twice");
      for (const auto& have : p.recordings)
        if (std::filesystem::weakly_canonical(p.recordingPath(have), ec).string() == key)
          throw tof::InvalidArgumentError(r + " is already in the project (as '" + have.id + "'); nothing was added");
    }
    std::vector<std::string> ids;
    std::string done;
    try {
      for (const auto& r : a->recordings) {
        ids.push_back(session.addRecording(r));
        done += "  " + ids.back() + ": " + r + "\n";
      }
    } catch (const tof::Error& e) {
      if (!ids.empty()) std::printf("added before the error:\n%s", done.c_str());
      throw;
    }
    std::printf("added to '%s':\n%s", p.name.c_str(), done.c_str());
  });

  struct IdArgs {
    std::string folder, id, to;
  };
  auto r = std::make_shared<IdArgs>();
  CLI::App* remove = cmd->add_subcommand("remove", "Remove a recording from a project (its labels stay on disk)");
  remove->add_option("folder", r->folder, "Project folder")->required();
  remove->add_option("id", r->id, "Recording id (tofcli project list shows them)")->required();
  remove->callback([r] {
    const auto lock = tof::project::lockProjectForWriting(r->folder, "tofcli project remove");
    tof::project::InlineWriter writer;
    tof::session::ProjectSession session(tof::project::loadProject(r->folder), writer);
    session.removeRecording(r->id);
    const tof::project::Project& p = session.project();
    std::printf("removed '%s' from '%s'; its labels stay in %s until you delete them\n", r->id.c_str(), p.name.c_str(),
                tof::project::labelFolder(p, r->id).c_str());
  });

  auto m = std::make_shared<IdArgs>();
  CLI::App* relocate = cmd->add_subcommand("relocate", "Point a project at a recording that was moved");
  relocate->add_option("folder", m->folder, "Project folder")->required();
  relocate->add_option("id", m->id, "Recording id")->required();
  relocate->add_option("recording", m->to, "Where the recording is now")->required();
  relocate->callback([m] {
    const auto lock = tof::project::lockProjectForWriting(m->folder, "tofcli project relocate");
    tof::project::Project p = tof::project::loadProject(m->folder);
    tof::project::relocateRecording(p, m->id, m->to);
    std::printf("'%s' now reads %s\n", m->id.c_str(), m->to.c_str());
  });

  auto l = std::make_shared<std::string>();
  CLI::App* show = cmd->add_subcommand("list", "List a project's classes and recordings (and those that moved)");
  show->add_option("folder", *l, "Project folder")->required();
  show->callback([l] { list(*l); });
}

}  // namespace tofcli
