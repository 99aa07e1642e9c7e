#pragma once
// A latch for tests of work the GUI thread must not wait for (a read from a slow disk, a long
// write): a worker stops in pass() or through() until the test calls release(), or until the
// timeout, so that code which does wait for the held work (the code before a fix) still ends and
// the test can say so (timedOut()). Standard library only: core, widget and GUI tests share it.
#include <chrono>
#include <condition_variable>
#include <mutex>

namespace tof::test {

class Latch {
 public:
  explicit Latch(std::chrono::milliseconds timeout = std::chrono::seconds(10)) : timeout_(timeout) {}

  /// On the worker: waits for release() or the timeout.
  void pass() {
    std::unique_lock<std::mutex> lock(m_);
    ++entered_;
    if (!changed_.wait_for(lock, timeout_, [this] { return released_; })) timedOut_ = true;
  }
  /// On the worker: pass(), then `work()`, whose end is counted in finished() (also when it throws).
  template <class Work>
  auto through(Work&& work) -> decltype(work()) {
    pass();
    struct Finished {
      Latch* latch;
      ~Finished() {
        std::lock_guard<std::mutex> lock(latch->m_);
        ++latch->finished_;
      }
    } finished{this};
    return work();
  }
  /// Lets every worker waiting now or later pass.
  void release() {
    {
      std::lock_guard<std::mutex> lock(m_);
      released_ = true;
    }
    changed_.notify_all();
  }

  /// Workers that came to the latch.
  int entered() const {
    std::lock_guard<std::mutex> lock(m_);
    return entered_;
  }
  /// Work run through() the latch that has ended.
  int finished() const {
    std::lock_guard<std::mutex> lock(m_);
    return finished_;
  }
  /// A worker passed because the timeout ran out, not because the test released it.
  bool timedOut() const {
    std::lock_guard<std::mutex> lock(m_);
    return timedOut_;
  }

 private:
  const std::chrono::milliseconds timeout_;
  mutable std::mutex m_;
  std::condition_variable changed_;
  bool released_ = false, timedOut_ = false;
  int entered_ = 0, finished_ = 0;
};

}  // namespace tof::test
