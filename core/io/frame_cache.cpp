#include "core/io/frame_cache.h"

#include <tbb/task_arena.h>

#include <algorithm>

#include "core/error/errors.h"
#include "core/io/recording.h"

namespace tof::io {

std::size_t frameBytes(const Frame& f) {
  auto bytes = [](const cv::Mat& m) { return m.empty() ? std::size_t(0) : m.total() * m.elemSize(); };
  std::size_t n = bytes(f.depth) + bytes(f.amplitude) + bytes(f.confidence) + bytes(f.groundTruth);
  for (const auto& c : f.colour) n += bytes(c);
  return n;
}

FrameCache::FrameCache(const RecordingReader& reader, std::size_t limitBytes, int prefetchAhead, int prefetchBehind)
    : reader_(reader), ahead_(std::max(0, prefetchAhead)), behind_(std::max(0, prefetchBehind)), limit_(limitBytes) {
  worker_ = std::thread([this] { run(); });
}

FrameCache::~FrameCache() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    queue_.clear();
  }
  wake_.notify_all();
  worker_.join();
}

void FrameCache::setReadyCallback(std::function<void(int, bool)> onReady) {
  std::lock_guard<std::mutex> lock(mutex_);
  onReady_ = std::move(onReady);
}

void FrameCache::setFrameRead(FrameRead read) {
  std::lock_guard<std::mutex> lock(mutex_);
  read_ = std::move(read);
}

void FrameCache::setLimitBytes(std::size_t limit) {
  std::lock_guard<std::mutex> lock(mutex_);
  limit_ = limit;
  evictLocked(last_);
}

bool FrameCache::contains(int i) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return entries_.count(i) > 0;
}

std::size_t FrameCache::limitBytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return limit_;
}

FrameCacheStats FrameCache::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  FrameCacheStats s = stats_;
  s.residentBytes = resident_;
  s.residentFrames = static_cast<int>(entries_.size());
  return s;
}

void FrameCache::clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  entries_.clear();
  lru_.clear();
  resident_ = 0;
}

void FrameCache::touchLocked(int i) {
  auto it = entries_.find(i);
  lru_.splice(lru_.begin(), lru_, it->second.lru);
}

void FrameCache::insertLocked(int i, std::shared_ptr<const Frame> f) {
  if (entries_.count(i)) return;
  Entry e;
  e.bytes = frameBytes(*f);
  e.frame = std::move(f);
  lru_.push_front(i);
  e.lru = lru_.begin();
  resident_ += e.bytes;
  entries_.emplace(i, std::move(e));
  evictLocked(i);
  stats_.peakBytes = std::max(stats_.peakBytes, resident_);
}

void FrameCache::evictLocked(int keep) {
  // Least recently used first; the frame just inserted and the one get() waits for stay, even
  // if they alone exceed the limit.
  auto it = lru_.end();
  while (resident_ > limit_ && it != lru_.begin()) {
    --it;
    const int victim = *it;
    if (victim == keep || victim == blocking_) continue;
    auto e = entries_.find(victim);
    resident_ -= e->second.bytes;
    entries_.erase(e);
    it = lru_.erase(it);
    ++stats_.evicted;
  }
}

void FrameCache::queueAroundLocked(int i) {
  if (last_ >= 0 && i != last_) direction_ = i > last_ ? 1 : -1;
  last_ = i;
  queue_.clear();  // what was queued for an earlier position is no longer wanted
  const int n = reader_.frameCount();
  for (int k = 1; k <= std::max(ahead_, behind_); ++k) {
    const int a = i + direction_ * k, b = i - direction_ * k;
    if (k <= ahead_ && a >= 0 && a < n && !entries_.count(a)) queue_.push_back(a);
    if (k <= behind_ && b >= 0 && b < n && !entries_.count(b)) queue_.push_back(b);
  }
}

std::shared_ptr<const Frame> FrameCache::lookupLocked(int i) {
  // Neighbours are queued either way; a missing frame goes to the front, before them.
  queueAroundLocked(i);
  std::shared_ptr<const Frame> f;
  if (auto it = entries_.find(i); it != entries_.end()) {
    ++stats_.hits;
    touchLocked(i);
    f = it->second.frame;
  } else {
    ++stats_.misses;
    queue_.push_front(i);
  }
  wake_.notify_all();
  return f;
}

std::shared_ptr<const Frame> FrameCache::get(int i) {
  (void)reader_.indexEntry(i);  // range check with the reader's message
  std::unique_lock<std::mutex> lock(mutex_);
  if (auto hit = lookupLocked(i)) return hit;
  blocking_ = i;
  if (failedIndex_ == i) failedIndex_ = -1;
  loaded_.wait(lock, [&] { return entries_.count(i) > 0 || failedIndex_ == i; });
  if (blocking_ == i) blocking_ = -1;
  if (!entries_.count(i)) {
    failedIndex_ = -1;
    std::rethrow_exception(failure_);
  }
  touchLocked(i);
  return entries_.at(i).frame;
}

std::shared_ptr<const Frame> FrameCache::tryGet(int i) {
  (void)reader_.indexEntry(i);
  std::lock_guard<std::mutex> lock(mutex_);
  auto hit = lookupLocked(i);
  if (!hit) wanted_ = i;
  return hit;
}

void FrameCache::run() {
  // Frames are read on this thread alone: RecordingReader::readFrame decodes a frame's streams
  // in parallel, and every thread that allocates gets its own malloc arena, so frames decoded on
  // TBB's workers left their freed buffers in the workers' arenas, where the next frame's
  // buffers did not fit them: scrubbing 20,000 frames through a 422 MiB cache grew the process
  // by 593 MiB (ScrubMemory, tests/core/resource); read here, by 457 MiB. A one-slot arena keeps
  // the reads on this thread.
  tbb::task_arena alone(1);
  for (;;) {
    int i = -1;
    FrameRead read;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stop_ || !queue_.empty(); });
      if (stop_) return;
      i = queue_.front();
      queue_.pop_front();
      if (entries_.count(i)) continue;
      read = read_;
    }
    std::shared_ptr<const Frame> f;
    try {
      alone.execute([&] { f = std::make_shared<const Frame>(read ? read(reader_, i) : reader_.readFrame(i)); });
    } catch (const std::exception&) {
      // A broken frame is reported when it is asked for with get(); prefetch stays quiet.
      std::function<void(int, bool)> failed;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        ++stats_.failed;
        if (blocking_ == i) {
          failedIndex_ = i;
          failure_ = std::current_exception();
          loaded_.notify_all();
        }
        if (wanted_ == i) {
          wanted_ = -1;
          failed = onReady_;
        }
      }
      if (failed) failed(i, false);
      continue;
    }
    std::function<void(int, bool)> ready;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      insertLocked(i, std::move(f));
      if (blocking_ == i) loaded_.notify_all();
      if (wanted_ == i) {
        wanted_ = -1;
        ready = onReady_;
      } else {
        ++stats_.prefetched;
      }
    }
    if (ready) ready(i, true);
  }
}

}  // namespace tof::io
