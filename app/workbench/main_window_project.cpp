// The main window's project menu: New Project, Save Project As, Open Recent, Add Recording to
// Project, Remove Recording from Project, and the Labels panel's "create a project" click. The
// work itself is core's (core/project/project_setup.h), the same as `tofcli project`.
#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDir>
#include <QFileDialog>
#include <QMessageBox>
#include <QFileInfo>
#include <QLabel>
#include <QMenu>
#include <QSettings>
#include <QStatusBar>
#include <QThreadPool>
#include <QUndoStack>
#include <filesystem>
#include <vector>

#include "app/workbench/main_window.h"

#include "app/workbench/controllers/frame_display.h"
#include "app/workbench/controllers/labelling_controller.h"
#include "widgets/common/task_scheduler.h"
#include "core/error/errors.h"
#include "core/io/frame_cache.h"
#include "core/io/recording.h"
#include "core/project/project.h"
#include "core/project/project_setup.h"
#include "widgets/browser/frame_browser.h"
#include "widgets/browser/timeline_strip.h"
#include "widgets/common/task_runner.h"
#include "widgets/labelling/label_panel.h"
#include "widgets/project/new_project_dialog.h"
#include "widgets/views/frame_image_view.h"
#include "widgets/views/point_cloud_view.h"

namespace fs = std::filesystem;

namespace tof::workbench {
namespace {

QString fromStd(const std::string& s) { return QString::fromStdString(s); }

constexpr int kRecentCount = 10;
const char* const kRecentKey = "files/recent";

/// The first of BASE, BASE-2, BASE-3, ... that can take a project (BASE if none can).
QString firstFreeFolder(const QString& base) {
  for (int n = 1; n < 100; ++n) {
    const QString candidate = n == 1 ? base : QString("%1-%2").arg(base).arg(n);
    if (whyNoNewProject(candidate.toStdString()).empty()) return candidate;
  }
  return base;
}

/// RECORDING-project beside the recording (or -2, -3, ...).
QString projectFolderBeside(const QString& recording) {
  const QFileInfo info(QDir::cleanPath(recording));
  return firstFreeFolder(info.absolutePath() + "/" + info.fileName() + "-project");
}

}  // namespace

void MainWindow::openNewProjectDialog() {
  const QString shown = state_.recording && !state_.project ? fromStd(state_.recording->folder()) : QString();
  const QString start = shown.isEmpty() ? firstFreeFolder(QDir::homePath() + "/tofworkbench-project") : projectFolderBeside(shown);
  widgets::NewProjectDialog dialog(start, shown, this);
  if (state_.recording && !state_.project && !state_.recording->info().classes.empty()) {
    QStringList names;
    for (const auto& c : state_.recording->info().classes.classes()) names << fromStd(c.name);
    dialog.setClassNames(names.join(", "));
  }
  if (dialog.exec() != QDialog::Accepted) return;
  try {
    newProject(dialog.folder(), dialog.projectName(), dialog.classes(), dialog.addShownRecording() ? shown : QString());
  } catch (const Error& e) {
    showError(tr("New Project"), fromStd(e.what()));
  }
}

bool MainWindow::newProject(const QString& folder, const QString& name, const ClassTable& classes, const QString& recording) {
  try {
    // The recording is checked before the project folder exists: a bad one leaves nothing.
    if (!recording.isEmpty()) (void)RecordingReader(recording.toStdString());
    Project p = createProject(folder.toStdString(), name.toStdString(), classes);
    if (!recording.isEmpty()) addRecording(p, recording.toStdString());
  } catch (const Error& e) {
    showError(tr("New Project"), fromStd(e.what()));
    return false;
  }
  const int frame = std::max(0, currentFrame());
  const bool keepFrame = !recording.isEmpty() && state_.recording && fs::path(state_.recording->folder()) == fs::path(recording.toStdString());
  if (!openPath(folder)) return false;
  if (keepFrame) browser_->setCurrentFrame(frame);
  statusBar()->showMessage(tr("Made the project %1 in %2").arg(fromStd(state_.project->name), folder), 15000);
  return true;
}

bool MainWindow::createProjectForShownRecording() {
  if (state_.project || !state_.recording) return false;
  const QString shown = fromStd(state_.recording->folder());
  const QString folder = projectFolderBeside(shown);
  if (!whyNoNewProject(folder.toStdString()).empty()) {
    // Beside the recording cannot be written (a read-only dataset folder): ask where.
    openNewProjectDialog();
    return state_.project != nullptr;
  }
  // Painting needs at least two classes to train on: the recording's ground truth has them, or
  // the simplest pair.
  ClassTable classes = state_.recording->info().classes;
  if (classes.size() < 2) classes = classesFromNames({"background", "object"});
  return newProject(folder, QFileInfo(shown).fileName(), classes, shown);
}

bool MainWindow::saveProjectAs(const QString& folder) {
  if (!state_.project) {
    showError(tr("Save Project As"), tr("No project is open (File > New Project makes one)."));
    return false;
  }
  // Every painted label on disk before it is copied. (Still a wait on the GUI thread, as is the
  // copy itself: Save Project As is the next to move into the background.)
  tasks_->drainWrites(-1);
  try {
    (void)tof::saveProjectAs(*state_.project, folder.toStdString());
  } catch (const Error& e) {
    showError(tr("Save Project As"), fromStd(e.what()));
    return false;
  }
  const int recording = state_.recordingIndex, frame = std::max(0, currentFrame());
  if (!openPath(folder)) return false;
  if (recording != state_.recordingIndex) selectRecording(recording);
  browser_->setCurrentFrame(frame);
  statusBar()->showMessage(tr("Saved a copy of the project in %1; it is the project open now").arg(folder), 15000);
  return true;
}

bool MainWindow::addRecordingToProject(const QString& folder) {
  if (!state_.project) {
    showError(tr("Add Recording"), tr("No project is open: File > New Project makes one (it can add the recording shown)."));
    return false;
  }
  if (!fs::exists(fs::path(folder.toStdString()) / recordingManifestName())) {
    // Another format: the import dialog converts it, then adds it.
    openImport(folder);
    return false;
  }
  try {
    addRecording(*state_.project, folder.toStdString());
  } catch (const Error& e) {
    showError(tr("Cannot add the recording"), fromStd(e.what()));
    return false;
  }
  refreshRecordingChooser();
  updateProjectActions();
  return selectRecording(static_cast<int>(state_.project->recordings.size()) - 1);
}

bool MainWindow::removeShownRecording() {
  if (!state_.project || !state_.recording || state_.recordingIndex < 0 || state_.recordingIndex >= static_cast<int>(state_.project->recordings.size()))
    return false;
  const int removedAt = state_.recordingIndex;
  const std::string id = state_.project->recordings[static_cast<size_t>(removedAt)].id;
  // Its stroke and labels saved under its own id while it is still the recording shown.
  releaseShownRecording();
  try {
    removeRecording(*state_.project, id);
  } catch (const Error& e) {
    showError(tr("Remove Recording"), fromStd(e.what()));
    selectRecording(removedAt);  // nothing changed: show it again
    return false;
  }
  undo_->clear();  // its edits belong to a recording that is gone from the project
  refreshRecordingChooser();
  updateProjectActions();
  const QString said = tr("Removed '%1' from the project; its labels stay in %2").arg(fromStd(id), fromStd(labelFolder(*state_.project, id)));
  // The recording that took its place, else the ones before it, else the ones after: the first that opens.
  const int n = static_cast<int>(state_.project->recordings.size());
  std::vector<int> order;
  for (int i = removedAt; i < n; ++i) order.push_back(i);
  for (int i = std::min(removedAt, n) - 1; i >= 0; --i) order.push_back(i);
  for (int i : order) {
    try {
      auto reader = openRecordingChecked(state_.project->recordingPath(state_.project->recordings[static_cast<size_t>(i)]));
      state_.recordingIndex = i;
      showRecording(std::move(reader));
      refreshRecordingChooser();
      statusBar()->showMessage(said, 15000);
      return true;
    } catch (const Error&) {  // moved or broken: try the next; the chooser still lists it
    }
  }
  state_.recordingIndex = 0;
  showNoRecording(n == 0 ? tr("No recording yet: File > Add Recording to Project") : tr("None of the project's recordings can be read"));
  statusBar()->showMessage(said, 15000);
  return true;
}

bool MainWindow::relocateRecording(const QString& id, const QString& folder) {
  if (!state_.project) return false;
  try {
    tof::relocateRecording(*state_.project, id.toStdString(), folder.toStdString());
  } catch (const Error& e) {
    showError(tr("Locate Recording"), fromStd(e.what()));
    return false;
  }
  for (size_t i = 0; i < state_.project->recordings.size(); ++i)
    if (state_.project->recordings[i].id == id.toStdString()) return selectRecording(static_cast<int>(i));
  return false;
}

void MainWindow::offerToLocate(const QStringList& ids) {
  if (qApp->property("tof_no_dialogs").toBool()) return;  // nobody to answer (tests, screenshots)
  for (const QString& id : ids) {
    const ProjectRecording* r = state_.project ? state_.project->findRecording(id.toStdString()) : nullptr;
    if (!r) continue;
    const QString where = fromStd(state_.project->recordingPath(*r));
    if (QMessageBox::question(this, tr("Recording Not Found"),
                              tr("The project's recording '%1' is not at %2 (moved or deleted?). Its labels are kept. "
                                 "Locate the recording now?")
                                  .arg(id, where)) != QMessageBox::Yes)
      continue;
    const QString folder = QFileDialog::getExistingDirectory(this, tr("Where is '%1' now?").arg(id), QFileInfo(where).absolutePath());
    if (!folder.isEmpty()) relocateRecording(id, folder);
  }
}

void MainWindow::showNoRecording(const QString& why) {
  releaseShownRecording();
  state_.labels.release();
  state_.labelsReadable = false;
  state_.points.release();
  display_->frameShown();  // no frame: no registered colour, no preprocessing result
  display_->imageView()->setImage(QImage());
  display_->cloudView()->setCloud(cv::Mat(), cv::Mat());
  frameLabel_->setText(why);
  updateTitle();
  labelling_->updatePaintMode();
  updateProjectActions();
}

void MainWindow::refreshRecordingChooser() {
  recordingBox_->blockSignals(true);
  recordingBox_->clear();
  if (state_.project)
    for (const auto& r : state_.project->recordings) recordingBox_->addItem(fromStd(r.id));
  if (state_.project && state_.recordingIndex < recordingBox_->count()) recordingBox_->setCurrentIndex(state_.recordingIndex);
  recordingBox_->blockSignals(false);
  recordingAction_->setVisible(state_.project && state_.project->recordings.size() > 1);
}

void MainWindow::updateProjectActions() {
  if (!saveAsAction_) return;
  saveAsAction_->setEnabled(state_.project != nullptr);
  addRecordingAction_->setEnabled(state_.project != nullptr);
  removeRecordingAction_->setEnabled(state_.project && state_.recording && !state_.project->recordings.empty());
}

QStringList MainWindow::recentPaths() const {
  return QSettings("ToFWorkbench", "tofworkbench").value(kRecentKey).toStringList();
}

void MainWindow::rememberRecent(const QString& path) {
  const QString clean = QFileInfo(path).absoluteFilePath();
  QStringList list = recentPaths();
  list.removeAll(clean);
  list.prepend(clean);
  while (list.size() > kRecentCount) list.removeLast();
  QSettings("ToFWorkbench", "tofworkbench").setValue(kRecentKey, list);
}

void MainWindow::fillRecentMenu() {
  recentMenu_->clear();
  const QStringList list = recentPaths();
  for (const QString& path : list) {
    const bool there = QFileInfo::exists(path + "/project.json") || QFileInfo::exists(path + "/recording.json");
    QAction* a = recentMenu_->addAction(there ? path : tr("%1 (not found)").arg(path), this, [this, path] { openPath(path); });
    a->setEnabled(there);
  }
  if (list.isEmpty()) recentMenu_->addAction(tr("(nothing opened yet)"))->setEnabled(false);
  recentMenu_->addSeparator();
  recentMenu_->addAction(tr("Clear the List"), this, [] { QSettings("ToFWorkbench", "tofworkbench").remove(kRecentKey); })
      ->setEnabled(!list.isEmpty());
}

}  // namespace tof::workbench
