#pragma once
// The workbench's main window: the layout (2D and 3D views, docked panels, menus, tool bar,
// status bar) and the wiring between the controllers that do the work (controllers/) and the
// reactions that run its actions (reactions/). Its public functions are the workbench's API for
// tests and the command line; each hands over to a controller or reaction.
#include <QMainWindow>
#include <cstdint>
#include <memory>
#include <string>
#include <opencv2/core/mat.hpp>

#include "app/workbench/streams.h"
#include "app/workbench/workbench_state.h"
#include "app/workbench/workspaces.h"

class QDockWidget;
class QLabel;
class QMenu;
class QUndoStack;

namespace tof::labels {
class ClassTable;
}  // namespace tof::labels
namespace tof::project {
struct Project;
}  // namespace tof::project
namespace tof::io {
class RecordingReader;
class FrameCache;
struct Frame;
}  // namespace tof::io
namespace tof {
struct Rig;
}  // namespace tof

namespace tof::widgets {
class FrameBrowser;
class TimelineStrip;
class FrameImageView;
class PointCloudView;
class TaskScheduler;
class CalibrationPanel;
class PreprocessPanel;
class LabelPanel;
class EvaluationPanel;
class ObjectsPanel;
class ModelInfoView;
class SweepPanel;
}  // namespace tof::widgets

namespace tof::labels {
struct LabelEdit;
}  // namespace tof::labels
namespace tof::forest {
struct PixelModel;
}  // namespace tof::forest

namespace tof::workbench {

class FrameDisplay;
class LabellingController;
class TrainingController;
class ProjectController;
class ObjectsController;
class ObjectLearningController;
class SweepController;
class EvaluationTabs;
class LoadObjectModelReaction;

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  /// Opens a project folder (project.json) or a recording folder (recording.json). Errors are
  /// shown to the user (and returned false); the current data stays as it was.
  bool openPath(const QString& path);
  /// Generates the demo project if needed (in the background) and opens it.
  void openDemo();

  // Projects a user makes (main_window_project.cpp).
  /// File > New Project (Ctrl+N): the dialog, then newProject().
  void openNewProjectDialog();
  /// Makes a project in `folder` with `classes`, adds `recording` to it if given, and opens it.
  /// False, with a message, if refused (nothing written then).
  bool newProject(const QString& folder, const QString& name, const labels::ClassTable& classes, const QString& recording = {});
  /// The Labels panel's one click on a bare recording: a project beside it (RECORDING-project),
  /// with the recording's ground-truth classes or "background" and "object", opened ready to
  /// paint. Where that folder cannot be made, the New Project dialog asks.
  bool createProjectForShownRecording();
  /// File > Save Project As: a copy of the project (labels, models, recordings inside it) in
  /// `folder`, made in the background, which is then the project open. True if it started;
  /// projectSaved follows.
  bool saveProjectAs(const QString& folder);
  /// File > Add Recording to Project: a recording folder (recording.json) joins the project and is
  /// shown; another folder goes to the import dialog.
  bool addRecordingToProject(const QString& folder);
  /// File > Remove Recording from Project: the recording shown leaves the project (its labels stay
  /// on disk); another recording, or none, is shown.
  bool removeShownRecording();
  /// Points the project's recording `id` at `folder` after it was moved (the labels painted so far
  /// must fit it) and shows it. False, with a message, if refused.
  bool relocateRecording(const QString& id, const QString& folder);
  /// File > Open Recent: the last 10 projects and recordings opened, newest first.
  QStringList recentPaths() const;
  const project::Project* project() const { return state_.project; }
  /// Opens the calibration workspace on the recording shown now.
  void openCalibration();
  /// File > Import Recording: the import dialog, inspecting `source` if one is given.
  void openImport(const QString& source = {});
  /// After an import: adds the recording to the open project (and shows it) or opens it alone.
  bool addImportedRecording(const QString& folder, bool toProject);
  /// Replaces the calibration of the project's recordings whose cameras match `rig` (or of the
  /// recording shown, without a project) and shows the recording again; returns how many took it.
  int applyRigToProject(const tof::Rig& rig);
  widgets::CalibrationPanel* calibrationPanel() const { return calibration_; }
  /// Shows the preprocessing steps (amplitude, median, jump edges) and their result.
  void openPreprocessing();
  widgets::PreprocessPanel* preprocessPanel() const { return preprocessPanel_; }
  /// Painting labels and training forests on the project's recording shown (Tools > Label).
  void openLabelling();
  /// Tools > Evaluate Models: two of the project's models side by side on the recording's
  /// ground-truth frames that carry no painted labels.
  void openEvaluation();
  /// Evaluates history entries `a` and `b` (b < 0: only a) in the background; emits evaluated().
  void evaluateModels(int a, int b);
  widgets::EvaluationPanel* evaluationPanel() const;
  /// What the forest shown uses (the Evaluation dock's second tab; made with the evaluation panel).
  widgets::ModelInfoView* modelInfoView() const;
  /// Tools > Parameter Sweep (Ctrl+Shift+E): the Evaluation dock's Sweep tab, one forest trained
  /// per setting of one or two parameters and drawn against them.
  void openSweep();
  widgets::SweepPanel* sweepPanel() const;
  SweepController* sweep() const;
  /// Tools > Objects (Ctrl+Shift+O): the objects of the frame shown, found and named in the
  /// background, outlined on the 2D view and boxed in 3D while the panel is open.
  void openObjects();
  widgets::ObjectsPanel* objectsPanel() const { return objectsPanel_; }
  ObjectsController* objectsController() const { return objects_; }
  ObjectLearningController* objectLearning() const { return learning_; }
  /// View > Workspace (Ctrl+1..5): Browse, Label & Train, Calibrate, Evaluate & Tune, Objects.
  Workspaces* workspaces() const { return workspaces_; }
  /// Tools > Save Object Model without its dialog.
  bool saveObjectModel(const QString& path);
  /// Tools > Load Object Model without its dialog: reads `path` in the background (objectsModelLoaded
  /// follows). False, with a message, if it could not start.
  bool loadObjectModel(const QString& path);
  /// Tools > Export Tracks without its dialog: CSV for a .csv name, JSON otherwise.
  bool exportTracks(const QString& path);
  widgets::LabelPanel* labelPanel() const { return labelPanel_; }
  /// Label image of the frame shown (CV_16UC1 on the ToF grid); empty without a project.
  const cv::Mat& labels() const { return state_.labels; }
  /// The forest's most likely class at each pixel of the frame shown; empty before training.
  cv::Mat prediction() const;
  QUndoStack* undoStack() const { return undo_; }
  /// Trains a forest on every labelled pixel of the recording shown, in the background.
  void train();
  /// A training is running, queued, or about to start (Live mode's debounce).
  bool isTraining() const;
  /// Writes the last trained model (and a Markdown model card beside it, same name + .md).
  /// False, with a message, if there is no model or the file cannot be written.
  bool exportModel(const QString& path);
  /// File > Export Frame Cloud: the shown frame's cloud as .ply or .pcd with the registered
  /// colour, labels (the forest's prediction if one is shown, else painted, else ground truth)
  /// and the posterior per class when there is a prediction.
  bool exportFrameCloud(const QString& path);
  /// File > Export Predictions: the current forest over every frame of the recording, in the
  /// background with progress and cancel (labels PNG, posteriors and entropy .npy, classes.json).
  void exportPredictions(const QString& folder);
  /// File > Export Labels: the painted labels of the recording as palette PNGs and a class file.
  void exportLabels(const QString& folder);
  /// Applies or reverts a label edit of recording `recording` (the undo stack calls this).
  void applyLabelEdit(int recording, const labels::LabelEdit& edit, bool undo);
  /// Class edits, each one undoable step; merging (or deleting, `into` 0) relabels the pixels of
  /// every frame of every recording of the project. False, with a message, if refused.
  bool addClass(const QString& name, const QColor& colour);
  bool renameClass(std::uint16_t id, const QString& name);
  bool recolourClass(std::uint16_t id, const QColor& colour);
  /// Moves a class to position `index` of the list (undoable; ids and labels stay).
  bool moveClass(std::uint16_t id, int index);
  /// Merging and deleting run in the background (all or nothing): classEditFinished follows.
  bool mergeClass(std::uint16_t from, std::uint16_t into);
  /// A merge, delete, or its undo or redo, is being written to the project's label files.
  bool isEditingClasses() const;
  /// Label files or models are still being written in the background.
  bool isWriting() const;
  /// Models trained in this project (kept in its models/ folder), oldest first; restoring one
  /// shows its prediction again. Live mode keeps its newest 10 models, Train keeps every one.
  int modelHistorySize() const;
  bool restoreModel(int index);
  const forest::PixelModel* currentModel() const { return state_.forest.model.get(); }
  /// Makes `classes` the project's table (saved in project.json) and shows it.
  void setClassTable(const labels::ClassTable& classes);
  /// Shows recording `index` of the open project; false (and a message) if it cannot be read.
  bool selectRecording(int index);

  /// Shows stream `s` in the 2D view (of colour camera `camera` for Stream::Colour).
  void setStream(Stream s, int camera = 0);
  void setCloudColouring(CloudColouring c);
  /// Renders the whole window into a PNG.
  bool saveScreenshot(const QString& file);

  /// Colour on the ToF grid of the frame shown (left camera, occlusions filled from the right);
  /// empty while it is being registered or when the recording has no colour.
  const cv::Mat& registeredColour() const;
  /// The shown frame's colour is being registered in the background (colourRegistered follows).
  bool colourRegistrationPending() const;

  int currentFrame() const;
  int frameCount() const;
  widgets::FrameImageView* imageView() const;
  widgets::PointCloudView* cloudView() const;
  widgets::FrameBrowser* frameBrowser() const { return browser_; }
  widgets::TimelineStrip* timeline() const { return timeline_; }
  /// Resident memory the frame cache keeps the workbench under (default 2 GiB, remembered).
  void setMemoryLimitMiB(int mib);
  int memoryLimitMiB() const;
  QString lastError() const { return lastError_; }
  /// What the check of the recording shown warned about (its depth's range), empty if nothing.
  QString recordingWarning() const;

 Q_SIGNALS:
  /// A frame has been loaded and both views updated.
  void frameShown(int index);
  /// Opening something failed; the message says what and where.
  void openFailed(const QString& message);
  /// A forest has been trained (or training failed: `ok` false) and the frame shown predicted.
  void trainingFinished(bool ok);
  /// "Label next" has ranked the recording's frames for the current forest.
  void framesRanked();
  /// An evaluation of models finished (`ok` false: the panel says why).
  void evaluated(bool ok);
  /// The shown frame's colour has been registered onto its ToF grid (for big frames this comes
  /// after frameShown: the registration runs in the background).
  void colourRegistered(int index);
  /// A merge or delete of a class (or its undo or redo) was written to every label file (`ok`), or
  /// refused with nothing changed.
  void classEditFinished(bool ok);
  /// Save Project As ended (`ok`: the copy is open).
  void projectSaved(bool ok);
  /// The objects of frame `index` were found (`ok` false: the Objects panel says why not).
  void objectsRecognised(int index, bool ok);
  void objectsModelLoaded(bool ok);
  /// Track Recording ended (`ok` false: stopped or failed).
  void objectsTracked(bool ok);
  /// Learning mode learnt from its views again (`ok` false: too few classes, or it failed).
  void objectsLearnt(bool ok);
  /// The recording shown was checked: `warning` says what looks wrong though it opened (empty: nothing).
  void recordingChecked(const QString& warning);
  /// An export of predictions or labels ended (`ok` false: `message` says why; nothing written).
  void exportFinished(bool ok, const QString& message);

 private:
  void buildViews();
  void connectControllers();
  void buildActions();
  void buildWorkspaces(QMenu* view);
  void showError(const QString& title, const QString& message);
  QDockWidget* addDock(const QString& title, const char* name, QWidget* content, Qt::DockWidgetArea area);

  WorkbenchState state_;
  widgets::TaskScheduler* tasks_ = nullptr;  // every background job, and the writing of label files and models
  QUndoStack* undo_ = nullptr;
  FrameDisplay* display_ = nullptr;
  LabellingController* labelling_ = nullptr;
  TrainingController* training_ = nullptr;
  ProjectController* project_ = nullptr;
  ObjectsController* objects_ = nullptr;
  ObjectLearningController* learning_ = nullptr;
  Workspaces* workspaces_ = nullptr;
  struct Reactions;
  std::unique_ptr<Reactions> reactions_;

  widgets::FrameBrowser* browser_ = nullptr;
  widgets::TimelineStrip* timeline_ = nullptr;
  QDockWidget* framesDock_ = nullptr;
  QDockWidget* timelineDock_ = nullptr;
  widgets::CalibrationPanel* calibration_ = nullptr;
  QDockWidget* calibrationDock_ = nullptr;
  widgets::PreprocessPanel* preprocessPanel_ = nullptr;
  QDockWidget* preprocessDock_ = nullptr;
  widgets::LabelPanel* labelPanel_ = nullptr;
  QDockWidget* labelDock_ = nullptr;
  EvaluationTabs* evaluation_ = nullptr;  // two models, what the forest uses, sweeps (made when first opened)
  QDockWidget* evaluationDock_ = nullptr;
  widgets::ObjectsPanel* objectsPanel_ = nullptr;
  QDockWidget* objectsDock_ = nullptr;
  QLabel* frameLabel_ = nullptr;
  QString lastError_;
  std::string learningProject_;  // the project whose collected views the learning controller has
};

}  // namespace tof::workbench
