#pragma once
// Frames of a recording on demand: a bounded cache (least recently used frames go first when
// the memory limit is reached) and a background thread that loads the neighbours of the frame
// asked for last, in the direction the user is moving, so stepping and scrubbing find their
// frames ready. A recording of any length costs only its index plus the cache's limit.
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <unordered_map>

#include "core/io/frame.h"

namespace tof::io {

class RecordingReader;

/// Bytes of pixel data a frame holds (every stream).
std::size_t frameBytes(const Frame& f);

struct FrameCacheStats {
  long hits = 0, misses = 0, prefetched = 0, evicted = 0, failed = 0;
  std::size_t residentBytes = 0, peakBytes = 0;
  int residentFrames = 0;
};

class FrameCache {
 public:
  static constexpr std::size_t kDefaultLimitBytes = std::size_t(2) << 30;  // 2 GiB

  /// The reader must outlive the cache. `prefetchAhead` frames are loaded in the direction of
  /// travel and `prefetchBehind` the other way.
  explicit FrameCache(const RecordingReader& reader, std::size_t limitBytes = kDefaultLimitBytes, int prefetchAhead = 4,
                      int prefetchBehind = 1);
  ~FrameCache();
  FrameCache(const FrameCache&) = delete;
  FrameCache& operator=(const FrameCache&) = delete;

  /// Frame i, from the cache or read now (by the loading thread, which this call waits for:
  /// every frame buffer comes from one thread's heap, so freed frames are reused rather than
  /// piling up in per-thread heaps); then queues its neighbours. Throws what
  /// RecordingReader::readFrame throws (the file and the problem).
  std::shared_ptr<const Frame> get(int i);
  /// Frame i if it is in the cache, else null (and it is queued for loading): never blocks on disk.
  std::shared_ptr<const Frame> tryGet(int i);
  /// Called on the loading thread when the frame last asked for through tryGet() has been
  /// loaded (ok) or failed to load (get() then throws the reason); the GUI forwards it to its
  /// own thread.
  void setReadyCallback(std::function<void(int index, bool ok)> onReady);
  /// How the loading thread reads frame i (default: RecordingReader::readFrame), for tests: a
  /// read that holds on until released, or fails. Set it before the first get() or tryGet().
  using FrameRead = std::function<Frame(const RecordingReader&, int)>;
  void setFrameRead(FrameRead read);

  /// Whether frame i is in memory (no side effects).
  bool contains(int i) const;

  void setLimitBytes(std::size_t limit);
  std::size_t limitBytes() const;
  FrameCacheStats stats() const;
  /// Drops every cached frame (e.g. when the files changed on disk).
  void clear();

 private:
  struct Entry {
    std::shared_ptr<const Frame> frame;
    std::size_t bytes = 0;
    std::list<int>::iterator lru;
  };
  void insertLocked(int i, std::shared_ptr<const Frame> f);
  void evictLocked(int keep);
  void touchLocked(int i);
  void queueAroundLocked(int i);
  /// The cached frame i (a hit), or null with i queued first (a miss); neighbours queued.
  std::shared_ptr<const Frame> lookupLocked(int i);
  void run();

  const RecordingReader& reader_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::unordered_map<int, Entry> entries_;
  std::list<int> lru_;  // front = most recently used
  std::deque<int> queue_;
  int wanted_ = -1;     // asked for through tryGet, not yet loaded
  int blocking_ = -1;   // get() waits for this one
  int failedIndex_ = -1;
  std::exception_ptr failure_;  // why failedIndex_ did not load
  std::condition_variable loaded_;
  int last_ = -1, direction_ = 1;
  int ahead_, behind_;
  std::size_t limit_, resident_ = 0;
  FrameCacheStats stats_;
  std::function<void(int, bool)> onReady_;
  FrameRead read_;  // null: reader_.readFrame
  bool stop_ = false;
  std::thread worker_;
};

}  // namespace tof::io
