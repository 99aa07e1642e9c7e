#pragma once
// The status bar's progress bar for one lane of a TaskScheduler. Short jobs (a Live retraining)
// come and go without touching the status bar; the bar, and the job's title and steps in the
// status bar's message, appear when a job has run for 400 ms.
#include <QProgressBar>

#include "widgets/common/task_scheduler.h"

class QStatusBar;
class QTimer;

namespace tof::widgets {

class TaskProgress : public QProgressBar {
  Q_OBJECT

 public:
  TaskProgress(TaskScheduler* tasks, TaskScheduler::Lane lane, QStatusBar* status, QWidget* parent);

 private:
  QTimer* delay_;
};

}  // namespace tof::widgets
