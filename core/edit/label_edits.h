#pragma once
// The labelling edits as data: a stroke (or fill, polygon, erase) on one frame of one of the
// project's recordings, a change of the class table alone, and a merge or delete that relabelled
// every label file (a ClassEdit). Each applies and reverts itself through a LabelEditTarget: the
// workbench's labelling controller, or anything else that keeps a project's labels.
#include <string>

#include "core/edit/edit_history.h"
#include "core/labels/class_table.h"
#include "core/labels/label_edit.h"
#include "core/project/class_edits.h"

namespace tof::edit {

/// Where labelling edits land.
class LabelEditTarget {
 public:
  virtual ~LabelEditTarget() = default;
  /// Applies (undo false) or reverts a label edit of recording `recording` (the project's index;
  /// < 0: removedRecordings[-1 - recording], whose labels are kept).
  virtual void applyLabelEdit(int recording, const labels::LabelEdit& edit, bool undo) = 0;
  /// Makes `classes` the project's table.
  virtual void setClassTable(const labels::ClassTable& classes) = 0;
  /// Writes a relabelling back (undo) or again (redo) over the project's label files.
  virtual void applyClassEdit(const project::ClassEdit& edit, bool undo) = 0;
};

/// Pixels of one frame painted, filled or erased.
class PaintEdit : public Edit {
 public:
  PaintEdit(LabelEditTarget& target, int recording, labels::LabelEdit edit, std::string text)
      : target_(target), recording_(recording), edit_(std::move(edit)), text_(std::move(text)) {}
  std::string text() const override { return text_; }
  void apply() override { target_.applyLabelEdit(recording_, edit_, false); }
  void revert() override { target_.applyLabelEdit(recording_, edit_, true); }
  const labels::LabelEdit& labels() const { return edit_; }
  int recording() const { return recording_; }

 private:
  LabelEditTarget& target_;
  int recording_;
  labels::LabelEdit edit_;
  std::string text_;
};

/// The class table changed, no label with it (a class added, renamed, recoloured or moved).
class ClassTableEdit : public Edit {
 public:
  ClassTableEdit(LabelEditTarget& target, labels::ClassTable before, labels::ClassTable after, std::string text)
      : target_(target), before_(std::move(before)), after_(std::move(after)), text_(std::move(text)) {}
  std::string text() const override { return text_; }
  void apply() override { target_.setClassTable(after_); }
  void revert() override { target_.setClassTable(before_); }

 private:
  LabelEditTarget& target_;
  labels::ClassTable before_, after_;
  std::string text_;
};

/// A class merged into another or deleted, over every label file of the project.
class RelabelEdit : public Edit {
 public:
  RelabelEdit(LabelEditTarget& target, project::ClassEdit edit, std::string text) : target_(target), edit_(std::move(edit)), text_(std::move(text)) {}
  std::string text() const override { return text_; }
  void apply() override { target_.applyClassEdit(edit_, false); }
  void revert() override { target_.applyClassEdit(edit_, true); }
  const project::ClassEdit& classEdit() const { return edit_; }

 private:
  LabelEditTarget& target_;
  project::ClassEdit edit_;
  std::string text_;
};

}  // namespace tof::edit
