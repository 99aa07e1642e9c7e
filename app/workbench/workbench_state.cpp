#include "app/workbench/workbench_state.h"

#include "core/forest/pixel_forest.h"
#include "core/io/frame_cache.h"
#include "core/io/recording.h"
#include "core/project/project.h"

namespace tof::workbench {

WorkbenchState::WorkbenchState() = default;
WorkbenchState::~WorkbenchState() = default;

std::string WorkbenchState::recordingId() const {
  if (!project || recordingIndex < 0 || recordingIndex >= static_cast<int>(project->recordings.size())) return {};
  return project->recordings[static_cast<size_t>(recordingIndex)].id;
}

const ClassTable& WorkbenchState::classes() const { return project ? project->classes : recording->info().classes; }

}  // namespace tof::workbench
