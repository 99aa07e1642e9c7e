#pragma once
// The label journal: every label edit, as it is painted, appended to one file in the project
// (PROJECT/.journal/labels.journal), so that a workbench killed at any moment loses at most the
// last second of painting (the file is flushed to the disk at most once a second, and at each
// checkpoint). The label files stay the truth; the journal holds what may not be in them yet and
// is cut back (rewritten atomically) once the label files that hold its edits are written.
//
// Format (little-endian): a 16-byte header, "TOFLJRNL", u32 format version, u32 0; then records,
// each u32 payload length, u32 CRC-32 of the payload, the payload: u16 record version, u16 kind
// (1: pixels set), u64 sequence, i64 time (ms since 1970), u16 length + the recording id, i32
// frame, i32 width, i32 height of the label grid, u32 run count, runs of (u32 first pixel,
// u32 pixel count, u16 value) in row-major order. A record sets pixels to values, so replaying it
// twice, or over label files that already hold it, gives the same labels. Reading stops at the
// first record that is cut short, fails its checksum or comes from a newer version: everything
// before it is applied, nothing after.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "core/labels/label_edit.h"

namespace tof::labels {

/// Pixels of one frame of one recording set to values: a stroke's segment, a fill, an undo.
struct JournalEdit {
  struct Run {
    std::uint32_t first = 0, count = 0;  ///< row-major pixel indices first .. first + count - 1
    std::uint16_t value = 0;             ///< the class id they get (0: unlabelled)
  };
  std::uint64_t sequence = 0;  ///< set by LabelJournal::append, from 1 on
  std::int64_t timeMs = 0;     ///< when it was appended (ms since 1970), set by append
  std::string recordingId;
  int frame = -1;
  int width = 0, height = 0;  ///< the label grid (a frame never painted starts as zeros of this size)
  std::vector<Run> runs;
  std::size_t pixelCount() const;
};

/// The label edit `edit` (its after values; its before values when `undo`) as a journal edit of
/// frame edit.frame of recording `recordingId` on a `width` x `height` grid.
JournalEdit journalEditOf(const std::string& recordingId, int width, int height, const LabelEdit& edit, bool undo = false);
/// Sets the pixels of `edit` on `labels` (CV_16UC1, the edit's size); true if any changed.
/// Throws BadInputError if the image is not the edit's size.
bool applyJournalEdit(cv::Mat& labels, const JournalEdit& edit);

/// PROJECT/.journal/labels.journal.
std::string labelJournalPath(const std::string& projectFolder);

/// How reading a journal ended.
enum class JournalEnd {
  NoFile,        ///< there is no journal
  Clean,         ///< every byte read as whole records
  TornTail,      ///< the last record is cut short (a kill while it was written): dropped
  BadChecksum,   ///< a whole record whose checksum is wrong: it and everything after are not read
  NewerVersion,  ///< the file or a record was written by a newer version: not read from there on
  BadRecord,     ///< not a journal, or a record that cannot be one (sizes out of range)
};

struct JournalContents {
  std::vector<JournalEdit> edits;  ///< the records read, in their order
  JournalEnd end = JournalEnd::NoFile;
  std::string problem;             ///< for an end other than NoFile and Clean: what, and where (record, byte)
  std::uint64_t validBytes = 0;    ///< the header and the whole records read
};

/// Reads the journal at `path` up to its first bad record; throws only when the file exists and
/// cannot be read at all (BadInputError naming it).
JournalContents readLabelJournal(const std::string& path);

/// Moves a journal that cannot be read to its end aside (labels.journal.unread-<ms>, beside it)
/// so that nothing in it is lost and a new one can start; returns the new path.
std::string setJournalAside(const std::string& path);

/// The lock of a journal (labels.lock beside it, an flock): one writer of a project's journal at
/// a time. The workbench holds it while the project is open; recovery takes it for its replay, so
/// a second window on the same project neither replays nor removes the first one's journal.
class JournalLock {
 public:
  /// Tries to take the lock of the journal at `journalPath` (its folder must exist); held() is
  /// false if someone else holds it. Throws WriteError naming the file if it cannot be made.
  explicit JournalLock(const std::string& journalPath);
  ~JournalLock();
  JournalLock(const JournalLock&) = delete;
  JournalLock& operator=(const JournalLock&) = delete;
  bool held() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

/// The journal being written. Thread-safe: appends (the GUI thread), checkpoints (the thread that
/// writes the label files) and the flushing thread may run at the same time.
class LabelJournal {
 public:
  static constexpr int kSyncIntervalMs = 1000;

  /// Opens the journal at `path` for appending, creating its folder and the file. Whole records
  /// already there are kept (their sequence goes on), a torn tail is cut off, a journal that
  /// cannot be read to its end is set aside first. Throws WriteError naming the path when the
  /// folder or the file cannot be made or written, or another writer holds its lock.
  explicit LabelJournal(std::string path, int syncIntervalMs = kSyncIntervalMs);
  /// Flushes what was appended and stops the flushing thread.
  ~LabelJournal();
  LabelJournal(const LabelJournal&) = delete;
  LabelJournal& operator=(const LabelJournal&) = delete;

  /// Appends `edit` (its sequence and time set here) with one write; it is on the disk within
  /// the sync interval. Returns the sequence. Throws WriteError (the journal unchanged) if the
  /// write fails.
  std::uint64_t append(JournalEdit edit);
  /// The sequence of the newest record appended (0: none yet).
  std::uint64_t lastSequence() const;
  /// Records in the file now (after the last checkpoint).
  std::size_t recordCount() const;
  /// Flushes the file to the disk now.
  void sync();
  /// The label files now hold every edit up to `sequence`: the journal is rewritten atomically
  /// (a temporary file, flushed, renamed over it) with the records after it only. Throws
  /// WriteError if it cannot be (the journal is then as it was: replaying it is harmless).
  void checkpoint(std::uint64_t sequence);
  /// How many times the file was flushed (for tests and measurements).
  std::uint64_t syncCount() const;
  const std::string& path() const { return path_; }

 private:
  struct State;
  std::string path_;
  std::unique_ptr<State> st_;
};

}  // namespace tof::labels
