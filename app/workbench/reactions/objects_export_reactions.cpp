#include "app/workbench/reactions/objects_export_reactions.h"

#include <QAction>
#include <QEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QMainWindow>
#include <QProgressBar>
#include <QStatusBar>
#include <algorithm>
#include <memory>

#include "app/workbench/controllers/objects_controller.h"
#include "app/workbench/workbench_state.h"
#include "core/error/errors.h"
#include "core/io/recording.h"
#include "core/objects/descriptor_table.h"
#include "core/objects/labelled_views.h"
#include "core/objects/object_crops.h"
#include "core/objects/object_crossval.h"
#include "core/objects/object_model_file.h"
#include "widgets/common/task_runner.h"
#include "widgets/common/task_scheduler.h"
#include "widgets/objects/classifier_comparison.h"

namespace tof::workbench {
namespace {
using Lane = widgets::TaskScheduler::Lane;
namespace ob = tof::objects;
}  // namespace

// ---- Compare Object Classifiers ----

void CompareObjectClassifiersReaction::onTriggered() { open(); }

widgets::ClassifierComparison* CompareObjectClassifiersReaction::open() {
  if (!dialog_) {
    dialog_ = new widgets::ClassifierComparison(ctx_.window);
    dialog_->setAttribute(Qt::WA_DeleteOnClose, false);
    showRunsInStatusBar();
  }
  if (dialog_->source().isEmpty() && ctx_.state.recording) {
    const QString shown = QString::fromStdString(ctx_.state.recording->folder());
    dialog_->setSource(shown);
    // The reliability over the recording shown, with the Objects workspace's model when a k-NN
    // is loaded from a file (a forest drops no descriptor); otherwise one learnt from the views.
    const bool knnFile = ctx_.objects && ctx_.objects->model() && !ctx_.objects->modelPath().isEmpty() &&
                         ctx_.objects->model()->classifier.kind() == ob::ObjectClassifierKind::Knn;
    dialog_->setReliabilityInputs(knnFile ? ctx_.objects->modelPath() : QString(), shown);
  }
  dialog_->show();
  dialog_->raise();
  dialog_->activateWindow();
  return dialog_;
}

void CompareObjectClassifiersReaction::showRunsInStatusBar() {
  auto* window = qobject_cast<QMainWindow*>(ctx_.window);
  if (!window) return;  // a dialog-only context (tests of the reaction alone)
  QStatusBar* status = window->statusBar();
  auto* bar = new QProgressBar(status);
  bar->setObjectName("comparisonStatusProgress");
  bar->setFixedWidth(240);  // the run's title and its percentage on one line
  bar->setToolTip(tr("Compare Object Classifiers is running: click to show it"));
  bar->setCursor(Qt::PointingHandCursor);
  bar->installEventFilter(this);
  bar->hide();
  status->addPermanentWidget(bar);
  statusProgress_ = bar;
  widgets::TaskRunner* runner = dialog_->runner();
  connect(runner, &widgets::TaskRunner::started, bar, [bar, status](const QString& title) {
    bar->setRange(0, 0);  // busy until the first step is known
    bar->setFormat(title + QStringLiteral(" %p%"));
    bar->show();
    status->showMessage(title);
  });
  connect(runner, &widgets::TaskRunner::progress, bar, [bar, status](long done, long total, const QString& what) {
    bar->setRange(0, static_cast<int>(std::max(1L, total)));
    bar->setValue(static_cast<int>(std::clamp(done, 0L, std::max(1L, total))));
    if (!what.isEmpty()) status->showMessage(tr("Compare Object Classifiers: %1").arg(what));
  });
  connect(runner, &widgets::TaskRunner::finished, bar, &QWidget::hide);
  auto ended = [this](const QString& done) {
    return [this, done](bool ok, const QString& message) {
      // The dialog's own summary is several lines: its first is the result.
      const QString first = message.section('\n', 0, 0);
      ctx_.status(ok ? done.arg(first) : tr("Compare Object Classifiers stopped: %1").arg(first.isEmpty() ? tr("cancelled") : first), 15000);
    };
  };
  connect(dialog_, &widgets::ClassifierComparison::finished, this, ended(tr("Classifiers compared: %1")));
  connect(dialog_, &widgets::ClassifierComparison::reliabilityFinished, this, ended(tr("Reliability over the recording: %1")));
}

bool CompareObjectClassifiersReaction::eventFilter(QObject* watched, QEvent* event) {
  if (watched == statusProgress_ && event->type() == QEvent::MouseButtonRelease) {
    open();
    return true;
  }
  return Reaction::eventFilter(watched, event);
}

// ---- Export Object Crops ----

ExportObjectCropsReaction::ExportObjectCropsReaction(QAction* action, ReactionContext& context, ModelSource model, SettingsSource settings)
    : Reaction(action, context), model_(std::move(model)), settings_(std::move(settings)) {}

void ExportObjectCropsReaction::updateEnableState() { action()->setEnabled(ctx_.state.recording != nullptr); }

void ExportObjectCropsReaction::onTriggered() {
  const QString f = QFileDialog::getSaveFileName(ctx_.window, tr("Export Object Crops (a new folder)"), "object-crops");
  if (!f.isEmpty()) exportTo(f);
}

bool ExportObjectCropsReaction::exportTo(const QString& folder) {
  const WorkbenchState& s = ctx_.state;
  if (!s.recording) {
    const QString why = tr("Open a recording first: its objects are exported.");
    ctx_.showError(tr("Export object crops"), why);
    Q_EMIT finished(false, why);
    return false;
  }
  if (refuseWhileBusy()) return false;
  // Copies for the worker: the model shown may be replaced while the export runs.
  std::shared_ptr<const ob::ObjectClassifier> classifier;
  if (model_)
    if (const ob::ObjectModel* m = model_()) classifier = std::make_shared<const ob::ObjectClassifier>(m->classifier);
  ob::CropsExportOptions options;
  if (settings_) options.segmentation = settings_();
  const std::string recording = s.recording->folder(), out = folder.toStdString();
  auto summary = std::make_shared<ob::CropsExportSummary>();
  ctx_.tasks->run(
      Lane::Foreground, tr("Exporting object crops"),
      [recording, out, options, classifier, summary](const JobControl& job) {
        const io::RecordingReader reader(recording);
        ob::CropsExportOptions o = options;
        o.classifier = classifier.get();
        *summary = ob::exportObjectCrops(reader, out, o, job);
      },
      [this, folder, summary, named = classifier != nullptr](const widgets::TaskResult& r) {
        QString done = tr("Wrote %n object crop(s) of %1 frame(s) in %2 class folder(s) to %3", nullptr, summary->objects)
                           .arg(summary->frames)
                           .arg(static_cast<int>(summary->perClass.size()))
                           .arg(folder);
        if (!named) done += QStringLiteral(" ") + tr("(no object model: one folder 'object')");
        if (summary->withoutColour) done += QStringLiteral("; ") + tr("%n object(s) without a colour crop left out", nullptr, summary->withoutColour);
        report(tr("Export object crops"), r, done);
      });
  return true;
}

// ---- Export Descriptor Table ----

void ExportDescriptorTableReaction::onTriggered() {
  const QString views = QFileDialog::getExistingDirectory(ctx_.window, tr("Labelled Object Views to Describe"),
                                                          ctx_.state.recording ? QString::fromStdString(ctx_.state.recording->folder()) : QString());
  if (views.isEmpty()) return;
  const QString table = QFileDialog::getSaveFileName(ctx_.window, tr("Export Descriptor Table"), "descriptors.arff",
                                                     tr("ARFF for Weka (*.arff);;CSV (*.csv)"));
  if (!table.isEmpty()) exportTo(views, table);
}

bool ExportDescriptorTableReaction::exportTo(const QString& views, const QString& table) {
  const QString title = tr("Export descriptor table");
  const QString suffix = QFileInfo(table).suffix().toLower();
  QString why;
  if (suffix != QLatin1String("arff") && suffix != QLatin1String("csv"))
    why = tr("%1: the table is written as ARFF (.arff) or CSV (.csv); give one of those endings.").arg(table);
  else if (!QFileInfo(views).exists())
    why = tr("%1: no such folder of labelled object views.").arg(views);
  if (!why.isEmpty()) {
    ctx_.showError(title, why);
    Q_EMIT finished(false, why);
    return false;
  }
  if (refuseWhileBusy()) return false;
  const bool arff = suffix == QLatin1String("arff");
  const std::string in = views.toStdString(), out = table.toStdString();
  struct Summary {
    size_t objects = 0, columns = 0, classes = 0;
    int instances = 0;
  };
  auto summary = std::make_shared<Summary>();
  ctx_.tasks->run(
      Lane::Foreground, tr("Describing object views"),
      [in, out, arff, summary](const JobControl& job) {
        const auto labelled = ob::loadLabelledViews(in, {}, job);
        if (labelled.empty()) throw BadInputError(in, "no labelled object view found");
        const ob::ObjectDatabase db = ob::describeObjects(labelled, ob::allDescriptorKinds(), {}, nullptr, 1, job);
        const ob::FoldPlan plan = ob::assignFolds(db, 10, ob::FoldGrouping::Instance, 1);
        job.checkCancelled();
        if (arff)
          ob::writeDescriptorArff(db, out, plan.foldOf);
        else
          ob::writeDescriptorCsv(db, out, plan.foldOf);
        *summary = {db.entries.size(), db.columnNames().size(), db.classes.size(), db.instanceCount()};
      },
      [this, title, table, summary](const widgets::TaskResult& r) {
        report(title, r,
               tr("Wrote %n object view(s) (%1 classes, %2 instances, %3 columns) to %4", nullptr, static_cast<int>(summary->objects))
                   .arg(static_cast<int>(summary->classes))
                   .arg(summary->instances)
                   .arg(static_cast<int>(summary->columns))
                   .arg(table));
      });
  return true;
}

}  // namespace tof::workbench
