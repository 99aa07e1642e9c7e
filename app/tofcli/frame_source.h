#pragma once
// The frames of a recording folder or of any source `tofcli import` reads (an import plan),
// for the commands that walk a recording frame by frame (objects predict, objects track).
#include <filesystem>
#include <memory>
#include <string>

#include "core/error/errors.h"
#include "core/importers/import_plan.h"
#include "core/io/recording.h"

namespace tofcli {

struct FrameSource {
  std::unique_ptr<tof::io::RecordingReader> reader;
  std::unique_ptr<tof::importers::ImportPlan> plan;
  /// A folder with recording.json is read as a recording; with `formatOverridesRecording` only
  /// when `format` is "auto" (else it is imported as that format).
  FrameSource(const std::string& path, const std::string& format, bool formatOverridesRecording = false) {
    if ((!formatOverridesRecording || format == "auto") && std::filesystem::exists(std::filesystem::path(path) / "recording.json")) {
      reader = std::make_unique<tof::io::RecordingReader>(path);
    } else {
      if (!std::filesystem::exists(path)) throw tof::FileNotFoundError(path, "no such recording or import source");
      tof::importers::ImportOptions options;
      options.format = format;
      plan = std::make_unique<tof::importers::ImportPlan>(tof::importers::planImport(path, options));
    }
  }
  int count() const { return reader ? reader->frameCount() : static_cast<int>(plan->frames.size()); }
  const tof::Rig& rig() const { return reader ? reader->rig() : plan->info.rig; }
  tof::io::Frame frame(int i) const { return reader ? reader->readFrame(i) : tof::importers::loadImportedFrame(*plan, i); }
};

}  // namespace tofcli
