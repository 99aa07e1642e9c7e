// tofcli labels: a project's painted labels for outside tools (indexed PNGs and classes.json),
// the same export as the workbench's File > Export Labels.
#include <cstdio>
#include <memory>
#include <string>

#include "app/tofcli/cli_common.h"
#include "core/error/errors.h"
#include "core/io/recording.h"
#include "core/project/label_export.h"
#include "core/project/project.h"
#include "core/session/project_session.h"

namespace tofcli {
namespace {

/// The session's recording `id` (empty: the only one); when there are several and none was named,
/// the session's message (which names them) with how to name one here.
const tof::project::ProjectRecording& chooseRecording(const tof::session::ProjectSession& session, const std::string& id) {
  try {
    return session.recording(id);
  } catch (const tof::InvalidArgumentError& e) {
    if (!id.empty() || session.project().recordings.size() < 2) throw;
    throw tof::InvalidArgumentError(std::string(e.what()) + "; choose one with --recording");
  }
}

}  // namespace

void registerLabels(CLI::App& app) {
  struct Options {
    std::string project, recording, out;
    bool overwrite = false, quiet = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("labels", "Export a project's painted labels as indexed PNGs with a class file");
  cmd->footer(
      "Writes DIR/labels/NNNNNN.png for every painted frame (palette PNG: pixel value = class id, palette = class\n"
      "colours) and DIR/classes.json (id, name, colour). DIR appears only when every frame is written.\n"
      "Example: tofcli labels myproject --recording tabletop -o tabletop-labels");
  cmd->add_option("project", o->project, "Project folder (with project.json)")->required();
  cmd->add_option("-o,--out", o->out, "Output folder")->required();
  cmd->add_option("--recording", o->recording, "Recording of the project (its id); needed when the project has several");
  cmd->add_flag("--overwrite", o->overwrite, "Replace an existing output folder");
  cmd->add_flag("-q,--quiet", o->quiet, "No progress on stderr");
  cmd->callback([o] {
    // Read only: the session's writer is never given anything.
    tof::project::InlineWriter writer;
    const tof::session::ProjectSession session(tof::project::loadProject(o->project), writer);
    const tof::project::Project& project = session.project();
    const tof::project::ProjectRecording& chosen = chooseRecording(session, o->recording);
    const tof::io::RecordingReader reader(project.recordingPath(chosen));
    tof::JobControl job;
    job.progress = stderrProgress(o->quiet);
    const int written = tof::project::exportLabelImages(project, chosen.id, reader.frameCount(), reader.rig().tof.width(),
                                                        reader.rig().tof.height(), o->out, o->overwrite, job);
    std::printf("wrote the labels of %d painted frame(s) of '%s' to %s\n", written, chosen.id.c_str(), o->out.c_str());
  });
}

}  // namespace tofcli
