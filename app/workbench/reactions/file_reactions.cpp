#include "app/workbench/reactions/file_reactions.h"

#include <QAction>
#include <QApplication>
#include <QFileDialog>
#include <QInputDialog>
#include <QMessageBox>
#include <QPainter>
#include <QPixmap>
#include <QSaveFile>

#include "app/workbench/controllers/project_controller.h"
#include "app/workbench/workbench_state.h"
#include "core/io/recording.h"
#include "core/project/project.h"
#include "core/synth/demo_project.h"
#include "widgets/common/task_scheduler.h"
#include "widgets/views/point_cloud_view.h"

namespace tof::workbench {
namespace {
QString fromStd(const std::string& s) { return QString::fromStdString(s); }
}  // namespace

void NewProjectReaction::onTriggered() { ctx_.project->openNewProjectDialog(); }

void OpenReaction::onTriggered() {
  const QString dir = QFileDialog::getExistingDirectory(ctx_.window, tr("Open Project or Recording Folder"));
  if (!dir.isEmpty()) ctx_.project->openPath(dir);
}

void SaveProjectAsReaction::updateEnableState() { action()->setEnabled(ctx_.state.project != nullptr); }

void SaveProjectAsReaction::onTriggered() {
  const QString f = QFileDialog::getSaveFileName(ctx_.window, tr("Save Project As (a new folder)"),
                                                 ctx_.state.project ? fromStd(ctx_.state.project->folder) + "-copy" : QString());
  if (!f.isEmpty()) ctx_.project->saveProjectAs(f);
}

void DemoReaction::run() {
  const std::string folder = synth::defaultDemoFolder();
  ctx_.tasks->run(widgets::TaskScheduler::Lane::Foreground, tr("Preparing the demo project"),
                  [folder](const JobControl& job) { synth::ensureDemoProject(folder, job); },
                  [this, folder](const widgets::TaskResult& r) {
                    if (r.ok())
                      ctx_.project->openPath(fromStd(folder));
                    else
                      ctx_.showError(tr("Demo project"), r.message);
                  });
}

void ImportReaction::onTriggered() { ctx_.project->openImport(); }

void AddRecordingReaction::updateEnableState() { action()->setEnabled(ctx_.state.project != nullptr); }

void AddRecordingReaction::onTriggered() {
  const QString dir = QFileDialog::getExistingDirectory(ctx_.window, tr("Add Recording to Project"));
  if (!dir.isEmpty()) ctx_.project->addRecordingToProject(dir);
}

void RemoveRecordingReaction::updateEnableState() {
  const WorkbenchState& s = ctx_.state;
  action()->setEnabled(s.project && s.recording && !s.project->recordings.empty());
}

void RemoveRecordingReaction::onTriggered() {
  const WorkbenchState& s = ctx_.state;
  if (!s.project || !s.recording) return;
  const QString id = fromStd(s.recordingId());
  if (!qApp->property("tof_no_dialogs").toBool() &&
      QMessageBox::question(ctx_.window, tr("Remove Recording"),
                            tr("Remove '%1' from the project? Its recording stays where it is, and its labels stay in the "
                               "project folder until you delete them; adding it again brings them back.")
                                .arg(id)) != QMessageBox::Yes)
    return;
  ctx_.project->removeShownRecording();
}

bool ScreenshotReaction::save(QWidget* window, const QString& file) {
  QSaveFile out(file);  // atomic: the PNG appears whole or not at all
  if (!out.open(QIODevice::WriteOnly)) return false;
  // Layouts changed since the last pass of the event loop (a chart just filled, whose axes and
  // legend are placed on the next LayoutRequest; a status that grew, whose scroll area learns it
  // a pass later) are placed first, so the picture is what the window shows. A layout placed in
  // one pass posts its parent's request, delivered in the next (not in the same call), so the
  // passes go down the nesting (dock, panel, scroll area, contents); passes with nothing posted
  // do nothing. Only layout requests, no other queued work runs here.
  for (int pass = 0; pass < 8; ++pass) QCoreApplication::sendPostedEvents(nullptr, QEvent::LayoutRequest);
  // The 3D views are native OpenGL windows, which a widget grab leaves blank: draw what they show.
  QPixmap shot = window->grab();
  {
    QPainter painter(&shot);
    for (widgets::PointCloudView* v : window->findChildren<widgets::PointCloudView*>())
      if (v->isVisible()) painter.drawImage(QRect(v->mapTo(window, QPoint(0, 0)), v->size()), v->grabFramebuffer());
  }
  if (!shot.save(&out, "PNG")) {
    out.cancelWriting();
    return false;
  }
  return out.commit();
}

void ScreenshotReaction::onTriggered() {
  const QString f = QFileDialog::getSaveFileName(ctx_.window, tr("Save Screenshot"), "tofworkbench.png", tr("PNG images (*.png)"));
  if (!f.isEmpty() && !save(ctx_.window, f)) ctx_.showError(tr("Screenshot"), tr("Could not write %1").arg(f));
}

void MemoryLimitReaction::onTriggered() {
  bool ok = false;
  const int mib = QInputDialog::getInt(ctx_.window, tr("Frame memory limit"),
                                       tr("Resident memory the workbench stays under while it keeps frames of the\n"
                                          "recording in memory for fast browsing (MiB):"),
                                       ctx_.project->memoryLimitMiB(), ProjectController::kMinMemoryLimitMiB, 1 << 20, 256, &ok);
  if (ok) ctx_.project->setMemoryLimitMiB(mib);
}

}  // namespace tof::workbench
