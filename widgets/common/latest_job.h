#pragma once
// "Newest job only" for a view's background work: a view that makes something slow from what
// it shows (the 2D view's pyramid of a 4K image, the 3D view's cloud of a 1280x720 frame) hands
// each job here; a job submitted while another waits replaces it, a result for anything but the
// newest job is dropped, and the newest one's result runs on the thread that made the LatestJob
// (the GUI thread). One worker thread of its own, not Qt's global pool: that pool also runs the
// raster paint engine's fills, which must never wait behind a pyramid or a cloud. The
// destructor waits for a job still running (its result is never handed back). This is not the
// TaskScheduler (widgets/common/task_scheduler.h): that runs the workbench's jobs, with titles,
// progress, cancellation and typed results; this one runs a widget's own drawing preparation.
#include <QObject>
#include <QString>
#include <functional>
#include <memory>
#include <type_traits>
#include <utility>

class QThreadPool;

namespace tof::widgets {

class LatestJob {
 public:
  LatestJob();
  ~LatestJob();
  LatestJob(const LatestJob&) = delete;
  LatestJob& operator=(const LatestJob&) = delete;

  /// Runs `work()` on the worker thread, then `onResult(result)` on this object's thread, unless
  /// a later submit or cancel() came first. A job submitted earlier and not started yet is
  /// dropped without running. If `work` throws, `onFailed(message)` runs instead (if given).
  template <class Work, class OnResult>
  void submit(Work work, OnResult onResult, std::function<void(const QString&)> onFailed = {}) {
    using Result = std::decay_t<std::invoke_result_t<Work&>>;
    submitErased(
        [work = std::move(work), onResult = std::move(onResult)]() mutable -> std::function<void()> {
          auto result = std::make_shared<Result>(work());
          return [result, onResult]() mutable { onResult(*result); };
        },
        std::move(onFailed));
  }
  /// Forgets the job submitted last: it is dropped if not started, its result if it is running.
  void cancel();
  /// A job was submitted and its result (or failure) has not been handed back yet.
  bool pending() const { return pending_; }

 private:
  /// `job` runs on the worker and returns what to run on this object's thread.
  void submitErased(std::function<std::function<void()>()> job, std::function<void(const QString&)> onFailed);
  std::unique_ptr<QThreadPool> pool_;
  // Results are posted to this object (of the constructing thread); its destruction discards
  // any still queued, so a result never reaches a LatestJob or a view that is gone.
  std::unique_ptr<QObject> receiver_;
  int generation_ = 0;  // counts submits and cancels (this object's thread only)
  bool pending_ = false;
};

}  // namespace tof::widgets
