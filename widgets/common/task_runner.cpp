#include "widgets/common/task_runner.h"

#include "core/error/errors.h"

namespace tof::widgets {

TaskRunner::~TaskRunner() {
  // A job still running is told to stop; its result is dropped (the watcher goes with us).
  if (cancel_) cancel_->cancel();
  if (watcher_) watcher_->waitForFinished();
}

void TaskRunner::cancel() {
  if (cancel_) cancel_->cancel();
}

void TaskRunner::run(const QString& title, std::function<void(const JobControl&)> job, std::function<void()> done,
                     std::function<void(const QString&)> failed) {
  if (busy_) {
    failed(tr("Another job is still running; wait for it or cancel it."));
    return;
  }
  busy_ = true;
  cancel_ = std::make_shared<CancelToken>();
  Q_EMIT started(title);
  QPointer<TaskRunner> self(this);
  JobControl control;
  control.cancel = cancel_.get();
  control.progress = [self](long d, long t, const std::string& what) {
    const QString text = QString::fromStdString(what);
    QMetaObject::invokeMethod(
        self.data(), [self, d, t, text] { if (self) Q_EMIT self->progress(d, t, text); }, Qt::QueuedConnection);
  };
  auto token = cancel_;  // keeps the token alive as long as the worker runs
  QFuture<QString> future = QtConcurrent::run([job, control, token]() -> QString {
    try {
      job(control);
      return {};
    } catch (const CancelledError&) {
      return tr("Cancelled; nothing was changed.");
    } catch (const std::exception& e) {
      return QString::fromStdString(e.what());
    }
  });
  watcher_ = new QFutureWatcher<QString>(this);
  connect(watcher_, &QFutureWatcher<QString>::finished, this, [this, done, failed] {
    const QString error = watcher_->result();
    watcher_->deleteLater();
    watcher_ = nullptr;
    busy_ = false;
    cancel_.reset();
    Q_EMIT finished();
    if (error.isEmpty())
      done();
    else
      failed(error);
  });
  watcher_->setFuture(future);
}

}  // namespace tof::widgets
