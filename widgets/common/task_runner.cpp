// TBB before any Qt header (its profiling.h has a member named `emit`).
#include <tbb/task_arena.h>

#include "widgets/common/task_runner.h"

#include <QCoreApplication>
#include <QThread>
#include <QThreadPool>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>

#include "core/error/errors.h"
#include "core/task/thread_priority.h"
#include "core/task/tsan_handoff.h"
#include "widgets/common/core_error_text.h"
#include "widgets/common/thread_handoff.h"

namespace tof::widgets {
namespace {

/// The jobs' threads: a pool of their own, not QThreadPool::globalInstance(). Qt's raster engine
/// draws large images in pieces on the global pool and waits for them, so with both of its
/// threads (on 2 cores) running a training and a ranking, every repaint of the 640x480 view
/// waited for a job to end: GUI stalls of up to a second.
QThreadPool* jobPool() {
  static QThreadPool* pool = [] {
    auto* p = new QThreadPool(QCoreApplication::instance());
    p->setMaxThreadCount(std::max(2, QThread::idealThreadCount()));
    return p;
  }();
  return pool;
}

/// Runs the job on this pool thread and says how it ended.
TaskResult runJob(const std::function<void(const JobControl&)>& job, const JobControl& control) {
  lowerThisThreadPriority();  // the GUI thread comes first (pool threads only ever run jobs)
  try {
    // The job's parallel work in an arena of its own: OpenCV's parallel loops on the GUI thread
    // (drawing a 640x480 frame) run on TBB too, and a thread waiting in the shared arena takes
    // whatever task is queued there, so the GUI thread ran pieces of the training for up to a
    // second. Arenas do not share tasks.
    tbb::task_arena arena;
    arena.execute([&] { job(control); });
    return {};
  } catch (const CancelledError&) {
    return {TaskResult::Status::Cancelled, TaskRunner::tr("Cancelled; nothing was changed.")};
  } catch (const std::exception& e) {
    return {TaskResult::Status::Failed, coreErrorText(e)};  // in the user's language
  }
}

}  // namespace

TaskRunner::~TaskRunner() {
  // A job still running is told to stop; its result is dropped (the watcher goes with us).
  if (cancel_) cancel_->cancel();
  if (watcher_) {
    watcher_->waitForFinished();
    tsanTakeOver(cancel_.get());  // what the job wrote before it ended, for what goes with us now
  }
}

void TaskRunner::cancel() {
  if (cancel_) cancel_->cancel();
}

void TaskRunner::run(const QString& title, std::function<void(const JobControl&)> job, std::function<void()> done,
                     std::function<void(const QString&)> failed) {
  run(title, std::move(job), [done = std::move(done), failed = std::move(failed)](const TaskResult& r) {
    if (r.ok())
      done();
    else
      failed(r.message);
  });
}

void TaskRunner::run(const QString& title, std::function<void(const JobControl&)> job, std::function<void(const TaskResult&)> ended) {
  if (busy_) {
    ended({TaskResult::Status::Failed, tr("Another job is still running; wait for it or cancel it.")});
    return;
  }
  busy_ = true;
  cancel_ = std::make_shared<CancelToken>();
  Q_EMIT started(title);
  QPointer<TaskRunner> self(this);
  JobControl control;
  control.cancel = cancel_.get();
  // At most ten progress updates a second reach the GUI: each one repaints the window, which
  // costs far more than the report (with software OpenGL, tens of milliseconds).
  auto lastSent = std::make_shared<std::atomic<std::int64_t>>(0);
  control.progress = [self, lastSent](long d, long t, const std::string& what) {
    const std::int64_t now = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
    std::int64_t before = lastSent->load();
    if (d < t && (now - before < 100 || !lastSent->compare_exchange_strong(before, now))) return;
    const QString text = QString::fromStdString(what);
    postTo(self.data(), [self, d, t, text] { if (self) Q_EMIT self->progress(d, t, text); });
  };
  auto token = cancel_;  // keeps the token alive as long as the worker runs
  // The job's result comes back in `outcome`, written before the job's end, not through QFuture's
  // result store (which Qt fills after the job's last line, ordered only inside libQt6Core). The
  // token is also the key of the hand-offs TSan is told of (core/task/tsan_handoff.h): the job to
  // the pool thread, and what the job wrote back (its outcome, its data) to `ended` on this thread.
  auto outcome = std::make_shared<TaskResult>();
  tsanHandOver(token.get());
  QFuture<void> future;
  {
    TsanIgnoredWrites copying;  // QtConcurrent copies the closure into its task
    future = QtConcurrent::run(jobPool(), [job, control, token, outcome] {
      tsanTakeOver(token.get());
      *outcome = runJob(job, control);
      tsanHandOver(token.get());
    });
  }
  watcher_ = new QFutureWatcher<void>(this);
  connect(watcher_, &QFutureWatcher<void>::finished, this, [this, ended, outcome] {
    tsanTakeOver(cancel_.get());
    const TaskResult result = *outcome;
    watcher_->deleteLater();
    watcher_ = nullptr;
    busy_ = false;
    cancel_.reset();
    Q_EMIT finished();
    ended(result);
  });
  watcher_->setFuture(future);
}

}  // namespace tof::widgets
