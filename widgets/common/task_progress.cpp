#include "widgets/common/task_progress.h"

#include <QStatusBar>
#include <QTimer>

namespace tof::widgets {

TaskProgress::TaskProgress(TaskScheduler* tasks, TaskScheduler::Lane lane, QStatusBar* status, QWidget* parent)
    : QProgressBar(parent), delay_(new QTimer(this)) {
  setMaximumWidth(220);
  hide();
  delay_->setSingleShot(true);
  delay_->setInterval(400);
  connect(delay_, &QTimer::timeout, this, [this, tasks, lane, status] {
    if (!tasks->isBusy(lane)) return;
    show();
    status->showMessage(format());
  });
  connect(tasks, &TaskScheduler::started, this, [this, lane](TaskScheduler::Lane l, const QString& title) {
    if (l != lane) return;
    setRange(0, 0);
    setFormat(title);
    delay_->start();
  });
  connect(tasks, &TaskScheduler::progress, this, [this, lane, status](TaskScheduler::Lane l, long done, long total, const QString& what) {
    if (l != lane) return;
    setRange(0, static_cast<int>(total));
    setValue(static_cast<int>(done));
    if (isVisible()) status->showMessage(what);
  });
  connect(tasks, &TaskScheduler::finished, this, [this, lane, status](TaskScheduler::Lane l) {
    if (l != lane) return;
    delay_->stop();
    if (isVisible()) {
      hide();
      status->clearMessage();
    }
  });
}

}  // namespace tof::widgets
