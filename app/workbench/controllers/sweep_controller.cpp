#include "app/workbench/controllers/sweep_controller.h"

#include <QApplication>
#include <QMessageBox>
#include <QPointer>
#include <cmath>
#include <utility>
#include <vector>

#include "app/workbench/controllers/labelling_controller.h"
#include "app/workbench/controllers/training_controller.h"
#include "app/workbench/software_version.h"
#include "app/workbench/workbench_state.h"
#include "core/error/errors.h"
#include "core/forest/sweep.h"
#include "core/io/recording.h"
#include "core/project/project.h"
#include "widgets/common/core_error_text.h"
#include "widgets/common/task_scheduler.h"
#include "widgets/common/thread_handoff.h"
#include "widgets/forest/sweep_panel.h"
#include "widgets/labelling/label_panel.h"
#include "widgets/preprocess/preprocess_panel.h"

namespace tof::workbench {

namespace {

using Lane = widgets::TaskScheduler::Lane;

QString duration(double s) {
  if (!std::isfinite(s)) return QString();
  if (s < 90) return QCoreApplication::translate("SweepController", "%1 s").arg(s, 0, 'f', s < 10 ? 1 : 0);
  if (s < 5400) return QCoreApplication::translate("SweepController", "%1 min").arg(s / 60, 0, 'f', 1);
  return QCoreApplication::translate("SweepController", "%1 h").arg(s / 3600, 0, 'f', 1);
}

}  // namespace

struct SweepController::Run {
  std::string input;
  forest::SweepSpec spec;
  forest::SweepOptions options;
  QString plan;
};

SweepController::SweepController(WorkbenchState& state, Parts parts, QObject* parent) : QObject(parent), s_(state), parts_(parts) {
  connect(parts_.panel, &widgets::SweepPanel::runRequested, this, &SweepController::run);
  connect(parts_.panel, &widgets::SweepPanel::cancelRequested, this, &SweepController::cancel);
  connect(parts_.panel, &widgets::SweepPanel::pointSelected, this, &SweepController::choose);
  connect(parts_.panel, &widgets::SweepPanel::showModelRequested, this, &SweepController::showModel);
}

SweepController::~SweepController() = default;

bool SweepController::run(const QStringList& axes, int holdOutEvery) {
  widgets::SweepPanel* panel = parts_.panel;
  auto refuse = [&](const QString& why) {
    panel->showMessage(why, true);
    Q_EMIT finished(false);
    return false;
  };
  if (running_ || parts_.tasks->isBusy(Lane::Foreground))
    return refuse(tr("Busy: run the sweep when the job running now (%1) has finished.").arg(running_ ? tr("a sweep") : tr("training, prediction or an export")));
  if (!s_.recording) return refuse(tr("Open a project with painted labels, or a recording with ground truth, to sweep on."));
  if (parts_.labelling->classEditRunning()) return refuse(tr("A class edit is being written to the label files: sweep when it has finished."));
  auto r = std::make_shared<Run>();
  r->input = s_.project ? s_.project->folder : s_.recording->folder();
  if (!s_.project && holdOutEvery == 0) {
    panel->offerHoldOut(tr("A recording without a project trains on its ground truth, so it has no unpainted frames to evaluate "
                           "on: hold out every n-th frame."));
    Q_EMIT finished(false);
    return false;
  }
  std::vector<std::string> texts;
  for (const QString& a : axes) texts.push_back(a.toStdString());
  r->options.base.features = parts_.labelPanel->featureSpec();
  r->options.base.forest = parts_.labelPanel->forestSettings();
  r->options.base.preprocess = parts_.preprocess->settings();
  r->options.holdOutEvery = holdOutEvery;
  r->options.keepModelsIn = s_.project ? s_.project->folder : std::string();
  r->options.software = softwareVersion() + " sweep";
  forest::SweepPlan plan;
  try {
    r->spec = forest::SweepSpec::parse(texts);
    plan = forest::planSweep(r->input, r->spec, r->options);
  } catch (const std::exception& e) {
    return refuse(widgets::coreErrorText(e));
  }
  if (plan.trainingFrames == 0)
    return refuse(s_.project ? tr("No frame of the project carries painted labels yet: paint some, then sweep.")
                             : tr("The recording has no ground-truth frames to train on."));
  if (plan.heldOutFrames == 0) {
    panel->offerHoldOut(tr("No frame is left to evaluate on (%1: none). Hold out every n-th painted frame instead: those "
                           "frames are then not trained on.")
                            .arg(QString::fromStdString(plan.heldOutRule)));
    Q_EMIT finished(false);
    return false;
  }
  // The time it should take, before it starts: from the newest training of this session (the
  // sweep's own first setting then measures it, and the estimate follows the points).
  const double lastMs = parts_.training->lastTrainingMs();
  const QString estimate = std::isfinite(lastMs)
                               ? tr("about %1 from the last training here (%2 each); measured again after the first setting")
                                     .arg(duration(plan.points * lastMs / 1000.0), duration(lastMs / 1000.0))
                               : tr("the time it takes is measured on the first setting");
  r->plan = tr("%n setting(s), trained on %1 labelled frame(s) and evaluated on %2 held out (%3); %4.", nullptr, plan.points)
                .arg(plan.trainingFrames - (holdOutEvery > 0 ? plan.heldOutFrames : 0))
                .arg(plan.heldOutFrames)
                .arg(QString::fromStdString(plan.heldOutRule), estimate);
  if (plan.points > kConfirmAbove && !qApp->property("tof_no_dialogs").toBool()) {
    const auto answer = QMessageBox::question(panel, tr("Parameter Sweep"),
                                              tr("This sweep trains %1 forests: %2.\n\nFinished settings are kept if you stop it. Start it?")
                                                  .arg(plan.points)
                                                  .arg(estimate));
    if (answer != QMessageBox::Yes) {
      Q_EMIT finished(false);
      return false;
    }
  }
  running_ = true;
  panel->start(r->spec, r->plan);
  panel->setProgress(tr("Waiting for the label files being written..."));
  // The sweep reads the label files: every edit posted so far is written first.
  QPointer<SweepController> self(this);
  parts_.tasks->afterWrites([self, r] {
    if (self) self->start(r);
  });
  return true;
}

void SweepController::start(std::shared_ptr<Run> r) {
  widgets::SweepPanel* panel = parts_.panel;
  if (parts_.tasks->isBusy(Lane::Foreground)) {  // a training started while the labels were written
    running_ = false;
    panel->finish(tr("Not started: another job took the foreground. Run the sweep again when it has finished."));
    Q_EMIT finished(false);
    return;
  }
  auto result = std::make_shared<forest::SweepResult>();
  QPointer<SweepController> self(this);
  panel->setProgress(tr("Training the first setting..."));
  parts_.tasks->run(
      Lane::Foreground, tr("Parameter sweep"),
      [r, result, self](const JobControl& job) {
        *result = forest::runSweep(r->input, r->spec, r->options, job, [self](const forest::SweepPoint& p, const forest::SweepProgress& g) {
          // The worker's point, drawn on the GUI thread as it arrives.
          widgets::postTo(qApp, [self, p, g] {
            if (!self) return;
            self->parts_.panel->addPoint(p);
            QString text = tr("%1 of %2 settings done in %3").arg(g.done).arg(g.total).arg(duration(g.elapsedSeconds));
            if (g.done < g.total && std::isfinite(g.estimatedRemainingSeconds))
              text += tr("; about %1 left").arg(duration(g.estimatedRemainingSeconds));
            self->parts_.panel->setProgress(text);
          });
        });
      },
      [this, r, result](const widgets::TaskResult& t) {
        running_ = false;
        widgets::SweepPanel* out = parts_.panel;
        const bool sameProject = s_.project && s_.project->folder == r->options.keepModelsIn;
        std::vector<std::pair<std::string, std::shared_ptr<const forest::PixelModel>>> models;
        std::vector<double> ms;
        for (const forest::SweepPoint& p : result->points)
          if (!p.modelFile.empty()) models.emplace_back(p.modelFile, p.model), ms.push_back(1000 * p.trainSeconds);
        const int kept = sameProject ? parts_.training->adoptModels(models, ms) : 0;
        const int total = r->spec.pointCount();
        const int done = static_cast<int>(result->points.size());
        if (t.status == widgets::TaskResult::Status::Failed) {
          out->finish(tr("The sweep failed after %1 of %2 settings.").arg(done).arg(total));
          out->showMessage(t.message, true);
          Q_EMIT finished(false);
          return;
        }
        const bool stopped = result->cancelled || t.status == widgets::TaskResult::Status::Cancelled;
        QString text = stopped ? tr("Stopped: %1 of %2 settings finished").arg(done).arg(total)
                               : tr("%n setting(s) in %1", nullptr, done).arg(duration(result->seconds));
        if (const forest::SweepPoint* best = out->point(out->bestPoint()))
          text += tr("; best class average %1 at %2").arg(best->metrics.averageAccuracy, 0, 'f', 3).arg(QString::fromStdString(r->spec.describe(best->index)));
        if (result->heldOutFrames > 0) text += tr("; evaluated on %n held-out frame(s)", nullptr, result->heldOutFrames);
        if (kept) text += tr("; %n model(s) added to the project's history", nullptr, kept);
        out->finish(text + ".");
        Q_EMIT message(text, 8000);
        Q_EMIT finished(!stopped);
      });
}

void SweepController::cancel() {
  if (running_) parts_.tasks->cancel(Lane::Foreground);
}

void SweepController::choose(int index) {
  useSetting(index);
  const int a = modelOf(index);
  if (a >= 0) Q_EMIT modelChosen(a, otherModel(a));
}

int SweepController::modelOf(int index) const {
  const forest::SweepPoint* p = parts_.panel->point(index);
  return p && !p->modelFile.empty() ? parts_.training->historyIndexOf(p->modelFile) : -1;
}

int SweepController::otherModel(int a) const {
  const int shown = parts_.training->shownHistoryIndex();
  if (shown >= 0 && shown != a) return shown;
  for (int i = parts_.training->historySize() - 1; i >= 0; --i)  // the newest other model, if any
    if (i != a) return i;
  return -1;
}

void SweepController::useSetting(int index) {
  const forest::SweepPoint* p = parts_.panel->point(index);
  if (!p) return;
  const QString setting = parts_.panel->describe(index);
  parts_.labelPanel->setTrainingSettings(p->settings.features, p->settings.forest, tr("sweep (%1)").arg(setting));
  parts_.panel->showMessage(tr("Train and Live now use the chosen setting (%1); the Labels panel shows it.").arg(setting));
  Q_EMIT message(tr("Training settings from the sweep: %1").arg(setting), 6000);
}

void SweepController::showModel(int index) {
  const forest::SweepPoint* p = parts_.panel->point(index);
  if (!p) return;
  const int a = modelOf(index);
  if (a < 0) {
    parts_.panel->showMessage(p->modelFile.empty() ? tr("This sweep kept no models (a recording without a project).")
                                                   : tr("The model of this setting is no longer in the project's history."),
                              true);
    return;
  }
  Q_EMIT evaluateRequested(a, otherModel(a));
}

}  // namespace tof::workbench
