#pragma once
// Runs long core jobs off the GUI thread: the job gets a JobControl whose progress arrives on
// the GUI thread through queued calls; the result or the error comes back the same way. The
// GUI never waits on a worker.
#include <QFutureWatcher>
#include <QObject>
#include <QPointer>
#include <QString>
#include <QtConcurrent/QtConcurrentRun>
#include <exception>
#include <functional>
#include <memory>

#include "core/task/progress.h"

namespace tof::widgets {

/// How a background job ended: decided by what the job threw, never by comparing messages.
struct TaskResult {
  enum class Status {
    Done,       ///< ran to its end
    Cancelled,  ///< stopped at a check after cancel() (CancelledError)
    Failed,     ///< threw: `message` is the exception's
    Stale       ///< ran to its end for data shown no longer (TaskScheduler's generation tokens)
  };
  Status status = Status::Done;
  QString message;  ///< why it did not end well (translated for Cancelled)
  bool ok() const { return status == Status::Done; }
};

class TaskRunner : public QObject {
  Q_OBJECT

 public:
  explicit TaskRunner(QObject* parent = nullptr) : QObject(parent) {}
  ~TaskRunner() override;

  bool isBusy() const { return busy_; }
  /// Asks the running job to stop at its next check.
  void cancel();

  /// Starts `job` on a worker thread. `done` runs on the GUI thread after success,
  /// `failed` with the error message after an exception (CancelledError included).
  void run(const QString& title, std::function<void(const JobControl&)> job, std::function<void()> done,
           std::function<void(const QString&)> failed);
  /// The same, with one callback that is told how the job ended.
  void run(const QString& title, std::function<void(const JobControl&)> job, std::function<void(const TaskResult&)> ended);

 Q_SIGNALS:
  void started(const QString& title);
  void progress(long done, long total, const QString& what);
  void finished();

 private:
  bool busy_ = false;
  std::shared_ptr<CancelToken> cancel_;
  QFutureWatcher<void>* watcher_ = nullptr;  // the job's end; its result comes in a TaskResult of the run's own
};

}  // namespace tof::widgets
