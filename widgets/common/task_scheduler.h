#pragma once
// The one way the workbench runs background work: named lanes, each running one job at a time
// off the GUI thread (TaskRunner), a typed result (done / cancelled / failed / stale), the data
// generation that decides when a result is stale, and an ordered writing lane whose flush is
// itself asynchronous (afterWrites), and retiring threads that destroy what would wait for a
// thread of its own (retire). The GUI thread never waits on a worker, except at quit (drainWrites,
// and the retired objects still being destroyed).
#include <QObject>
#include <QString>
#include <array>
#include <atomic>
#include <functional>
#include <memory>

#include "widgets/common/task_runner.h"

class QThreadPool;

namespace tof::widgets {

class TaskScheduler : public QObject {
  Q_OBJECT

 public:
  enum class Lane {
    Foreground,    ///< training, prediction, evaluation, exports, the demo: what the status bar's progress shows
    Ranking,       ///< Label next's ranking of a recording's frames: never holds up the foreground
    Registration,  ///< a big frame's colour onto its ToF grid
    Objects,       ///< the Objects workspace: the shown frame's objects found and named
    Learning,      ///< the Objects workspace's learning mode: motion attention, learning from the views
    Checks,        ///< quick checks of what was opened (a recording's depth range)
    Explain,       ///< the shown frame prepared for the decision path under the cursor
  };
  static constexpr int kLanes = 7;

  explicit TaskScheduler(QObject* parent = nullptr);
  ~TaskScheduler() override;

  bool isBusy(Lane lane) const;
  /// Asks the lane's running job to stop at its next check.
  void cancel(Lane lane);

  /// The data the jobs work on (project, recording, class table) changed: a job started before
  /// ends as Stale, whatever it computed.
  void dataChanged() { ++generation_; }

  /// Starts `job` on `lane` (refused, as Failed, while the lane is busy); `ended` runs on the GUI
  /// thread with how it ended. With `staleAfterDataChange` a job that ran past dataChanged()
  /// ends as Stale.
  void run(Lane lane, const QString& title, std::function<void(const JobControl&)> job,
           std::function<void(const TaskResult&)> ended, bool staleAfterDataChange = false);

  /// Runs `write` on the writing thread, after every write posted before it (label files,
  /// kept models). Writes report their own failures.
  void write(std::function<void()> write);
  /// `then` runs on the GUI thread once every write posted so far has finished.
  void afterWrites(std::function<void()> then);
  /// Waits at most `timeoutMs` for the writes posted so far (quitting); false if they did not end.
  bool drainWrites(int timeoutMs);
  /// Writes posted and not finished yet.
  int pendingWrites() const { return *pendingWrites_; }
  /// Destroys `what` on a retiring thread instead of the GUI thread: for an object whose
  /// destructor waits for a thread of its own (a frame cache's loading thread, inside a frame
  /// read). The scheduler's destructor (quitting) waits for the ones still being destroyed.
  void retire(std::shared_ptr<void> what);
  /// No lane runs a job and no write is pending.
  bool isIdle() const;

 Q_SIGNALS:
  void started(tof::widgets::TaskScheduler::Lane lane, const QString& title);
  void progress(tof::widgets::TaskScheduler::Lane lane, long done, long total, const QString& what);
  void finished(tof::widgets::TaskScheduler::Lane lane);
  /// The scheduler became idle: a job ended (after its `ended`, so a job that one starts keeps it
  /// busy) or the last pending write finished, and nothing runs or waits to be written. What
  /// "nothing more will happen" is waited on (the GUI tests), never a fixed time.
  void idle();

 private:
  TaskRunner* runner(Lane lane) const { return runners_[static_cast<size_t>(lane)]; }
  void emitIfIdle() { if (isIdle()) Q_EMIT idle(); }
  std::array<TaskRunner*, kLanes> runners_{};
  QThreadPool* writer_;
  QThreadPool* retirer_;
  std::shared_ptr<std::atomic<int>> pendingWrites_ = std::make_shared<std::atomic<int>>(0);
  int generation_ = 0;
};

}  // namespace tof::widgets
