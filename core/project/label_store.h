#pragma once
// The painted labels of a project's frames as a program works on them: read from the label
// files on first use and kept (up to cachedLabelBytes(), the frames asked for longest ago let go
// first: scrubbing a 20,000-frame recording must not keep a label image of each), painted in
// memory, handed to a writer (atomic PNGs, in the order of the edits), read from memory until
// they are on disk, and kept in memory when a write fails.
// The label journal (core/labels/label_journal.h) takes every edit as it is painted and is cut
// back once the label files hold it, so a program killed at any moment loses at most the last
// second of painting.
//
// The workbench hands the writes to its writing lane (the GUI thread never encodes a PNG);
// tofcli and the tests write inline (InlineWriter). Either way the files are the same bytes.
// A store is used from one thread, the one that owns it: a writer runs its work wherever it
// likes, in order, and each `done` back on that thread.
#include <cstdint>
#include <exception>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "core/labels/label_edit.h"
#include "core/project/label_recovery.h"
#include "core/project/project.h"

namespace tof::labels {
class LabelJournal;
}  // namespace tof::labels

namespace tof::project {

struct ClassEdit;

/// Who writes a store's files.
class LabelWriter {
 public:
  virtual ~LabelWriter() = default;
  /// Runs `work` after every work posted before it (on any thread), then `done` on the thread
  /// that owns the store. `work` catches what it throws.
  virtual void post(std::function<void()> work, std::function<void()> done) = 0;
  /// Returns once every work posted so far has run (their `done` may still be on their way).
  virtual void wait() = 0;
};

/// Writes at once, on the caller's thread.
class InlineWriter final : public LabelWriter {
 public:
  void post(std::function<void()> work, std::function<void()> done) override {
    work();
    done();
  }
  void wait() override {}
};

class LabelStore {
 public:
  using Key = std::pair<std::string, int>;  ///< recording id, frame
  /// A write that failed: which frame, and what was thrown (its message names the file).
  using WriteFailed = std::function<void(const Key&, const std::exception_ptr&)>;

  /// The labels of `project`, which outlives the store (each write takes a copy of it as it is
  /// then), written by `writer`, which outlives it too.
  LabelStore(const Project& project, LabelWriter& writer);
  ~LabelStore();
  LabelStore(const LabelStore&) = delete;
  LabelStore& operator=(const LabelStore&) = delete;

  /// Frame `frame` of recording `id`: from memory, else its label file (checked to be `grid`
  /// big), else zeros of `grid`. The image is the one kept: paint into it, then write() it.
  /// Throws what reading the file throws (BadInputError naming it); nothing is kept then.
  cv::Mat labels(const std::string& id, int frame, cv::Size grid);
  /// Whether anything is painted on the frame: in memory, any labelled pixel; else whether it
  /// has a label file.
  bool hasPainted(const std::string& id, int frame);

  /// Keeps `labels` as the frame's and hands a copy to the writer. `journalCovered`: every record
  /// journaled so far is in this image or in one handed over before (false while a stroke is
  /// painted on another frame); once it is written the journal is cut back to here, unless a
  /// write failed and has not succeeded since. A write that fails keeps the labels in memory
  /// (unwritten()) and calls the onWriteFailed handler.
  void write(const std::string& id, int frame, const cv::Mat& labels, bool journalCovered = true);
  /// An edit (`undo`: its revert) of a frame that is not in memory, of a recording of the project
  /// or one removed from it whose labels are kept: read, changed and written by the writer after
  /// every write before it, so nothing is read here. A frame never painted is as big as the
  /// recording's ToF grid. `done` gets what was thrown, null when it was written. A frame whose
  /// write failed is changed in memory and written again instead.
  void editOnDisk(const std::string& id, const labels::LabelEdit& edit, bool undo, std::function<void(std::exception_ptr)> done);
  /// Work over the label files (a class edit), after every write before it; if it succeeds, the
  /// journal is cut back past every record so far (replaying them over the new files would undo
  /// it). `done` gets what `work` threw, null when it succeeded.
  void writeAll(std::function<void()> work, std::function<void(std::exception_ptr)> done);
  /// A class edit (or its undo) written to the files: the frames in memory follow. Returns them.
  std::vector<Key> applyToMemory(const ClassEdit& edit, bool undo);

  /// Lets go of the frames read or painted (not of those still unwritten).
  void forgetAll();
  /// How many bytes of label images the store keeps at most: 32 MiB (54 frames of 640x480, 16 of
  /// 1024x1024). Past it, the frames asked for longest ago are let go, save those handed out and
  /// still held (a view, a stroke) and those not yet on disk; a frame let go is read again.
  static std::size_t cachedLabelBytes();
  /// The bytes of label images kept now.
  std::size_t cachedBytes() const;
  /// The frames in memory that are not on disk: being written, or whose write failed, in order.
  std::vector<Key> unwritten() const;
  /// Hands every frame whose write failed to the writer again; returns how many.
  int flush();
  /// Called on the owner's thread when a write fails (also for writes posted before the store went).
  void onWriteFailed(WriteFailed handler);

  /// How opening the journal went.
  struct JournalOpening {
    LabelRecovery recovery;               ///< what the journal held that the files did not, now written
    std::exception_ptr recoveryFailed;    ///< the journal could not be applied: left as it was, none opened
    std::exception_ptr journalFailed;     ///< no journal could be opened (crash-safe labelling is off)
  };
  /// The project's journal applied to its label files (recoverLabelJournal) and a new one opened
  /// for every edit from now on. A journal open before is closed first, after the writes posted.
  JournalOpening openJournal();
  /// No journal from now on. `afterWrites`: the writes posted so far run first (their checkpoints
  /// with them), as when the same project opens again.
  void closeJournal(bool afterWrites = false);
  bool journaling() const { return journal_ != nullptr; }
  /// Appends `edit` (its revert when `undo`) of frame edit.frame of recording `id`, a `grid`-sized
  /// image, to the journal. A journal that cannot be written is turned off: what it threw is
  /// returned (painting goes on, each stroke still written when it ends); null otherwise.
  std::exception_ptr journal(const std::string& id, const labels::LabelEdit& edit, bool undo, cv::Size grid);

 private:
  struct State;
  const cv::Mat* unwrittenLabels(const Key& key);
  void trimCache(const Key& keep);
  const Project& project_;
  LabelWriter& writer_;
  std::shared_ptr<State> st_;  // what the writer's `done`s touch, while the store is there
  std::shared_ptr<labels::LabelJournal> journal_;
  // Frames whose last write failed, as the writer sees them (touched by the writer's work only):
  // the journal keeps every record while there is one.
  std::shared_ptr<std::set<Key>> failedOnWriter_;
};

}  // namespace tof::project
