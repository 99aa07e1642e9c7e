#pragma once
// Making and changing projects: a new project in a folder, the class presets it can start with,
// adding and removing recordings, finding recordings that moved, and saving a copy elsewhere.
// The workbench's File menu and `tofcli project` both call these; every check runs before
// anything is written, and every write is atomic.
#include <string>
#include <vector>

#include "core/labels/class_table.h"
#include "core/project/project.h"

namespace tof::project {

/// Names of the class presets a new project can start with, for help texts and the dialog.
struct ClassPresetInfo {
  std::string id;           ///< "seed", "empty"
  std::string description;  ///< one line
};
const std::vector<ClassPresetInfo>& classPresets();
/// The classes of preset `id`; InvalidArgumentError listing the presets for an unknown one.
labels::ClassTable classPreset(const std::string& id);
/// Classes from names ("background,cup,apple"): ids 1, 2, ... in that order, distinct colours.
/// InvalidArgumentError for an empty or repeated name.
labels::ClassTable classesFromNames(const std::vector<std::string>& names);

/// Why `folder` cannot take a new project, or "" if it can: it already holds a project, it is a
/// recording, it is a file, it holds other files, or it (or the nearest existing parent) is not
/// writable.
std::string whyNoNewProject(const std::string& folder);

/// Creates `folder` (if needed) with a project.json naming `name` (default: the folder's name)
/// and `classes`. Throws InvalidArgumentError / WriteError with whyNoNewProject()'s reason
/// before writing anything.
Project createProject(const std::string& folder, const std::string& name, const labels::ClassTable& classes);

/// Adds the recording in `recordingFolder` (opened and checked first: FileNotFoundError /
/// BadInputError naming its files) and saves the project. Its id comes from the recording's
/// folder name, made unique; a recording removed earlier gets its id (and so its labels) back.
/// The path is stored relative to the project when the recording lies inside the project
/// folder, absolute otherwise. InvalidArgumentError if the project has it already.
/// Returns the id.
std::string addRecording(Project& project, const std::string& recordingFolder);

/// Removes recording `id` from the project (InvalidArgumentError naming the ids it has) and saves
/// it. Its labels stay on disk (labels/ID/), and adding the recording again brings them back.
void removeRecording(Project& project, const std::string& id);

/// Points recording `id` at `newFolder` after the user moved it: the recording there must have
/// the same frame count and ToF image size as its labels need (InvalidArgumentError otherwise).
void relocateRecording(Project& project, const std::string& id, const std::string& newFolder);

/// A recording of a project as it stands on disk now.
struct RecordingStatus {
  std::string id, path;  ///< path as resolved
  bool found = false;    ///< a readable recording.json is there
  std::string problem;   ///< what is wrong when not found ("no recording at PATH (moved?)")
  int frames = 0, width = 0, height = 0;
  int labelledFrames = 0;  ///< label files under labels/ID
};
/// Opens each recording's manifest (no frames) and counts its label files.
std::vector<RecordingStatus> recordingStatus(const Project& project);

/// Writes a copy of the project into `folder` (which must be able to take a new project):
/// project.json, labels/ and models/; recordings that lie inside the project folder are copied
/// too, the others are referred to where they are. The copy is built in a hidden sibling folder
/// and moved into place at the end, so a failure leaves nothing. Returns the copy (named `name`,
/// or the original's name if empty).
Project saveProjectAs(const Project& project, const std::string& folder, const std::string& name = {});

}  // namespace tof::project
