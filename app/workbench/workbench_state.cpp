#include "app/workbench/workbench_state.h"

#include "core/forest/pixel_forest.h"
#include "core/io/frame_cache.h"
#include "core/io/recording.h"
#include "core/objects/tracking.h"
#include "core/project/project.h"
#include "core/session/project_session.h"

namespace tof::workbench {

WorkbenchState::WorkbenchState() = default;
WorkbenchState::~WorkbenchState() = default;

std::string WorkbenchState::recordingId() const {
  if (!project || recordingIndex < 0 || recordingIndex >= static_cast<int>(project->recordings.size())) return {};
  return project->recordings[static_cast<size_t>(recordingIndex)].id;
}

const labels::ClassTable& WorkbenchState::classes() const { return project ? project->classes : recording->info().classes; }

const objects::FrameTracks* WorkbenchState::shownTracks() const {
  if (!objects.tracks || !objects.showTracks || !recording || recording->folder() != objects.tracksOf || shownFrame < 0) return nullptr;
  const auto& frames = objects.tracks->frames;  // frame i at position i (trackRecording's frames 0..count-1)
  const auto i = static_cast<size_t>(shownFrame);
  return i < frames.size() && frames[i].frame == shownFrame ? &frames[i] : nullptr;
}

}  // namespace tof::workbench
