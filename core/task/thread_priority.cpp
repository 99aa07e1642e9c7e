#include "core/task/thread_priority.h"

#include <tbb/task_scheduler_observer.h>

#if defined(__linux__)
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

namespace tof {

void lowerThisThreadPriority() {
#if defined(__linux__)
  thread_local bool lowered = false;
  if (lowered) return;
  lowered = true;
  // On Linux a nice value belongs to a thread (its tid), not to the whole process.
  const auto tid = static_cast<id_t>(::syscall(SYS_gettid));
  const int now = ::getpriority(PRIO_PROCESS, tid);
  if (now < 10) ::setpriority(PRIO_PROCESS, tid, 10);
#endif
}

namespace {

class BackgroundWorkers : public tbb::task_scheduler_observer {
 public:
  BackgroundWorkers() { observe(true); }
  // Stops the callbacks before this class is gone: TBB's own destructor runs after ours, and a
  // worker still calling on_scheduler_entry/exit then would call into a half-destroyed object
  // (TSan: the vptr written at exit, in this static's destructor, against a worker's exit
  // notification). observe(false) waits for the callbacks under way.
  ~BackgroundWorkers() override { observe(false); }
  void on_scheduler_entry(bool isWorker) override {
    if (isWorker) lowerThisThreadPriority();
  }
};

}  // namespace

void runParallelWorkersInTheBackground() {
  static BackgroundWorkers observer;  // lives as long as the program
}

}  // namespace tof
