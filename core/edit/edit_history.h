#pragma once
// Undo and redo without Qt (ParaView's vtkUndoStack is the model): an edit is data that knows
// how to apply and revert itself; a history keeps the edits made, in order, and moves through
// them. The workbench shows a history through a QUndoStack (widgets/common/edit_command.h);
// anything else (tofcli, a test) can use EditHistory directly.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace tof::edit {

/// One undoable step. It is applied when it is made; a history only reverts and re-applies it.
class Edit {
 public:
  virtual ~Edit() = default;
  /// What the step did, for the Edit menu ("Label 120 pixels").
  virtual std::string text() const = 0;
  virtual void apply() = 0;
  virtual void revert() = 0;
};

/// Several edits as one step: applied in their order, reverted in the reverse order.
class CompositeEdit : public Edit {
 public:
  explicit CompositeEdit(std::string text) : text_(std::move(text)) {}
  void add(std::unique_ptr<Edit> edit) { parts_.push_back(std::move(edit)); }
  bool empty() const { return parts_.empty(); }
  std::string text() const override { return text_; }
  void apply() override;
  void revert() override;

 private:
  std::string text_;
  std::vector<std::unique_ptr<Edit>> parts_;
};

/// The edits made, oldest first, and how many of them are applied (index()).
class EditHistory {
 public:
  /// Keeps at most `limit` edits (0: no limit); the oldest go first.
  explicit EditHistory(std::size_t limit = 0) : limit_(limit) {}
  /// Adds an edit already applied; the edits undone before it are dropped (no redo past it).
  void push(std::unique_ptr<Edit> edit);
  bool canUndo() const { return index_ > 0; }
  bool canRedo() const { return index_ < edits_.size(); }
  /// Reverts the newest applied edit; false if there is none.
  bool undo();
  /// Re-applies the oldest undone edit; false if there is none.
  bool redo();
  /// Undoes or redoes until `index` edits are applied (clamped to 0..size()).
  void setIndex(std::size_t index);
  std::size_t index() const { return index_; }
  std::size_t size() const { return edits_.size(); }
  const Edit& at(std::size_t i) const { return *edits_.at(i); }
  void clear();

 private:
  std::size_t limit_;
  std::vector<std::unique_ptr<Edit>> edits_;
  std::size_t index_ = 0;
};

}  // namespace tof::edit
