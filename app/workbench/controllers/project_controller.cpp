#include "app/workbench/controllers/project_controller.h"

#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QMenu>
#include <QMessageBox>
#include <QPointer>
#include <QSettings>
#include <QUndoStack>
#include <algorithm>
#include <filesystem>
#include <set>
#include <utility>
#include <vector>

#include "app/workbench/controllers/frame_display.h"
#include "app/workbench/controllers/labelling_controller.h"
#include "app/workbench/controllers/training_controller.h"
#include "app/workbench/workbench_state.h"
#include "core/error/errors.h"
#include "core/geometry/point_cloud.h"
#include "core/imaging/colour_map.h"
#include "core/io/frame_cache.h"
#include "core/io/recording.h"
#include "core/memory/allocator.h"
#include "core/project/project.h"
#include "core/project/project_lock.h"
#include "core/session/project_session.h"
#include "core/project/project_setup.h"
#include "widgets/common/core_error_text.h"
#include "widgets/browser/frame_browser.h"
#include "widgets/browser/timeline_strip.h"
#include "widgets/common/task_scheduler.h"
#include "widgets/common/thread_handoff.h"
#include "widgets/importing/import_dialog.h"
#include "widgets/labelling/label_panel.h"
#include "widgets/project/new_project_dialog.h"
#include "widgets/views/frame_image_view.h"
#include "widgets/views/point_cloud_view.h"

namespace fs = std::filesystem;

namespace tof::workbench {
namespace {

QString fromStd(const std::string& s) { return QString::fromStdString(s); }

/// Frames of more pixel bytes than this (every stream; a 4K colour image alone is 25 MB, its
/// PNG decodes in 100-300 ms) are never waited for on the GUI thread, even when stepped through
/// one at a time: the view keeps the frame before until the loading thread has decoded it.
constexpr std::size_t kWaitedForFrameBytes = std::size_t(16) << 20;

std::size_t framePixelBytes(const Rig& rig) {
  std::size_t bytes = static_cast<std::size_t>(rig.tof.width()) * rig.tof.height() * (4 + 2 + 2);  // depth, amplitude, confidence
  for (const ColourCamera& c : rig.colour) bytes += static_cast<std::size_t>(c.camera.width()) * c.camera.height() * 3;
  return bytes;
}

constexpr int kRecentCount = 10;
const char* const kRecentKey = "files/recent";

/// The first of BASE, BASE-2, BASE-3, ... that can take a project (BASE if none can).
QString firstFreeFolder(const QString& base) {
  for (int n = 1; n < 100; ++n) {
    const QString candidate = n == 1 ? base : QString("%1-%2").arg(base).arg(n);
    if (project::whyNoNewProject(candidate.toStdString()).empty()) return candidate;
  }
  return base;
}

/// RECORDING-project beside the recording (or -2, -3, ...).
QString projectFolderBeside(const QString& recording) {
  const QFileInfo info(QDir::cleanPath(recording));
  return firstFreeFolder(info.absolutePath() + "/" + info.fileName() + "-project");
}

}  // namespace

ProjectController::ProjectController(WorkbenchState& state, Parts parts, QObject* parent)
    : QObject(parent),
      s_(state),
      display_(parts.display),
      labelling_(parts.labelling),
      training_(parts.training),
      tasks_(parts.tasks),
      undo_(parts.undo),
      browser_(parts.browser),
      timeline_(parts.timeline),
      labelPanel_(parts.labelPanel),
      frameLabel_(parts.frameLabel),
      window_(parts.window) {
  memoryLimitBytes_ = static_cast<std::size_t>(
                          std::clamp(QSettings("ToFWorkbench", "tofworkbench").value("frames/memoryLimitMiB", 2048).toInt(), kMinMemoryLimitMiB, 1 << 20))
                      << 20;
  recordingBox_ = new QComboBox(window_);
  recordingBox_->setObjectName("recordingChooser");
  recordingBox_->setToolTip(tr("Recording of the project to show"));
  recordingBox_->setMinimumContentsLength(12);
  connect(recordingBox_, qOverload<int>(&QComboBox::activated), this, &ProjectController::selectRecording);
}

ProjectController::~ProjectController() = default;

void ProjectController::setRecordingChooserAction(QAction* action) {
  recordingAction_ = action;
  recordingAction_->setVisible(false);
}

void ProjectController::updateTitle() {
  QString t = tr("ToF Workbench");
  if (s_.project) t = QString("%1 - %2").arg(fromStd(s_.project->name), t);
  if (s_.recording) t = QString("%1 [%2]").arg(t, fromStd(s_.recording->info().name));
  Q_EMIT titleChanged(t);
}

bool ProjectController::openPath(const QString& path, std::function<void(bool)> opened) {
  // The project open now is closed after the writes posted for it (its journal's checkpoints
  // among them). A class edit being written rewrites every label file, ~20 ms a frame: the open
  // waits for the writing lane instead of the GUI thread.
  if (!waitingOpen_.isEmpty() || (s_.session && labelling_->classEditRunning())) {
    const bool waiting = !waitingOpen_.isEmpty();
    auto replaced = std::exchange(waitingOpened_, std::move(opened));
    waitingOpen_ = path;
    Q_EMIT message(tr("Finishing the class edit before opening %1...").arg(QFileInfo(QDir::cleanPath(path)).fileName()), 0);
    if (replaced) replaced(false);  // the open asked for last wins
    if (!waiting) openAfterWrites();
    return true;
  }
  const bool ok = openNow(path);
  if (opened) opened(ok);
  return ok;
}

void ProjectController::openAfterWrites() {
  QPointer<ProjectController> self(this);
  // Runs after the class edit's own ending (the lane hands them to the GUI thread in order).
  tasks_->afterWrites([self] {
    if (!self || self->waitingOpen_.isEmpty()) return;
    if (self->s_.session && self->labelling_->classEditRunning()) {  // an edit that waited for it started
      self->openAfterWrites();
      return;
    }
    const QString path = std::exchange(self->waitingOpen_, QString());
    auto opened = std::exchange(self->waitingOpened_, {});
    const bool ok = self->openNow(path);
    if (!ok) Q_EMIT self->message(QString(), 1);  // not "Finishing ..." any more: the failure said why
    if (opened) opened(ok);
  });
}

bool ProjectController::openNow(const QString& path) {
  namespace fs = std::filesystem;
  const std::string p = path.toStdString();
  QString missing;  // a project's recordings that cannot be read, said in the status bar
  QStringList missingIds;
  QString journalNote;  // label edits recovered from the project's journal, or why it is off
  try {
    if (fs::exists(project::projectManifestPath(p))) {
      auto session = std::make_unique<session::ProjectSession>(project::loadProject(p), labelling_->labelWriter());
      project::Project* project = &session->project();
      // One writer of a project: another window (or tofcli) that has it is named, and nothing
      // here changes. Opened again in this window, the lock held stays.
      std::error_code same;
      const bool reopened = lock_ && lock_->held() && fs::equivalent(lock_->folder(), p, same);
      std::unique_ptr<project::ProjectLock> lock;
      if (!reopened) {
        lock = std::make_unique<project::ProjectLock>(p, "tofworkbench");
        if (lock->outcome() == project::ProjectLock::Outcome::InUse) {
          const project::ProjectLockHolder& h = lock->holder();
          Q_EMIT failed(tr("Cannot open"),
                        h.known() ? tr("%1 is open in another program: %2 (pid %3 on host %4, since %5). Close it there first: "
                                       "two windows writing one project would overwrite each other's labels. Nothing was changed.")
                                        .arg(path, fromStd(h.program))
                                        .arg(h.pid)
                                        .arg(fromStd(h.host), fromStd(h.sinceUtc))
                                  : tr("%1 is open in another program (its lock file %2 does not say which). Close it there "
                                       "first: two windows writing one project would overwrite each other's labels. Nothing "
                                       "was changed.")
                                        .arg(path, fromStd(project::projectLockPath(p))));
          return false;
        }
      }
      // The first recording that opens is shown; one that moved does not keep the project shut.
      std::unique_ptr<io::RecordingReader> reader;
      int index = 0;
      QStringList problems;
      std::set<std::string> reported;
      // Every recording whose manifest is not where the project says (moved or deleted).
      for (const project::RecordingStatus& st : project::recordingStatus(*project))
        if (!st.found) {
          missingIds << fromStd(st.id);
          problems << fromStd(st.id + ": " + st.problem);
          reported.insert(st.id);
        }
      for (size_t i = 0; i < project->recordings.size() && !reader; ++i) {
        if (reported.count(project->recordings[i].id)) continue;
        try {
          reader = openRecordingChecked(project->recordingPath(project->recordings[i]));
          index = static_cast<int>(i);
        } catch (const Error& e) {  // there, but broken: the message names the file
          problems << fromStd(project->recordings[i].id + ": " + e.what());
          reported.insert(project->recordings[i].id);
        }
      }
      missing = problems.join("; ");
      releaseShownRecording();  // a stroke in progress is saved into the project it was painted in
      if (!reopened) lock_ = std::move(lock);
      s_.projectReadOnly = lock_->outcome() == project::ProjectLock::Outcome::ReadOnly ? lock_->problem() : std::string();
      // The journal of the project open before (perhaps this one, reopened) is done with first:
      // its checkpoints run on the writing lane, after the writes posted before them.
      if (s_.session) s_.session->labels().closeJournal(s_.projectReadOnly.empty());
      s_.session = std::move(session);
      s_.project = project;
      // Before a frame's labels are read; a folder that cannot be written gets no journal and no recovery into it.
      journalNote = labelling_->sessionOpened(s_.projectReadOnly.empty());
      if (!s_.projectReadOnly.empty()) {
        journalNote = tr("Its folder cannot be written (%1): you can look at everything, but nothing painted, no class "
                         "and no model can be saved in it. File > Save Project As makes a copy that can.")
                          .arg(fromStd(s_.projectReadOnly));
      }
      s_.recordingIndex = index;
      undo_->clear();
      labelPanel_->setClasses(s_.project->classes);
      training_->loadHistory();
      if (reader)
        showRecording(std::move(reader));
      else
        showNoRecording(s_.project->recordings.empty() ? tr("No recording yet: File > Add Recording to Project")
                                                     : tr("None of the project's recordings can be read"));
    } else if (fs::exists(fs::path(p) / io::recordingManifestName())) {
      auto reader = openRecordingChecked(p);
      releaseShownRecording();
      s_.project = nullptr;
      s_.session.reset();  // its journal with it: edits of a recording alone are not journaled
      lock_.reset();
      s_.projectReadOnly.clear();
      s_.recordingIndex = 0;
      undo_->clear();
      training_->clearHistory();
      labelPanel_->setClasses(reader->info().classes);
      showRecording(std::move(reader));
    } else if (path.contains(QChar::ReplacementCharacter)) {
      // Qt reads file names as UTF-8: a folder named in another encoding (Latin-1 unpacked from
      // an old archive) comes with U+FFFD in its name, and no such folder is there.
      throw FileNotFoundError(p, "its name is not UTF-8 text (a byte shown as \xef\xbf\xbd), which the workbench cannot open: "
                                 "rename it, e.g. convmv -f latin1 -t utf8 --notest");
    } else {
      throw FileNotFoundError(p, "neither a project (project.json) nor a recording (recording.json)");
    }
  } catch (const Error& e) {
    Q_EMIT failed(tr("Cannot open"), widgets::coreErrorText(e));
    return false;
  }
  refreshRecordingChooser();
  rememberRecent(path);
  updateProjectActions();
  labelling_->updatePaintMode();
  if (!missing.isEmpty()) {
    Q_EMIT message(tr("Opened %1; cannot read: %2").arg(path, missing) + (journalNote.isEmpty() ? QString() : ' ' + journalNote), 30000);
    offerToLocate(missingIds);
  } else if (!journalNote.isEmpty()) {
    Q_EMIT message(tr("Opened %1. %2").arg(path, journalNote), 30000);
  } else {
    Q_EMIT message(tr("Opened %1").arg(path), 5000);
  }
  return true;
}

void ProjectController::openImport(const QString& source) {
  const QString target = s_.project ? fromStd((std::filesystem::path(s_.project->folder) / "recordings").string()) : QString();
  auto* dialog = new widgets::ImportDialog(target, s_.project != nullptr, window_);
  dialog->setAttribute(Qt::WA_DeleteOnClose);
  connect(dialog, &widgets::ImportDialog::importFinished, this, [this, dialog](bool ok) {
    if (ok) addImportedRecording(dialog->importedFolder(), dialog->addToProject());
  });
  if (!source.isEmpty()) dialog->setSource(source);
  dialog->open();
}

bool ProjectController::addImportedRecording(const QString& folder, bool toProject) {
  if (!toProject || !s_.project) return openPath(folder);
  return addRecordingToProject(folder);
}

int ProjectController::applyRigToProject(const Rig& rig) {
  if (!s_.recording) return 0;
  std::vector<std::string> folders;
  if (s_.project)
    for (const auto& r : s_.project->recordings) folders.push_back(s_.project->recordingPath(r));
  else
    folders.push_back(s_.recording->folder());
  int applied = 0;
  QStringList skipped;
  for (const auto& f : folders) {
    try {
      io::applyRigToRecording(rig, f);
      ++applied;
    } catch (const Error& e) {
      skipped << widgets::coreErrorText(e);  // another rig's recording: left as it was
    }
  }
  // Show the recording again: registration and 3D now use the new calibration.
  const int frame = std::max(0, s_.shownFrame);
  try {
    showRecording(openRecordingChecked(s_.recording->folder()));
    browser_->setCurrentFrame(frame);
  } catch (const Error& e) {
    Q_EMIT failed(tr("Cannot reopen the recording"), widgets::coreErrorText(e));
  }
  QString said = tr("The calibration is used by %n recording(s)", nullptr, applied);
  if (!skipped.isEmpty()) said += tr("; left alone (other cameras): %1").arg(skipped.join("; "));
  Q_EMIT message(said, 15000);
  return applied;
}

std::unique_ptr<io::RecordingReader> ProjectController::openRecordingChecked(const std::string& folder) {
  auto reader = std::make_unique<io::RecordingReader>(folder);
  if (reader->frameCount() == 0) throw BadInputError(folder, "the recording has no frames");
  (void)reader->readFrame(0);  // fail here, before anything on screen changes
  return reader;
}

void ProjectController::releaseShownRecording() {
  labelling_->releaseRecording();  // its stroke finished, every label written
  training_->releaseRecording();
  tasks_->dataChanged();
  s_.frame.reset();
  s_.shownFrame = s_.pendingFrame = -1;
  timeline_->setRecording(nullptr);  // a thumbnail still being read keeps its reader and is dropped
  browser_->setRecording(nullptr);
  if (s_.frameCache) {
    // Its loading thread may be inside a read (at 640x480 about 25 ms, with 4K colour hundreds):
    // the cache ends on the scheduler's retiring thread, which waits for that read, holding the
    // reader it reads through until then. Its frames go now (the next cache's budget is measured
    // without them) and it shows nothing more.
    s_.frameCache->setReadyCallback({});
    s_.frameCache->clear();
    struct Retired {
      std::shared_ptr<io::RecordingReader> reader;
      std::unique_ptr<io::FrameCache> cache;  // destroyed first: it reads through the reader
    };
    tasks_->retire(std::make_shared<Retired>(Retired{s_.recording, std::move(s_.frameCache)}));
  }
  s_.recording.reset();
}

void ProjectController::showRecording(std::unique_ptr<io::RecordingReader> reader) {
  releaseShownRecording();
  s_.recording = std::move(reader);
  s_.frameCache = std::make_unique<io::FrameCache>(*s_.recording, memory::frameCacheBudget(memoryLimitBytes_, memory::residentBytes()));
  if (frameRead_) s_.frameCache->setFrameRead(frameRead_);
  QPointer<ProjectController> self(this);
  // Weak: a callback posted just before the recording was let go finds it gone, or another.
  std::weak_ptr<io::RecordingReader> shown = s_.recording;
  s_.frameCache->setReadyCallback([self, shown](int index, bool) {
    // On the loader's thread: show it on the GUI thread, if still wanted.
    widgets::postTo(self, [self, shown, index] {
      const auto still = shown.lock();
      if (self && still && self->s_.recording == still && self->s_.pendingFrame == index) self->showFrame(index);
    });
  });
  browser_->setRecording(s_.recording.get());
  timeline_->setRecording(s_.recording);
  labelPanel_->suggestBrushFor(s_.recording->rig().tof.width(), s_.recording->rig().tof.height());
  display_->recordingShown();
  updateTitle();
  browser_->setCurrentFrame(0);
  checkDepthRange();
}

void ProjectController::checkDepthRange() {
  // 16-bit millimetre depth whose first frames never exceed 255 mm: 8-bit depth saved as 16-bit,
  // or a scale lost on the way. Decoding those frames takes tens of milliseconds at 640x480.
  recordingWarning_.clear();
  if (!s_.recording) return;
  if (tasks_->isBusy(widgets::TaskScheduler::Lane::Checks)) {  // the recording before's: this one's when it ends
    checkPending_ = true;
    tasks_->cancel(widgets::TaskScheduler::Lane::Checks);
    return;
  }
  checkPending_ = false;
  const std::string folder = s_.recording->folder();
  auto warning = std::make_shared<std::string>();
  tasks_->run(
      widgets::TaskScheduler::Lane::Checks, tr("Checking the recording's depth"),
      [folder, warning](const JobControl&) { *warning = io::depthRangeWarning(io::RecordingReader(folder)); },
      [this, folder, warning](const widgets::TaskResult& r) {
        if (checkPending_) {
          checkDepthRange();
          return;
        }
        if (!r.ok() || !s_.recording || s_.recording->folder() != folder) return;
        if (!warning->empty()) {
          recordingWarning_ = tr("Check the depth of this recording: %1").arg(QString::fromStdString(*warning));
          Q_EMIT message(recordingWarning_, 30000);
        }
        Q_EMIT recordingChecked(recordingWarning_);
      });
}

bool ProjectController::selectRecording(int index) {
  if (!s_.project || index < 0 || index >= static_cast<int>(s_.project->recordings.size())) return false;
  try {
    auto reader = openRecordingChecked(s_.project->recordingPath(s_.project->recordings[static_cast<size_t>(index)]));
    releaseShownRecording();  // before the index moves: a stroke in progress belongs to the old recording
    s_.recordingIndex = index;
    showRecording(std::move(reader));
  } catch (const Error& e) {
    Q_EMIT failed(tr("Cannot open recording"), widgets::coreErrorText(e));
    recordingBox_->blockSignals(true);  // the chooser keeps naming what is shown
    recordingBox_->setCurrentIndex(s_.recording ? s_.recordingIndex : -1);
    recordingBox_->blockSignals(false);
    return false;
  }
  recordingBox_->blockSignals(true);
  recordingBox_->setCurrentIndex(index);
  recordingBox_->blockSignals(false);
  return true;
}

int ProjectController::memoryLimitMiB() const { return static_cast<int>(memoryLimitBytes_ >> 20); }

void ProjectController::setMemoryLimitMiB(int mib) {
  mib = std::clamp(mib, kMinMemoryLimitMiB, 1 << 20);
  memoryLimitBytes_ = static_cast<std::size_t>(mib) << 20;
  QSettings("ToFWorkbench", "tofworkbench").setValue("frames/memoryLimitMiB", mib);
  if (s_.frameCache) {
    // What the process holds besides the cached frames is the baseline.
    const std::size_t cached = s_.frameCache->stats().residentBytes, now = memory::residentBytes();
    s_.frameCache->setLimitBytes(memory::frameCacheBudget(memoryLimitBytes_, now > cached ? now - cached : 0));
  }
  Q_EMIT message(tr("Frames kept in memory: up to %1 MiB in all").arg(mib), 5000);
}

void ProjectController::showFrame(int index) {
  if (!s_.recording || !s_.frameCache) return;
  labelling_->onStrokeFinished();  // PageDown during a drag: the stroke so far stays with its own frame
  labelling_->cancelPolygon();     // its corners belong to the frame they were clicked on
  std::shared_ptr<const io::Frame> next;
  const bool scrubbing = browser_->isScrubbing() || timeline_->isScrubbing() || framePixelBytes(s_.recording->rig()) > kWaitedForFrameBytes;
  try {
    // While scrubbing (and for big frames always), never wait for the disk: show what is
    // loaded, the rest when it arrives.
    next = scrubbing ? s_.frameCache->tryGet(index) : s_.frameCache->get(index);
  } catch (const Error& e) {
    // The views keep the last good frame; the message names the broken file.
    s_.pendingFrame = -1;
    Q_EMIT failed(tr("Cannot read frame"), widgets::coreErrorText(e));
    return;
  }
  if (!next) {
    s_.pendingFrame = index;
    frameLabel_->setText(tr("Frame %1 / %2   loading...").arg(index).arg(s_.recording->frameCount()));
    timeline_->setCurrentFrame(index);
    return;
  }
  s_.pendingFrame = -1;
  s_.frame = std::move(next);
  s_.shownFrame = index;
  timeline_->setCurrentFrame(index);
  s_.points = geometry::backProject(s_.frame->depth, s_.recording->rig().tof);
  display_->frameShown();  // its colour registered, its preprocessing
  frameLabel_->setText(tr("Frame %1 / %2   valid depth %3 %")
                           .arg(index)
                           .arg(s_.recording->frameCount())
                           .arg(100.0 * io::countValidDepth(s_.frame->depth) / static_cast<double>(s_.frame->depth.total()), 0, 'f', 1));
  labelling_->frameShown(index);
  labelling_->updatePaintMode();
  display_->refresh2D(display_->autoWindow());
  display_->refresh3D();
  training_->frameShown(index);
  Q_EMIT frameShown(index);
}


void ProjectController::openNewProjectDialog() {
  const QString shown = s_.recording && !s_.project ? fromStd(s_.recording->folder()) : QString();
  const QString start = shown.isEmpty() ? firstFreeFolder(QDir::homePath() + "/tofworkbench-project") : projectFolderBeside(shown);
  widgets::NewProjectDialog dialog(start, shown, window_);
  if (s_.recording && !s_.project && !s_.recording->info().classes.empty()) {
    QStringList names;
    for (const auto& c : s_.recording->info().classes.classes()) names << fromStd(c.name);
    dialog.setClassNames(names.join(", "));
  }
  if (dialog.exec() != QDialog::Accepted) return;
  try {
    newProject(dialog.folder(), dialog.projectName(), dialog.classes(), dialog.addShownRecording() ? shown : QString());
  } catch (const Error& e) {
    Q_EMIT failed(tr("New Project"), widgets::coreErrorText(e));
  }
}

bool ProjectController::newProject(const QString& folder, const QString& name, const labels::ClassTable& classes, const QString& recording) {
  try {
    // The recording is checked before the project folder exists: a bad one leaves nothing.
    if (!recording.isEmpty()) (void)io::RecordingReader(recording.toStdString());
    project::Project p = project::createProject(folder.toStdString(), name.toStdString(), classes);
    if (!recording.isEmpty()) project::addRecording(p, recording.toStdString());
  } catch (const Error& e) {
    Q_EMIT failed(tr("New Project"), widgets::coreErrorText(e));
    return false;
  }
  const int frame = std::max(0, s_.shownFrame);
  const bool keepFrame = !recording.isEmpty() && s_.recording && fs::path(s_.recording->folder()) == fs::path(recording.toStdString());
  return openPath(folder, [this, keepFrame, frame, folder](bool ok) {
    if (!ok) return;
    if (keepFrame) browser_->setCurrentFrame(frame);
    Q_EMIT message(tr("Made the project %1 in %2").arg(fromStd(s_.project->name), folder), 15000);
  });
}

bool ProjectController::createProjectForShownRecording() {
  if (s_.project || !s_.recording) return false;
  const QString shown = fromStd(s_.recording->folder());
  const QString folder = projectFolderBeside(shown);
  if (!project::whyNoNewProject(folder.toStdString()).empty()) {
    // Beside the recording cannot be written (a read-only dataset folder): ask where.
    openNewProjectDialog();
    return s_.project != nullptr;
  }
  // Painting needs at least two classes to train on: the recording's ground truth has them, or
  // the simplest pair.
  labels::ClassTable classes = s_.recording->info().classes;
  if (classes.size() < 2) classes = project::classesFromNames({"background", "object"});
  return newProject(folder, QFileInfo(shown).fileName(), classes, shown);
}

bool ProjectController::saveProjectAs(const QString& folder) {
  if (!s_.project) {
    Q_EMIT failed(tr("Save Project As"), tr("No project is open (File > New Project makes one)."));
    return false;
  }
  if (tasks_->isBusy(widgets::TaskScheduler::Lane::Foreground)) {
    Q_EMIT failed(tr("Save Project As"), tr("Busy: save again when the running job has finished."));
    return false;
  }
  if (!waitingOpen_.isEmpty()) {  // the copy would be of the project that is about to close
    Q_EMIT failed(tr("Save Project As"), tr("%1 opens once the class edit is written; save then.").arg(waitingOpen_));
    return false;
  }
  // Copied in the background once every painted label is on disk; painting and edits wait
  // meanwhile, then land in the copy, which is the project open from then on.
  labelling_->onStrokeFinished();
  labelling_->holdEdits(true);
  const project::Project project = *s_.project;
  const std::string target = folder.toStdString();
  QPointer<ProjectController> self(this);
  tasks_->afterWrites([self, project, target, folder] {
    if (!self) return;
    self->tasks_->run(
        widgets::TaskScheduler::Lane::Foreground, tr("Saving a copy of the project"),
        [project, target](const JobControl&) { (void)tof::project::saveProjectAs(project, target); },
        [self, folder](const widgets::TaskResult& r) {
          if (!self) return;
          const bool ok = r.ok();
          if (!ok) {
            Q_EMIT self->failed(tr("Save Project As"), r.message);
          } else {
            const int recording = self->s_.recordingIndex, frame = std::max(0, self->s_.shownFrame);
            // Edits are held, so no class edit runs: this open is done when openPath returns.
            self->openPath(folder, [self, recording, frame, folder](bool opened) {
              if (!self) return;
              if (opened && recording != self->s_.recordingIndex) self->selectRecording(recording);
              if (opened) self->browser_->setCurrentFrame(frame);
              if (opened) Q_EMIT self->message(tr("Saved a copy of the project in %1; it is the project open now").arg(folder), 15000);
              self->labelling_->holdEdits(false);
              Q_EMIT self->projectSaved(opened);
            });
            return;
          }
          self->labelling_->holdEdits(false);
          Q_EMIT self->projectSaved(ok);
        });
  });
  return true;
}

bool ProjectController::addRecordingToProject(const QString& folder) {
  if (!s_.project) {
    Q_EMIT failed(tr("Add Recording"), tr("No project is open: File > New Project makes one (it can add the recording shown)."));
    return false;
  }
  if (!fs::exists(fs::path(folder.toStdString()) / io::recordingManifestName())) {
    // Another format: the import dialog converts it, then adds it.
    openImport(folder);
    return false;
  }
  try {
    s_.session->addRecording(folder.toStdString());
  } catch (const Error& e) {
    Q_EMIT failed(tr("Cannot add the recording"), widgets::coreErrorText(e));
    return false;
  }
  refreshRecordingChooser();
  updateProjectActions();
  return selectRecording(static_cast<int>(s_.project->recordings.size()) - 1);
}

bool ProjectController::removeShownRecording() {
  if (!s_.project || !s_.recording || s_.recordingIndex < 0 || s_.recordingIndex >= static_cast<int>(s_.project->recordings.size()))
    return false;
  const int removedAt = s_.recordingIndex;
  const std::string id = s_.project->recordings[static_cast<size_t>(removedAt)].id;
  // Its stroke and labels saved under its own id while it is still the recording shown.
  releaseShownRecording();
  try {
    s_.session->removeRecording(id);
  } catch (const Error& e) {
    Q_EMIT failed(tr("Remove Recording"), widgets::coreErrorText(e));
    selectRecording(removedAt);  // nothing changed: show it again
    return false;
  }
  undo_->clear();  // its edits belong to a recording that is gone from the project
  refreshRecordingChooser();
  updateProjectActions();
  const QString said = tr("Removed '%1' from the project; its labels stay in %2").arg(fromStd(id), fromStd(project::labelFolder(*s_.project, id)));
  // The recording that took its place, else the ones before it, else the ones after: the first that opens.
  const int n = static_cast<int>(s_.project->recordings.size());
  std::vector<int> order;
  for (int i = removedAt; i < n; ++i) order.push_back(i);
  for (int i = std::min(removedAt, n) - 1; i >= 0; --i) order.push_back(i);
  for (int i : order) {
    try {
      auto reader = openRecordingChecked(s_.project->recordingPath(s_.project->recordings[static_cast<size_t>(i)]));
      s_.recordingIndex = i;
      showRecording(std::move(reader));
      refreshRecordingChooser();
      Q_EMIT message(said, 15000);
      return true;
    } catch (const Error&) {  // moved or broken: try the next; the chooser still lists it
    }
  }
  s_.recordingIndex = 0;
  showNoRecording(n == 0 ? tr("No recording yet: File > Add Recording to Project") : tr("None of the project's recordings can be read"));
  Q_EMIT message(said, 15000);
  return true;
}

bool ProjectController::relocateRecording(const QString& id, const QString& folder) {
  if (!s_.project) return false;
  try {
    tof::project::relocateRecording(*s_.project, id.toStdString(), folder.toStdString());
  } catch (const Error& e) {
    Q_EMIT failed(tr("Locate Recording"), widgets::coreErrorText(e));
    return false;
  }
  for (size_t i = 0; i < s_.project->recordings.size(); ++i)
    if (s_.project->recordings[i].id == id.toStdString()) return selectRecording(static_cast<int>(i));
  return false;
}

void ProjectController::offerToLocate(const QStringList& ids) {
  if (qApp->property("tof_no_dialogs").toBool()) return;  // nobody to answer (tests, screenshots)
  for (const QString& id : ids) {
    const project::ProjectRecording* r = s_.project ? s_.project->findRecording(id.toStdString()) : nullptr;
    if (!r) continue;
    const QString where = fromStd(s_.project->recordingPath(*r));
    if (QMessageBox::question(window_, tr("Recording Not Found"),
                              tr("The project's recording '%1' is not at %2 (moved or deleted?). Its labels are kept. "
                                 "Locate the recording now?")
                                  .arg(id, where)) != QMessageBox::Yes)
      continue;
    const QString folder = QFileDialog::getExistingDirectory(window_, tr("Where is '%1' now?").arg(id), QFileInfo(where).absolutePath());
    if (!folder.isEmpty()) relocateRecording(id, folder);
  }
}

void ProjectController::showNoRecording(const QString& why) {
  releaseShownRecording();
  s_.labels.release();
  s_.labelsReadable = false;
  s_.points.release();
  display_->frameShown();  // no frame: no registered colour, no preprocessing result
  display_->imageView()->setImage(QImage());
  display_->cloudView()->setCloud(cv::Mat(), cv::Mat());
  frameLabel_->setText(why);
  updateTitle();
  labelling_->updatePaintMode();
  updateProjectActions();
}

void ProjectController::refreshRecordingChooser() {
  recordingBox_->blockSignals(true);
  recordingBox_->clear();
  if (s_.project)
    for (const auto& r : s_.project->recordings) recordingBox_->addItem(fromStd(r.id));
  if (s_.project && s_.recordingIndex < recordingBox_->count()) recordingBox_->setCurrentIndex(s_.recordingIndex);
  recordingBox_->blockSignals(false);
  if (recordingAction_) recordingAction_->setVisible(s_.project && s_.project->recordings.size() > 1);
}

void ProjectController::updateProjectActions() { Q_EMIT shownChanged(); }

QStringList ProjectController::recentPaths() const {
  return QSettings("ToFWorkbench", "tofworkbench").value(kRecentKey).toStringList();
}

void ProjectController::rememberRecent(const QString& path) {
  const QString clean = QFileInfo(path).absoluteFilePath();
  QStringList list = recentPaths();
  list.removeAll(clean);
  list.prepend(clean);
  while (list.size() > kRecentCount) list.removeLast();
  QSettings("ToFWorkbench", "tofworkbench").setValue(kRecentKey, list);
}

void ProjectController::fillRecentMenu(QMenu* menu) {
  menu->clear();
  const QStringList list = recentPaths();
  for (const QString& path : list) {
    const bool there = QFileInfo::exists(path + "/project.json") || QFileInfo::exists(path + "/recording.json");
    QAction* a = menu->addAction(there ? path : tr("%1 (not found)").arg(path), this, [this, path] { openPath(path); });
    a->setEnabled(there);
  }
  if (list.isEmpty()) menu->addAction(tr("(nothing opened yet)"))->setEnabled(false);
  menu->addSeparator();
  menu->addAction(tr("Clear the List"), this, [] { QSettings("ToFWorkbench", "tofworkbench").remove(kRecentKey); })
      ->setEnabled(!list.isEmpty());
}

}  // namespace tof::workbench
