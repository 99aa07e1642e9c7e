#pragma once
// What is open and shown: opening a project or a recording, the project's recordings (add,
// remove, relocate, choose), new projects and copies, the recent list, imports joining the
// project, a calibration applied to the project's recordings, and the frame shown (the
// browser's choice, read through the frame cache within the memory limit).
#include <QObject>
#include <QString>
#include <QStringList>
#include <functional>
#include <memory>
#include <string>

class QAction;
class QComboBox;
class QLabel;
class QMenu;
class QUndoStack;
class QWidget;

namespace tof::labels {
class ClassTable;
}  // namespace tof::labels
namespace tof::project {
class ProjectLock;
}  // namespace tof::project
namespace tof::io {
class RecordingReader;
struct Frame;
}  // namespace tof::io
namespace tof {
struct Rig;
}  // namespace tof

namespace tof::widgets {
class FrameBrowser;
class LabelPanel;
class TaskScheduler;
class TimelineStrip;
}  // namespace tof::widgets

namespace tof::workbench {

struct WorkbenchState;
class FrameDisplay;
class LabellingController;
class TrainingController;

class ProjectController : public QObject {
  Q_OBJECT

 public:
  struct Parts {
    FrameDisplay* display;
    LabellingController* labelling;
    TrainingController* training;
    widgets::TaskScheduler* tasks;
    QUndoStack* undo;
    widgets::FrameBrowser* browser;
    widgets::TimelineStrip* timeline;
    widgets::LabelPanel* labelPanel;
    QLabel* frameLabel;  ///< the status bar's "Frame i / n" field
    QWidget* window;     ///< parent of dialogs
  };
  ProjectController(WorkbenchState& state, Parts parts, QObject* parent);
  ~ProjectController() override;

  /// The tool bar's recording chooser (shown by `action` when the project has several).
  QComboBox* recordingChooser() const { return recordingBox_; }
  void setRecordingChooserAction(QAction* action);

  /// Opens a project folder (project.json) or a recording folder (recording.json). Errors are
  /// shown to the user (and returned false); the current data stays as it was. `opened`, if
  /// given, runs with whether it opened once it did (or did not).
  ///
  /// While a class edit is being written to the label files (a merge rewrites every one of
  /// them), the open waits for the writing lane without blocking: the status bar says so,
  /// openPath returns true at once, and the open goes on on the GUI thread when the lane is
  /// done (TaskScheduler::afterWrites), so that the project before is closed after its writes
  /// and their journal checkpoints. Another open asked for meanwhile replaces the waiting one
  /// (whose `opened` gets false). Otherwise (the lane idle, or a stroke's write) it is as before:
  /// done when openPath returns.
  bool openPath(const QString& path, std::function<void(bool)> opened = {});
  /// An open waits for a class edit to be written (the path it will open), or empty.
  QString waitingOpen() const { return waitingOpen_; }
  /// Shows recording `index` of the open project; false (and a message) if it cannot be read.
  bool selectRecording(int index);
  /// Shows frame `index` of the recording (from the frame cache; while scrubbing only if loaded).
  void showFrame(int index);

  /// File > New Project: the dialog, then newProject().
  void openNewProjectDialog();
  bool newProject(const QString& folder, const QString& name, const labels::ClassTable& classes, const QString& recording = {});
  bool createProjectForShownRecording();
  /// A copy of the project (labels, models, the recordings inside it) in `folder`, made in the
  /// background; it is then the project open. True if the copy started; projectSaved follows.
  bool saveProjectAs(const QString& folder);
  bool addRecordingToProject(const QString& folder);
  bool removeShownRecording();
  bool relocateRecording(const QString& id, const QString& folder);
  /// File > Import Recording: the import dialog, inspecting `source` if one is given.
  void openImport(const QString& source = {});
  bool addImportedRecording(const QString& folder, bool toProject);
  int applyRigToProject(const Rig& rig);

  QStringList recentPaths() const;
  /// File > Open Recent, as the menu is about to show.
  void fillRecentMenu(QMenu* menu);
  void setMemoryLimitMiB(int mib);
  int memoryLimitMiB() const;
  /// The lowest memory limit taken: a workbench with a 640x480 project open holds about 290 MiB
  /// and uses 120 MiB or more beside its frame cache while it scrubs, so below 512 MiB the limit
  /// cannot be kept (measured: docs/reliability.md, "Memory while the workbench scrubs").
  static constexpr int kMinMemoryLimitMiB = 512;
  /// How the frame caches of the recordings shown from now on read a frame on their loading
  /// thread (io::FrameCache::setFrameRead; null: the reader's readFrame). For tests: a read that
  /// holds on until released.
  using FrameRead = std::function<io::Frame(const io::RecordingReader&, int)>;
  void setFrameRead(FrameRead read) { frameRead_ = std::move(read); }

 Q_SIGNALS:
  /// A frame has been loaded and both views updated.
  void frameShown(int index);
  /// The project or recording shown changed (actions that need one update).
  void shownChanged();
  /// Save Project As ended: the copy is the project open (`ok`), or the message said why not.
  void projectSaved(bool ok);
  /// The recording shown was checked (its depth's range): `warning` says what looks wrong
  /// though it opened, empty when nothing does.
  void recordingChecked(const QString& warning);
  void titleChanged(const QString& title);
  void message(const QString& text, int timeoutMs);
  void failed(const QString& title, const QString& message);

 public:
  /// What the last check of the recording shown warned about; empty if nothing (yet).
  QString recordingWarning() const { return recordingWarning_; }

 private:
  /// openPath's open itself, on the GUI thread.
  bool openNow(const QString& path);
  /// The waiting open, once the writes posted so far are done (again if a class edit started meanwhile).
  void openAfterWrites();
  std::unique_ptr<io::RecordingReader> openRecordingChecked(const std::string& folder);
  void checkDepthRange();
  void showRecording(std::unique_ptr<io::RecordingReader> reader);
  /// Lets go of the recording shown: its stroke finished, jobs for it dropped.
  void releaseShownRecording();
  /// Nothing shown: a project without (readable) recordings.
  void showNoRecording(const QString& why);
  void refreshRecordingChooser();
  void rememberRecent(const QString& path);
  void updateTitle();
  void updateProjectActions();
  /// After opening a project whose recordings `ids` cannot be read: offers to locate each.
  void offerToLocate(const QStringList& ids);

  WorkbenchState& s_;
  FrameDisplay* display_;
  LabellingController* labelling_;
  TrainingController* training_;
  widgets::TaskScheduler* tasks_;
  QUndoStack* undo_;
  widgets::FrameBrowser* browser_;
  widgets::TimelineStrip* timeline_;
  widgets::LabelPanel* labelPanel_;
  QLabel* frameLabel_;
  QWidget* window_;
  /// The open project's lock (core/project/project_lock.h): one writer of a project at a time.
  std::unique_ptr<project::ProjectLock> lock_;
  QComboBox* recordingBox_ = nullptr;
  QAction* recordingAction_ = nullptr;
  std::size_t memoryLimitBytes_ = 0;  // resident memory the frame cache keeps the process under
  QString recordingWarning_;
  bool checkPending_ = false;  // a recording was shown while the one before was being checked
  FrameRead frameRead_;
  QString waitingOpen_;                      // what opens once the class edit being written is done
  std::function<void(bool)> waitingOpened_;  // its caller's continuation
};

}  // namespace tof::workbench
