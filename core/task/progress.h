#pragma once
// Progress and cancellation for long core functions: the caller passes both, the function
// checks them inside its loops. Neither knows about threads or Qt.
#include <atomic>
#include <functional>
#include <string>

namespace tof {

/// Set by any thread to ask a running job to stop at its next check.
class CancelToken {
 public:
  void cancel() { cancelled_.store(true, std::memory_order_relaxed); }
  bool isCancelled() const { return cancelled_.load(std::memory_order_relaxed); }
  /// Throws CancelledError if cancel() was called.
  void throwIfCancelled() const;

 private:
  std::atomic<bool> cancelled_{false};
};

/// Receives (done, total, what) from a job. May be called from worker threads.
using ProgressSink = std::function<void(long done, long total, const std::string& what)>;

/// What a long job is given: both parts are optional.
struct JobControl {
  ProgressSink progress;
  const CancelToken* cancel = nullptr;

  void report(long done, long total, const std::string& what) const {
    if (progress) progress(done, total, what);
  }
  void checkCancelled() const {
    if (cancel) cancel->throwIfCancelled();
  }
};

}  // namespace tof
