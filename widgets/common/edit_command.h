#pragma once
// A core edit (core/edit/edit_history.h) on a QUndoStack: the stack's Undo and Redo actions and
// its menu texts, the edit's own apply and revert. The edit is already applied when pushed, so
// the stack's first redo() does nothing.
#include <QUndoCommand>
#include <memory>

#include "core/edit/edit_history.h"

namespace tof::widgets {

class EditCommand : public QUndoCommand {
 public:
  /// `text` is what the Edit menu shows (translated by the caller); empty: the edit's own text.
  explicit EditCommand(std::unique_ptr<edit::Edit> edit, const QString& text = {})
      : QUndoCommand(text.isEmpty() ? QString::fromStdString(edit->text()) : text), edit_(std::move(edit)) {}
  void redo() override {
    if (first_) {
      first_ = false;
      return;
    }
    edit_->apply();
  }
  void undo() override { edit_->revert(); }
  const edit::Edit& edit() const { return *edit_; }

 private:
  std::unique_ptr<edit::Edit> edit_;
  bool first_ = true;
};

}  // namespace tof::widgets
