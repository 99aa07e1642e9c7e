#include "core/edit/edit_history.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace {

using tof::edit::CompositeEdit;
using tof::edit::Edit;
using tof::edit::EditHistory;

/// Writes `value` into `slot` (apply) and puts the old value back (revert), logging both.
class SetEdit : public Edit {
 public:
  SetEdit(int& slot, int value, std::vector<std::string>& log) : slot_(slot), before_(slot), after_(value), log_(log) { slot_ = after_; }
  std::string text() const override { return "set " + std::to_string(after_); }
  void apply() override {
    slot_ = after_;
    log_.push_back("apply " + std::to_string(after_));
  }
  void revert() override {
    slot_ = before_;
    log_.push_back("revert " + std::to_string(after_));
  }

 private:
  int& slot_;
  int before_, after_;
  std::vector<std::string>& log_;
};

TEST(EditHistory, UndoAndRedoWalkTheEditsInOrder) {
  int value = 0;
  std::vector<std::string> log;
  EditHistory h;
  EXPECT_FALSE(h.undo());
  h.push(std::make_unique<SetEdit>(value, 1, log));
  h.push(std::make_unique<SetEdit>(value, 2, log));
  EXPECT_EQ(value, 2);
  EXPECT_TRUE(h.undo());
  EXPECT_EQ(value, 1);
  EXPECT_TRUE(h.undo());
  EXPECT_EQ(value, 0);
  EXPECT_FALSE(h.undo());
  EXPECT_TRUE(h.redo());
  EXPECT_EQ(value, 1);
  EXPECT_EQ(h.index(), 1u);
  EXPECT_EQ(log, (std::vector<std::string>{"revert 2", "revert 1", "apply 1"}));
}

TEST(EditHistory, APushAfterUndoDropsWhatWasUndone) {
  int value = 0;
  std::vector<std::string> log;
  EditHistory h;
  h.push(std::make_unique<SetEdit>(value, 1, log));
  h.push(std::make_unique<SetEdit>(value, 2, log));
  h.undo();
  h.push(std::make_unique<SetEdit>(value, 3, log));
  EXPECT_EQ(h.size(), 2u);
  EXPECT_FALSE(h.canRedo());
  EXPECT_EQ(h.at(1).text(), "set 3");
  h.setIndex(0);
  EXPECT_EQ(value, 0);
  h.setIndex(99);  // clamped
  EXPECT_EQ(value, 3);
}

TEST(EditHistory, ACompositeRevertsItsPartsInReverseOrder) {
  int a = 0, b = 0;
  std::vector<std::string> log;
  auto both = std::make_unique<CompositeEdit>("both");
  both->add(std::make_unique<SetEdit>(a, 1, log));
  both->add(std::make_unique<SetEdit>(b, 2, log));
  EditHistory h;
  h.push(std::move(both));
  h.undo();
  h.redo();
  EXPECT_EQ(a, 1);
  EXPECT_EQ(b, 2);
  EXPECT_EQ(log, (std::vector<std::string>{"revert 2", "revert 1", "apply 1", "apply 2"}));
}

TEST(EditHistory, KeepsAtMostItsLimitOldestFirstOut) {
  int value = 0;
  std::vector<std::string> log;
  EditHistory h(2);
  for (int v = 1; v <= 3; ++v) h.push(std::make_unique<SetEdit>(value, v, log));
  EXPECT_EQ(h.size(), 2u);
  EXPECT_EQ(h.at(0).text(), "set 2");
  h.setIndex(0);
  EXPECT_EQ(value, 1);  // the first edit is gone: its effect stays
}

}  // namespace
