#include "core/synth/demo_project.h"

#include <cstdlib>
#include <filesystem>

#include "core/error/errors.h"
#include "core/io/recording.h"
#include "core/project/project.h"
#include "core/synth/generator.h"

namespace fs = std::filesystem;

namespace tof::synth {
namespace {

bool demoIsComplete(const std::string& folder) {
  try {
    const project::Project p = project::loadProject(folder);
    if (p.recordings.size() != 2) return false;
    for (const auto& r : p.recordings) io::RecordingReader reader(p.recordingPath(r));
    return true;
  } catch (const Error&) {
    return false;
  }
}

}  // namespace

std::string defaultDemoFolder() {
  if (const char* d = std::getenv("TOFWORKBENCH_DEMO_DIR"); d && *d) return d;
  if (const char* x = std::getenv("XDG_DATA_HOME"); x && *x) return (fs::path(x) / "tofworkbench" / "demo").string();
  const char* home = std::getenv("HOME");
  return (fs::path(home && *home ? home : "/tmp") / ".local" / "share" / "tofworkbench" / "demo").string();
}

std::string ensureDemoProject(const std::string& folder, const JobControl& job) {
  if (demoIsComplete(folder)) return folder;
  SynthSettings tabletop;
  tabletop.kind = SceneKind::ObjectMix;
  tabletop.frames = 20;
  tabletop.seed = 7;
  SynthSettings board;
  board.kind = SceneKind::Checkerboard;
  board.frames = 12;
  board.seed = 11;

  const long total = tabletop.frames + board.frames;
  auto sub = [&](long offset) {
    JobControl j = job;
    j.progress = [&job, offset, total](long done, long, const std::string& what) { job.report(offset + done, total, what); };
    return j;
  };
  const fs::path root(folder);
  writeSyntheticRecording(tabletop, (root / "recordings" / "tabletop").string(), sub(0), true);
  writeSyntheticRecording(board, (root / "recordings" / "calibration").string(), sub(tabletop.frames), true);

  project::Project p;
  p.folder = folder;
  p.name = "ToF Workbench demo";
  p.recordings = {{"tabletop", "recordings/tabletop"}, {"calibration", "recordings/calibration"}};
  p.classes = tabletopClasses();
  project::saveProject(p);
  return folder;
}

}  // namespace tof::synth
