#include "core/edit/edit_history.h"

#include <algorithm>

namespace tof::edit {

void CompositeEdit::apply() {
  for (auto& e : parts_) e->apply();
}

void CompositeEdit::revert() {
  for (auto it = parts_.rbegin(); it != parts_.rend(); ++it) (*it)->revert();
}

void EditHistory::push(std::unique_ptr<Edit> edit) {
  edits_.resize(index_);  // what was undone cannot be redone past a new edit
  edits_.push_back(std::move(edit));
  if (limit_ > 0 && edits_.size() > limit_) edits_.erase(edits_.begin(), edits_.begin() + static_cast<long>(edits_.size() - limit_));
  index_ = edits_.size();
}

bool EditHistory::undo() {
  if (!canUndo()) return false;
  edits_[--index_]->revert();
  return true;
}

bool EditHistory::redo() {
  if (!canRedo()) return false;
  edits_[index_++]->apply();
  return true;
}

void EditHistory::setIndex(std::size_t index) {
  index = std::min(index, edits_.size());
  while (index_ > index) undo();
  while (index_ < index) redo();
}

void EditHistory::clear() {
  edits_.clear();
  index_ = 0;
}

}  // namespace tof::edit
