#include "app/workbench/reactions/export_reactions.h"

#include <QAction>
#include <QFileDialog>
#include <QPointer>
#include <memory>
#include <opencv2/core.hpp>

#include "app/workbench/controllers/frame_display.h"
#include "app/workbench/controllers/labelling_controller.h"
#include "app/workbench/software_version.h"
#include "app/workbench/workbench_state.h"
#include "core/error/errors.h"
#include "core/exporters/cloud_export.h"
#include "core/forest/batch_predict.h"
#include "core/forest/model_history.h"
#include "core/forest/pixel_forest.h"
#include "core/io/recording.h"
#include "core/project/label_export.h"
#include "core/project/project.h"
#include "widgets/common/core_error_text.h"
#include "widgets/common/task_scheduler.h"

namespace tof::workbench {
namespace {
using Lane = widgets::TaskScheduler::Lane;
}  // namespace

void ExportModelReaction::onTriggered() {
  const QString f = QFileDialog::getSaveFileName(ctx_.window, tr("Export Model"), "model.tofforest", tr("ToF Workbench models (*.tofforest)"));
  if (!f.isEmpty()) exportTo(f);
}

bool ExportModelReaction::exportTo(const QString& path) {
  const WorkbenchState& s = ctx_.state;
  if (!s.forest.model) {
    ctx_.showError(tr("Export model"), tr("Train a forest first (Labels and Forest panel)."));
    return false;
  }
  try {
    const std::string file = path.toStdString();
    forest::Provenance p = s.forest.model->provenance;  // the provenance only: the forest is not copied
    p.software = softwareVersion();
    if (p.sources.empty() && s.recording) p.sources.push_back(s.recording->folder() + " (painted labels)");
    forest::exportModelWithCard(*s.forest.model, p, file);
    ctx_.status(tr("Wrote %1 and its model card").arg(path), 8000);
    return true;
  } catch (const Error& e) {
    ctx_.showError(tr("Export model"), widgets::coreErrorText(e));
    return false;
  }
}

void ExportPredictionsReaction::onTriggered() {
  const QString f = QFileDialog::getSaveFileName(ctx_.window, tr("Export Predictions (a new folder)"), "predictions");
  if (!f.isEmpty()) exportTo(f);
}

void ExportPredictionsReaction::exportTo(const QString& folder) {
  const WorkbenchState& s = ctx_.state;
  if (!s.forest.model || !s.recording) {
    const QString why = tr("Train a forest first (Labels and Forest panel).");
    ctx_.showError(tr("Export predictions"), why);
    Q_EMIT finished(false, why);
    return;
  }
  if (refuseWhileBusy()) return;
  auto model = s.forest.model;
  const std::string recording = s.recording->folder(), out = folder.toStdString();
  auto frames = std::make_shared<int>(0);
  ctx_.tasks->run(
      Lane::Foreground, tr("Exporting predictions"),
      [model, recording, out, frames](const JobControl& job) {
        const io::RecordingReader reader(recording);
        forest::BatchPredictOptions options;
        options.modelName = "workbench model of " + model->provenance.createdUtc;
        *frames = forest::predictRecording(*model, reader, out, options, job).frames;
      },
      [this, folder, frames](const widgets::TaskResult& r) {
        report(tr("Export predictions"), r, tr("Wrote the predictions of %n frame(s) to %1", nullptr, *frames).arg(folder));
      });
}

void ExportLabelsReaction::onTriggered() {
  const QString f = QFileDialog::getSaveFileName(ctx_.window, tr("Export Labels (a new folder)"), "labels");
  if (!f.isEmpty()) exportTo(f);
}

void ExportLabelsReaction::exportTo(const QString& folder) {
  const WorkbenchState& s = ctx_.state;
  if (!s.project || !s.recording) {
    const QString why = tr("Open a project: labels are painted into projects.");
    ctx_.showError(tr("Export labels"), why);
    Q_EMIT finished(false, why);
    return;
  }
  if (refuseWhileBusy()) return;
  const project::Project project = *s.project;
  const std::string id = s.recordingId(), out = folder.toStdString();
  const int n = s.recording->frameCount(), w = s.recording->rig().tof.width(), h = s.recording->rig().tof.height();
  auto written = std::make_shared<int>(0);
  auto job = [project, id, out, n, w, h, written](const JobControl& control) {
    *written = project::exportLabelImages(project, id, n, w, h, out, false, control);
  };
  auto ended = [this, folder, written](const widgets::TaskResult& r) {
    report(tr("Export labels"), r, tr("Wrote the labels of %n frame(s) to %1", nullptr, *written).arg(folder));
  };
  // Every stroke on disk first: the export starts when the writes asked for so far have ended.
  QPointer<ExportLabelsReaction> self(this);
  ctx_.tasks->afterWrites([self, job, ended] {
    if (!self) return;
    if (self->ctx_.tasks->isBusy(Lane::Foreground)) {  // a job started meanwhile
      ended({widgets::TaskResult::Status::Failed, tr("busy")});
      return;
    }
    self->ctx_.tasks->run(Lane::Foreground, tr("Exporting labels"), job, ended);
  });
}

void ExportFrameCloudReaction::onTriggered() {
  const QString f = QFileDialog::getSaveFileName(ctx_.window, tr("Export Frame Cloud"), QString("frame%1.ply").arg(ctx_.state.shownFrame),
                                                 tr("Point clouds (*.ply *.pcd)"));
  if (!f.isEmpty()) exportTo(f);
}

bool ExportFrameCloudReaction::exportTo(const QString& path) {
  const WorkbenchState& s = ctx_.state;
  if (!s.frame) return false;
  try {
    exporters::CloudFields fields;
    fields.points = s.points;
    fields.colour = ctx_.display->registeredColourNow();
    const cv::Mat predicted = s.shownPrediction();
    if (!predicted.empty() && s.forest.model) {
      fields.labels = predicted;
      if (s.forest.posterior.size() == predicted.size()) {
        fields.posterior = s.forest.posterior;
        for (const auto& c : s.forest.model->classes.classes()) fields.classNames.push_back(c.name);
      }
    } else if (!s.labels.empty() && cv::countNonZero(s.labels) > 0) {
      fields.labels = s.labels;
    } else {
      fields.labels = s.frame->groundTruth;
    }
    const long n = exporters::writeCloud(path.toStdString(), fields);
    ctx_.status(tr("Wrote %1 (%2 points)").arg(path).arg(n), 8000);
    return true;
  } catch (const Error& e) {
    ctx_.showError(tr("Export frame cloud"), widgets::coreErrorText(e));
    return false;
  }
}

}  // namespace tof::workbench
