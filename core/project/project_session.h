#pragma once
// An open project as the workbench and tofcli work on it: the project (project.json), its
// recordings (added with unique ids, removed with their labels kept), its painted labels (the
// label store: read on demand, written by a writer, the journal) and its class edits over every
// label file (core/project/class_edits.h), run by the same writer after the label writes before
// them. One object, so that the GUI and the command line do the same thing the same way.
//
// The model history (forest::ModelHistory, the models/ folder) is not here: forest sits above
// project (features read a project's labels), so a project cannot hold it. The workbench's
// training controller and `tofcli models` use it beside the session.
#include <exception>
#include <functional>
#include <string>

#include "core/project/class_edits.h"
#include "core/project/label_store.h"
#include "core/project/project.h"
#include "core/task/progress.h"

namespace tof::project {

class ProjectSession {
 public:
  /// The project `project` (loadProject's), its label files written by `writer`, which outlives
  /// the session.
  ProjectSession(Project project, LabelWriter& writer);
  ~ProjectSession();
  ProjectSession(const ProjectSession&) = delete;
  ProjectSession& operator=(const ProjectSession&) = delete;

  Project& project() { return project_; }
  const Project& project() const { return project_; }
  LabelStore& labels() { return labels_; }

  /// Adds the recording in `folder` (checked first) and saves project.json: its id is its
  /// folder's name, made unique (not another recording's, not a removed one's, not a label folder
  /// on disk: NAME-2, NAME-3, ...); a recording removed earlier gets its id and labels back.
  /// InvalidArgumentError if the project has it already; nothing changes then. Returns the id.
  std::string addRecording(const std::string& folder);
  /// Removes recording `id` (its labels stay on disk) and saves project.json.
  void removeRecording(const std::string& id);
  /// The recording `id` names; with `id` empty, the project's only one. InvalidArgumentError
  /// naming the ids there are when there is no such recording, or several and none was named.
  const ProjectRecording& recording(const std::string& id) const;

  /// Makes `classes` the project's table and saves project.json. On a WriteError (thrown) the
  /// table is the project's in memory all the same.
  void setClasses(const ClassTable& classes);
  /// A class edit over every label file (`edit` gets a copy of the project and runs on the label
  /// writer, after every label write before it), all or nothing; the journal is cut back past it.
  /// `done` on the owner's thread: the edit, and what was thrown (null: written). The caller then
  /// sets the table and calls labels().applyToMemory (this session may be gone by then).
  void runClassEdit(std::function<ClassEdit(const Project&, const JobControl&)> edit,
                    std::function<void(const ClassEdit&, std::exception_ptr)> done);

 private:
  Project project_;
  LabelStore labels_;
};

}  // namespace tof::project
