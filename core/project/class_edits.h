#pragma once
// Class edits across a project: merging a class into another, deleting one (its pixels become
// unlabelled) or remapping several, over every label file of every recording of the project,
// those removed whose labels are kept included (a merged class must not come back with them).
// Read from the label files, so a recording that moved does not stop the edit.
//
// All or nothing: the new label files are written beside the old ones first and renamed over
// them only when every one is written; the old ones are kept until project.json (with the new
// class table) is written too, and put back if anything fails. Cancelling leaves the project
// as it was. The edit comes back as data, so that undo and redo are two more calls.
#include <cstdint>
#include <string>
#include <vector>

#include "core/labels/class_table.h"
#include "core/labels/label_edit.h"
#include "core/project/project.h"
#include "core/task/progress.h"

namespace tof::project {

/// One frame's label change in one recording (edit.frame is the frame).
struct RecordingLabelEdit {
  std::string recordingId;
  labels::LabelEdit edit;
};

/// A class edit as data: the table before and after, and every label pixel it changed.
struct ClassEdit {
  labels::ClassTable before, after;
  std::vector<RecordingLabelEdit> labels;  ///< by recording (removed ones first), then frame
  long changedPixels() const;
};

/// The recordings whose label files a class edit reaches: the removed ones whose labels are
/// kept, then the project's, in their order.
std::vector<std::string> labelledRecordingIds(const Project& project);

/// Relabels every pixel with a class in `from` as `into` (kUnlabelled: unlabelled) in every label
/// file of the project, and writes project.json with the table `after`. `project` itself is not
/// changed, so that this can run off the thread that owns it: set project.classes = edit.after
/// when it returns. The project must not be edited meanwhile. Throws what reading or writing a
/// label file throws (naming it), WriteError, or CancelledError; then no file has changed.
/// Progress counts label files.
ClassEdit remapClasses(const Project& project, const std::vector<std::uint16_t>& from, std::uint16_t into, const labels::ClassTable& after,
                       const JobControl& job = {});

/// Merges class `from` into `into` (kUnlabelled: deletes `from`): remapClasses with the table
/// without `from`. InvalidArgumentError, before any work, unless `from` is a class of the
/// project and `into` another one or kUnlabelled.
ClassEdit mergeClass(const Project& project, std::uint16_t from, std::uint16_t into, const JobControl& job = {});
/// Deletes class `id`: its pixels become unlabelled. mergeClass(project, id, kUnlabelled).
ClassEdit deleteClass(const Project& project, std::uint16_t id, const JobControl& job = {});

/// Undo (`undo`) or redo of an edit made earlier: writes its label pixels back (before or after
/// values) and project.json with its table, all or nothing as above. `project` is not changed:
/// set project.classes to edit.before (undo) or edit.after (redo) when it returns.
void applyClassEdit(const Project& project, const ClassEdit& edit, bool undo, const JobControl& job = {});

}  // namespace tof::project
