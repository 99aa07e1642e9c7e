// The project manifest (project.json, core/project loadProject), then what opening a project
// reads next: its recordings' paths and painted frames.
#include "core/project/project.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tof;
  const std::string folder = (fuzz::scratch() / "project").string();
  fuzz::writeFile("project/project.json", data, size);
  fuzz::refusedIsFine([&] {
    const tof::project::Project p = tof::project::loadProject(folder);
    for (const auto& r : p.recordings) {
      (void)p.recordingPath(r);
      (void)p.findRecording(r.id);
      fuzz::refusedIsFine([&] { (void)tof::project::paintedFrames(p, r.id); });
    }
  });
  return 0;
}
