#include "core/project/label_store.h"

#include <opencv2/core.hpp>

#include "core/error/errors.h"
#include "core/io/recording.h"
#include "core/labels/label_journal.h"
#include "core/project/class_edits.h"

namespace tof::project {

struct LabelStore::State {
  struct Unwritten {
    cv::Mat labels;  // the copy handed to the writer
    bool failed = false;
  };
  struct Cached {
    cv::Mat labels;
    std::uint64_t used = 0;  // when it was last asked for or written (the store's clock)
  };
  std::map<Key, Cached> cache;         // read or painted (the images handed out), cachedLabelBytes() at most
  std::uint64_t clock = 0;
  std::map<Key, Unwritten> unwritten;  // handed to the writer and not known to be on disk
  std::multiset<Key> rewriting;        // edits of frames not in memory, being read and written by the writer
  WriteFailed failedHandler;
};

LabelStore::LabelStore(const Project& project, LabelWriter& writer)
    : project_(project), writer_(writer), st_(std::make_shared<State>()), failedOnWriter_(std::make_shared<std::set<Key>>()) {}

LabelStore::~LabelStore() = default;

void LabelStore::onWriteFailed(WriteFailed handler) { st_->failedHandler = std::move(handler); }

const cv::Mat* LabelStore::unwrittenLabels(const Key& key) {
  if (st_->rewriting.count(key)) writer_.wait();  // an edit being written on the writer: rare, milliseconds
  const auto u = st_->unwritten.find(key);
  return u != st_->unwritten.end() ? &u->second.labels : nullptr;
}

std::size_t LabelStore::cachedLabelBytes() { return std::size_t(32) << 20; }

std::size_t LabelStore::cachedBytes() const {
  std::size_t bytes = 0;
  for (const auto& [key, c] : st_->cache) bytes += c.labels.total() * c.labels.elemSize();
  return bytes;
}

void LabelStore::trimCache(const Key& keep) {
  // The frames asked for longest ago go first, but none that is handed out still (a view or a
  // stroke holds it: a class edit must reach those pixels, and painting must land in the image
  // kept) or not yet known to be on disk.
  std::size_t bytes = cachedBytes();
  while (bytes > cachedLabelBytes()) {
    auto oldest = st_->cache.end();
    for (auto it = st_->cache.begin(); it != st_->cache.end(); ++it) {
      const cv::Mat& m = it->second.labels;
      const bool heldElsewhere = m.u && m.u->refcount > 1;
      if (it->first == keep || heldElsewhere || st_->unwritten.count(it->first)) continue;
      if (oldest == st_->cache.end() || it->second.used < oldest->second.used) oldest = it;
    }
    if (oldest == st_->cache.end()) return;  // all in use: kept, over the bound, until they are not
    bytes -= oldest->second.labels.total() * oldest->second.labels.elemSize();
    st_->cache.erase(oldest);
  }
}

cv::Mat LabelStore::labels(const std::string& id, int frame, cv::Size grid) {
  const Key key{id, frame};
  if (const auto it = st_->cache.find(key); it != st_->cache.end()) {
    it->second.used = ++st_->clock;
    return it->second.labels;
  }
  const cv::Mat* u = unwrittenLabels(key);
  const cv::Mat l = u ? u->clone()  // on its way to the disk (or its write failed)
                      : loadLabels(project_, id, frame, grid.width, grid.height);
  st_->cache[key] = {l, ++st_->clock};
  trimCache(key);
  return l;
}

bool LabelStore::hasPainted(const std::string& id, int frame) {
  const Key key{id, frame};
  if (const auto it = st_->cache.find(key); it != st_->cache.end()) return cv::countNonZero(it->second.labels) > 0;
  if (const cv::Mat* u = unwrittenLabels(key)) return cv::countNonZero(*u) > 0;
  return hasLabels(project_, id, frame);
}

void LabelStore::write(const std::string& id, int frame, const cv::Mat& labels, bool journalCovered) {
  // PNG encoding and fsync are the writer's; it keeps the order of the edits.
  const Project project = project_;
  const Key key{id, frame};
  const cv::Mat copy = labels.clone();
  st_->cache[key] = {labels, ++st_->clock};
  st_->unwritten[key] = {copy, false};  // read from here, not the disk, until it is written
  trimCache(key);
  // Once written, the journal's records up to here are in the label files.
  // Weak: the journal goes (and lets go of its lock) when the project closes, not with the writer.
  const std::weak_ptr<labels::LabelJournal> journal = journal_;
  const std::uint64_t journaled = journal_ && journalCovered ? journal_->lastSequence() : 0;
  const auto failed = failedOnWriter_;
  auto problem = std::make_shared<std::exception_ptr>();
  writer_.post(
      [project, key, copy, journal, journaled, failed, problem] {
        try {
          saveLabels(project, key.first, key.second, copy);
        } catch (const std::exception&) {
          failed->insert(key);
          *problem = std::current_exception();
          return;
        }
        failed->erase(key);
        if (const auto j = journal.lock(); j && journaled > 0 && failed->empty()) {
          try {
            j->checkpoint(journaled);
          } catch (const Error&) {
            // The journal keeps those records a while longer; replaying them is harmless.
          }
        }
      },
      [state = std::weak_ptr<State>(st_), handler = st_->failedHandler, key, copy, problem] {
        if (const auto st = state.lock()) {
          const auto it = st->unwritten.find(key);
          if (it != st->unwritten.end() && it->second.labels.data == copy.data) {  // not written over since
            if (*problem)
              it->second.failed = true;  // kept: the next edit of the frame, or flush(), writes it again
            else
              st->unwritten.erase(it);
          }
        }
        if (*problem && handler) handler(key, *problem);
      });
}

void LabelStore::editOnDisk(const std::string& id, const labels::LabelEdit& edit, bool undo, std::function<void(std::exception_ptr)> done) {
  const Key key{id, edit.frame};
  if (const auto u = st_->unwritten.find(key); u != st_->unwritten.end() && u->second.failed) {
    // Its newest labels are the ones in memory.
    const auto c = st_->cache.find(key);
    cv::Mat l = c != st_->cache.end() ? c->second.labels : u->second.labels.clone();
    labels::applyEdit(l, edit, undo);
    write(id, edit.frame, l, false);
    if (done) done(nullptr);
    return;
  }
  const Project project = project_;
  const ProjectRecording* r = project_.findRecording(id);
  const std::string folder = r ? project_.recordingPath(*r) : std::string();
  st_->cache.erase(key);      // read again after this edit
  st_->unwritten.erase(key);  // older than this edit: the writer reads the file after writing it
  st_->rewriting.insert(key);
  auto problem = std::make_shared<std::exception_ptr>();
  writer_.post(
      [project, id, folder, edit, undo, problem] {
        try {
          cv::Mat l = hasLabels(project, id, edit.frame) ? loadPaintedLabels(project, id, edit.frame) : cv::Mat();
          if (l.empty()) {  // never painted: as big as the recording's ToF grid
            if (folder.empty()) throw BadInputError(id, "the recording is no longer in the project");
            const io::RecordingReader reader(folder);
            l = cv::Mat::zeros(reader.rig().tof.height(), reader.rig().tof.width(), CV_16UC1);
          }
          labels::applyEdit(l, edit, undo);
          saveLabels(project, id, edit.frame, l);
        } catch (const std::exception&) {
          *problem = std::current_exception();
        }
      },
      [state = std::weak_ptr<State>(st_), key, problem, done = std::move(done)] {
        if (const auto st = state.lock()) st->rewriting.erase(st->rewriting.find(key));  // one of the edits of this frame
        if (done) done(*problem);
      });
}

void LabelStore::writeAll(std::function<void()> work, std::function<void(std::exception_ptr)> done) {
  const std::weak_ptr<labels::LabelJournal> journal = journal_;
  const std::uint64_t journaled = journal_ ? journal_->lastSequence() : 0;
  auto problem = std::make_shared<std::exception_ptr>();
  writer_.post(
      [work = std::move(work), journal, journaled, problem] {
        try {
          work();
        } catch (const std::exception&) {
          *problem = std::current_exception();
          return;
        }
        // The label files hold the work now: replaying older records over them would undo it
        // (bring a merged class back).
        try {
          if (const auto j = journal.lock(); j && journaled > 0) j->checkpoint(journaled);
        } catch (const Error&) {
          // Kept a while longer; the next written stroke checkpoints past them.
        }
      },
      [problem, done = std::move(done)] {
        if (done) done(*problem);
      });
}

std::vector<LabelStore::Key> LabelStore::applyToMemory(const ClassEdit& edit, bool undo) {
  std::vector<Key> changed;
  for (const RecordingLabelEdit& l : edit.labels) {
    const Key key{l.recordingId, l.edit.frame};
    bool any = false;
    if (const auto it = st_->cache.find(key); it != st_->cache.end()) {
      labels::applyEdit(it->second.labels, l.edit, undo);  // an image handed out (the frame shown) shares these pixels
      any = true;
    }
    if (const auto u = st_->unwritten.find(key); u != st_->unwritten.end() && u->second.failed) {
      labels::applyEdit(u->second.labels, l.edit, undo);  // a copy of its own, written again by flush()
      any = true;
    }
    if (any) changed.push_back(key);
  }
  return changed;
}

void LabelStore::forgetAll() { st_->cache.clear(); }

std::vector<LabelStore::Key> LabelStore::unwritten() const {
  std::vector<Key> keys;
  for (const auto& [key, u] : st_->unwritten) keys.push_back(key);
  return keys;
}

int LabelStore::flush() {
  std::vector<std::pair<Key, cv::Mat>> again;
  for (const auto& [key, u] : st_->unwritten)
    if (u.failed) {
      const auto c = st_->cache.find(key);
      again.emplace_back(key, c != st_->cache.end() ? c->second.labels : u.labels);
    }
  for (const auto& [key, l] : again) write(key.first, key.second, l, false);
  return static_cast<int>(again.size());
}

LabelStore::JournalOpening LabelStore::openJournal() {
  closeJournal(true);
  failedOnWriter_ = std::make_shared<std::set<Key>>();
  JournalOpening o;
  try {
    o.recovery = recoverLabelJournal(project_);
  } catch (const Error&) {
    o.recoveryFailed = std::current_exception();  // a new journal would set it aside: it waits for the next open
    return o;
  }
  try {
    journal_ = std::make_shared<labels::LabelJournal>(labels::labelJournalPath(project_.folder));
  } catch (const Error&) {
    o.journalFailed = std::current_exception();
  }
  return o;
}

void LabelStore::closeJournal(bool afterWrites) {
  // Its checkpoints run on the writer, after the writes posted before them.
  if (journal_ && afterWrites) writer_.wait();
  journal_.reset();
}

std::exception_ptr LabelStore::journal(const std::string& id, const labels::LabelEdit& edit, bool undo, cv::Size grid) {
  if (!journal_ || edit.empty()) return nullptr;
  try {
    journal_->append(labels::journalEditOf(id, grid.width, grid.height, edit, undo));
  } catch (const Error&) {
    journal_.reset();
    return std::current_exception();
  }
  return nullptr;
}

}  // namespace tof::project
