#pragma once
// An open project as the workbench and tofcli work on it: the project (project.json), its
// recordings (added with unique ids, removed with their labels kept), its painted labels (the
// label store: read on demand, written by a writer, the journal), its class edits over every
// label file (core/project/class_edits.h), run by the same writer after the label writes before
// them, and its model history (core/forest/model_history.h: the models/ folder, every forest
// trained in it, named by the time of training, Live mode's pruned to the newest ten, any of them
// read back to restore or export), whose files the same writer writes in order with the labels.
// One object, so that the GUI and the command line do the same thing the same way.
//
// Its own module, above project and forest: forest reads a project's labels (through features),
// so neither of those two could hold the other.
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <string>

#include "core/forest/model_history.h"
#include "core/project/class_edits.h"
#include "core/project/label_store.h"
#include "core/project/project.h"
#include "core/task/progress.h"

namespace tof::session {

class ProjectSession {
 public:
  /// The project `project` (loadProject's), its label and model files written by `writer`, which
  /// outlives the session. Lists the project's models/ folder (reads no model).
  ProjectSession(project::Project project, project::LabelWriter& writer);
  ~ProjectSession();
  ProjectSession(const ProjectSession&) = delete;
  ProjectSession& operator=(const ProjectSession&) = delete;

  project::Project& project() { return project_; }
  const project::Project& project() const { return project_; }
  project::LabelStore& labels() { return labels_; }

  /// Adds the recording in `folder` (checked first) and saves project.json: its id is its
  /// folder's name, made unique (not another recording's, not a removed one's, not a label folder
  /// on disk: NAME-2, NAME-3, ...); a recording removed earlier gets its id and labels back.
  /// InvalidArgumentError if the project has it already; nothing changes then. Returns the id.
  std::string addRecording(const std::string& folder);
  /// Removes recording `id` (its labels stay on disk) and saves project.json.
  void removeRecording(const std::string& id);
  /// The recording `id` names; with `id` empty, the project's only one. InvalidArgumentError
  /// naming the ids there are when there is no such recording, or several and none was named.
  const project::ProjectRecording& recording(const std::string& id) const;

  /// Makes `classes` the project's table and saves project.json. On a WriteError (thrown) the
  /// table is the project's in memory all the same.
  void setClasses(const labels::ClassTable& classes);
  /// A class edit over every label file (`edit` gets a copy of the project and runs on the label
  /// writer, after every label write before it), all or nothing; the journal is cut back past it.
  /// `done` on the owner's thread: the edit, and what was thrown (null: written). The caller then
  /// sets the table and calls labels().applyToMemory (this session may be gone by then).
  void runClassEdit(std::function<project::ClassEdit(const project::Project&, const JobControl&)> edit,
                    std::function<void(const project::ClassEdit&, std::exception_ptr)> done);

  /// The project's models, oldest first, as listed when the session opened plus those added or
  /// adopted since: entries, names, model(i) to read one (restore), exportTo(i, path).
  forest::ModelHistory& models() { return models_; }
  const forest::ModelHistory& models() const { return models_; }
  /// A model just trained (`trainMs` long; `live`: by Live mode) joins the history as its newest
  /// entry (forest::ModelHistory::add: named by `nowMs`, -1 the clock; live models beyond the
  /// newest ten leave the list). Its file is written, and the pruned live ones removed, by the
  /// writer after every write posted before; `done` on the owner's thread with what was thrown
  /// (a WriteError naming the file; null: kept). `software` goes into the file's provenance.
  /// Returns the new entry's index.
  int addModel(std::shared_ptr<const forest::PixelModel> model, double trainMs, bool live, const std::string& software,
               std::function<void(std::exception_ptr)> done, std::int64_t nowMs = -1);

 private:
  project::Project project_;
  project::LabelWriter& writer_;
  project::LabelStore labels_;
  forest::ModelHistory models_;
};

}  // namespace tof::session
