#include "widgets/common/task_scheduler.h"

#include <QCoreApplication>
#include <QPointer>
#include <QThreadPool>

#include "widgets/common/thread_handoff.h"

namespace tof::widgets {

TaskScheduler::TaskScheduler(QObject* parent) : QObject(parent), writer_(new QThreadPool(this)), retirer_(new QThreadPool(this)) {
  writer_->setMaxThreadCount(1);  // one thread: files are written in the order they were asked for
  retirer_->setMaxThreadCount(8);  // each at once: a retired frame cache's loader stops reading ahead when it is destroyed
  for (int i = 0; i < kLanes; ++i) {
    const auto lane = static_cast<Lane>(i);
    auto* r = new TaskRunner(this);
    runners_[static_cast<size_t>(i)] = r;
    connect(r, &TaskRunner::started, this, [this, lane](const QString& title) { Q_EMIT started(lane, title); });
    connect(r, &TaskRunner::progress, this, [this, lane](long d, long t, const QString& what) { Q_EMIT progress(lane, d, t, what); });
    connect(r, &TaskRunner::finished, this, [this, lane] { Q_EMIT finished(lane); });
  }
}

TaskScheduler::~TaskScheduler() {
  for (TaskRunner* r : runners_) r->cancel();
  drainWrites(10000);  // what was painted reaches the disk; a stuck disk does not keep the window open
  // A retired frame cache ends when its loading thread has read the frame it is reading: one
  // frame's read each (they read side by side), after which nothing reads through their readers.
  retirer_->waitForDone();
}

bool TaskScheduler::isBusy(Lane lane) const { return runner(lane)->isBusy(); }

bool TaskScheduler::isIdle() const {
  for (const TaskRunner* r : runners_)
    if (r->isBusy()) return false;
  return *pendingWrites_ == 0;
}

void TaskScheduler::cancel(Lane lane) { runner(lane)->cancel(); }

void TaskScheduler::run(Lane lane, const QString& title, std::function<void(const JobControl&)> job,
                        std::function<void(const TaskResult&)> ended, bool staleAfterDataChange) {
  const int generation = generation_;
  runner(lane)->run(title, std::move(job), [this, generation, staleAfterDataChange, ended = std::move(ended)](const TaskResult& r) {
    if (staleAfterDataChange && generation != generation_ && r.status == TaskResult::Status::Done) {
      ended({TaskResult::Status::Stale, tr("The data changed while the job ran; its result was dropped.")});
    } else {
      ended(r);
    }
    emitIfIdle();
  });
}

void TaskScheduler::write(std::function<void()> write) {
  ++*pendingWrites_;
  QPointer<TaskScheduler> self(this);
  startOn(writer_, [self, write = std::move(write), pending = pendingWrites_] {
    write();  // writes catch what they throw: they say themselves what failed
    if (--*pending == 0) postTo(QCoreApplication::instance(), [self] { if (self) self->emitIfIdle(); });
  });
}

void TaskScheduler::retire(std::shared_ptr<void> what) {
  startOn(retirer_, [what = std::move(what)]() mutable { what.reset(); });
}

void TaskScheduler::afterWrites(std::function<void()> then) {
  QPointer<TaskScheduler> self(this);
  startOn(writer_, [self, then = std::move(then)] { postTo(QCoreApplication::instance(), [self, then] { if (self) then(); }); });
}

bool TaskScheduler::drainWrites(int timeoutMs) { return writer_->waitForDone(timeoutMs); }

}  // namespace tof::widgets
