#include "app/workbench/reactions/reaction.h"

#include <QAction>

#include "widgets/common/task_scheduler.h"

namespace tof::workbench {

Reaction::Reaction(QAction* action, ReactionContext& context) : QObject(action), ctx_(context), action_(action) {
  connect(action, &QAction::triggered, this, [this] { onTriggered(); });
}

bool Reaction::refuseWhileBusy() {
  if (!ctx_.tasks->isBusy(widgets::TaskScheduler::Lane::Foreground)) return false;
  ctx_.status(tr("Busy: export again when the running job has finished"), 8000);
  Q_EMIT finished(false, tr("busy"));
  return true;
}

void Reaction::report(const QString& title, const widgets::TaskResult& result, const QString& done) {
  if (!result.ok()) {
    ctx_.showError(title, result.message);
    Q_EMIT finished(false, result.message);
    return;
  }
  ctx_.status(done, 10000);
  Q_EMIT finished(true, done);
}

}  // namespace tof::workbench
