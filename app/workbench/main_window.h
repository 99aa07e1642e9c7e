#pragma once
// The workbench's main window: frame browser, 2D view of one stream, 3D view of the cloud,
// linked cursor between them, menus, toolbars and status bar.
#include <QImage>
#include <QMainWindow>
#include <map>
#include <functional>
#include <memory>
#include <string>
#include <vector>
#include <opencv2/core/mat.hpp>

class QAction;
class QComboBox;
class QDockWidget;
class QSlider;
class QDoubleSpinBox;
class QCheckBox;
class QLabel;
class QMenu;
class QProgressBar;
class QToolButton;
class QThreadPool;
class QTimer;
class QUndoStack;

namespace tof {
class ClassTable;
struct Project;
class RecordingReader;
class FrameCache;
struct Rig;
struct Frame;
}  // namespace tof

namespace tof::widgets {
class FrameBrowser;
class TimelineStrip;
class FrameImageView;
class PointCloudView;
class TaskRunner;
class CalibrationPanel;
class PreprocessPanel;
class LabelPanel;
class EvaluationPanel;
}  // namespace tof::widgets

namespace tof {
struct LabelEdit;
namespace forest {
struct PixelModel;
}
}  // namespace tof

namespace tof::workbench {

/// What the 2D view shows.
enum class Stream {
  Depth, Amplitude, Confidence, ColourLeft, ColourRight, RegisteredColour, GroundTruth, PreprocessedDepth,
  Uncertainty,       ///< entropy of the forest's posterior (bits)
  ClassProbability,  ///< the forest's probability of the class chosen in the Labels panel
  Margin             ///< the two most likely classes' probabilities apart (small: unsure)
};
/// How the 3D view colours its points.
enum class CloudColouring {
  RegisteredColour, Depth, Amplitude, GroundTruth,
  Prediction,   ///< the forest's most likely class (grey where there is no prediction)
  Uncertainty   ///< the forest's posterior entropy
};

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
  bool newProject(const QString& folder, const QString& name, const ClassTable& classes, const QString& recording = {});
  /// The Labels panel's one click on a bare recording: a project beside it (RECORDING-project),
  /// with the recording's ground-truth classes or "background" and "object", opened ready to
  /// paint. Where that folder cannot be made, the New Project dialog asks.
  bool createProjectForShownRecording();
  /// File > Save Project As: a copy of the project (labels, models, recordings inside it) in
  /// `folder`, which is then the project open.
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
  const Project* project() const { return project_.get(); }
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
  widgets::EvaluationPanel* evaluationPanel() const { return evaluation_; }
  widgets::LabelPanel* labelPanel() const { return labelPanel_; }
  /// Label image of the frame shown (CV_16UC1 on the ToF grid); empty without a project.
  const cv::Mat& labels() const { return labels_; }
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
  void applyLabelEdit(int recording, const LabelEdit& edit, bool undo);
  /// Class edits, each one undoable step; merging (or deleting, `into` 0) relabels the pixels of
  /// every frame of every recording of the project. False, with a message, if refused.
  bool addClass(const QString& name, const QColor& colour);
  bool renameClass(std::uint16_t id, const QString& name);
  bool recolourClass(std::uint16_t id, const QColor& colour);
  /// Moves a class to position `index` of the list (undoable; ids and labels stay).
  bool moveClass(std::uint16_t id, int index);
  bool mergeClass(std::uint16_t from, std::uint16_t into);
  /// Models trained in this project (kept in its models/ folder), oldest first; restoring one
  /// shows its prediction again. Live mode keeps its newest 10 models, Train keeps every one.
  int modelHistorySize() const { return static_cast<int>(history_.size()); }
  bool restoreModel(int index);
  const forest::PixelModel* currentModel() const { return model_.get(); }
  /// Makes `classes` the project's table (saved in project.json) and shows it.
  void setClassTable(const ClassTable& classes);
  /// Shows recording `index` of the open project; false (and a message) if it cannot be read.
  bool selectRecording(int index);

  void setStream(Stream s);
  void setCloudColouring(CloudColouring c);
  /// Renders the whole window into a PNG.
  bool saveScreenshot(const QString& file);

  /// Colour on the ToF grid of the frame shown (left camera, occlusions filled from the right);
  /// empty while it is being registered or when the recording has no colour.
  const cv::Mat& registeredColour() const { return registeredColour_; }
  /// The shown frame's colour is being registered in the background (colourRegistered follows).
  bool colourRegistrationPending() const { return registrationPending_; }

  int currentFrame() const;
  int frameCount() const;
  widgets::FrameImageView* imageView() const { return imageView_; }
  widgets::PointCloudView* cloudView() const { return cloudView_; }
  widgets::FrameBrowser* frameBrowser() const { return browser_; }
  widgets::TimelineStrip* timeline() const { return timeline_; }
  /// Resident memory the frame cache keeps the workbench under (default 2 GiB, remembered).
  void setMemoryLimitMiB(int mib);
  int memoryLimitMiB() const;
  QString lastError() const { return lastError_; }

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
  /// An export of predictions or labels ended (`ok` false: `message` says why; nothing written).
  void exportFinished(bool ok, const QString& message);

 private:
  void buildActions();
  void buildViews();
  std::unique_ptr<RecordingReader> openRecordingChecked(const std::string& folder);
  void showRecording(std::unique_ptr<RecordingReader> reader);
  /// Lets go of the recording shown: its stroke finished, labels written, jobs for it dropped.
  void releaseShownRecording();
  void showFrame(int index);
  void refresh2D(bool recomputeWindow);
  /// The streams the shown recording has are choosable; the others are greyed out in the stream
  /// list and the View menu, with the reason as their tooltip (a UW or TUM recording has no
  /// amplitude, confidence, second camera or ground truth).
  void updateStreamChoices();
  /// After the labels or the prediction changed (not the stream's picture): the overlay again,
  /// over the picture refresh2D kept, only inside `changed` (2D view pixels; empty: all of it).
  /// `forestChanged`: a new prediction, which also changes the forest's own maps.
  void refreshOverlay(const cv::Rect& changed = {}, bool forestChanged = false);
  /// Draws the kept picture with the overlay; inside `changed` only, if not empty.
  void showOverlaid(const cv::Rect& changed);
  bool overlayShown();  // not const: a colour camera's owners are made on first use
  void refresh3D();
  void recomputePreprocessing();
  void onStrokePoint(QPoint pixel, bool first);
  void onStrokeFinished();
  /// A point picked in the 3D view's paint mode: the Labels panel's tool at its ToF pixel.
  void onPointPicked(QPoint tofPixel, bool first);
  /// One point of a stroke (or a click of the fill and polygon tools) at `pixel` of the 2D
  /// view's image: the ToF grid, or colour camera `colourCamera`'s image (>= 0).
  void strokeAt(QPoint pixel, bool first, int colourCamera);
  /// True (and says so, emitting exportFinished(false)) when a job is running: one at a time.
  bool exportWhileBusy();
  /// Whether the 3D view's colours follow the forest (prediction, uncertainty) or the painted
  /// labels (its Paint toggle on): only then do those changes re-render it.
  bool cloudShowsForest() const;
  bool cloudShowsLabels() const;
  /// Fills the polygon drawn so far with the chosen class (one undo step), or says why not.
  void closePolygon();
  void cancelPolygon();
  /// The colour camera whose image the 2D view shows and can be painted on, -1 on the ToF grid
  /// (or a colour image without its camera).
  int paintedColourCamera() const;
  /// Image pixels of the 2D view per ToF pixel (1 on the ToF grid).
  double viewPixelsPerToFPixel() const;
  /// Which ToF pixel each pixel of colour camera `camera` shows, for the shown frame (cached).
  const cv::Mat& colourOwners(int camera);
  /// The ToF pixel under a pixel of the 2D view, (-1, -1) where none.
  cv::Point tofPixelUnder(QPoint viewPixel);
  void pushEdit(LabelEdit edit);
  bool changeClasses(const ClassTable& table, const QString& what, std::uint16_t from = 0, std::uint16_t into = 0, bool remap = false);
  /// Applies `edit` to a copy of the project's classes and, if it does not throw, makes it one
  /// undoable change; a refused edit is shown under `title` and changes nothing.
  bool editClasses(const QString& title, const QString& undoText, const std::function<void(ClassTable&)>& edit);
  void saveFrameLabels();
  void saveLabelsInBackground(int frame, const cv::Mat& labels);
  void updatePaintMode();
  void predictShownFrame();
  std::string recordingId() const;
  void onHover(QPoint pixel);
  void showError(const QString& title, const QString& message);
  void openDialog();
  void updateTitle();
  /// Nothing shown: a project without (readable) recordings.
  void showNoRecording(const QString& why);
  void refreshRecordingChooser();
  void rememberRecent(const QString& path);
  void fillRecentMenu();
  QMenu* recentMenu_ = nullptr;
  QAction* saveAsAction_ = nullptr;
  QAction* addRecordingAction_ = nullptr;
  QAction* removeRecordingAction_ = nullptr;
  void updateProjectActions();
  /// After opening a project whose recordings `ids` cannot be read: offers to locate each.
  void offerToLocate(const QStringList& ids);

  widgets::FrameBrowser* browser_ = nullptr;
  widgets::TimelineStrip* timeline_ = nullptr;
  QDockWidget* timelineDock_ = nullptr;
  widgets::FrameImageView* imageView_ = nullptr;
  widgets::PointCloudView* cloudView_ = nullptr;
  widgets::TaskRunner* tasks_ = nullptr;
  widgets::CalibrationPanel* calibration_ = nullptr;
  QDockWidget* calibrationDock_ = nullptr;
  widgets::PreprocessPanel* preprocessPanel_ = nullptr;
  QDockWidget* preprocessDock_ = nullptr;
  widgets::LabelPanel* labelPanel_ = nullptr;
  QDockWidget* labelDock_ = nullptr;
  widgets::EvaluationPanel* evaluation_ = nullptr;
  QDockWidget* evaluationDock_ = nullptr;
  QUndoStack* undo_ = nullptr;
  QTimer* liveTimer_ = nullptr;
  QTimer* rankTimer_ = nullptr;           // "label next" ranks after training has been quiet a moment
  widgets::TaskRunner* rankTasks_ = nullptr;  // its own runner: ranking never holds up training
  void rankFramesForLabelling();
  QComboBox* streamBox_ = nullptr;
  std::vector<QAction*> streamActions_;  ///< View menu, Alt+1..9, in the stream list's order
  QComboBox* colouringBox_ = nullptr;
  QComboBox* recordingBox_ = nullptr;
  QAction* recordingAction_ = nullptr;
  QDoubleSpinBox* lowBox_ = nullptr;
  QDoubleSpinBox* highBox_ = nullptr;
  QCheckBox* autoWindow_ = nullptr;
  QWidget* windowGroup_ = nullptr;       // auto window, low, high: for depth, amplitude, confidence
  QCheckBox* edgesBox_ = nullptr;        // registration check: depth edges over colour
  QSlider* blendSlider_ = nullptr;  // registration check: colour over depth
  QLabel* frameLabel_ = nullptr;
  // The 2D view's picture before the overlay, for which stream and frame; that picture with the
  // overlay (B, G, R), and as shown.
  cv::Mat basePicture_, composed_;
  int baseStream_ = -1;
  const Frame* baseFrame_ = nullptr;
  QImage shownImage_;
  QLabel* hoverLabel_ = nullptr;
  QProgressBar* progress_ = nullptr;

  std::unique_ptr<Project> project_;
  std::unique_ptr<RecordingReader> recording_;
  std::unique_ptr<FrameCache> frameCache_;  // after recording_: destroyed before the reader it reads
  std::shared_ptr<const Frame> frame_;
  int shownFrame_ = -1;    // the frame whose data is on screen (the browser may be ahead while scrubbing)
  int pendingFrame_ = -1;  // asked for while scrubbing, loading in the background
  std::size_t memoryLimitBytes_ = 0;  // resident memory the frame cache keeps the process under
  cv::Mat points_;            // organized cloud of the current frame (ToF frame)
  cv::Mat registeredColour_;  // colour on the ToF grid, occlusions filled from the other camera
  widgets::TaskRunner* registrationTasks_ = nullptr;  // registers big frames' colour off the GUI thread
  bool registrationPending_ = false;  // the frame shown waits for its registered colour
  int registrationGeneration_ = 0;    // counts frames shown: a result for an older one is dropped
  /// Registers the shown frame's colour onto its ToF grid: at once for small frames, else in
  /// the background (the views keep what they show until it arrives; colourRegistered()).
  void registerShownColour();
  void startColourRegistration();  // the background job for the shown frame, once no other runs
  void colourArrived(const cv::Mat& colour, int index);  // keeps it, redraws what shows it, says so
  /// The shown frame's registered colour now, computed here if it is still on its way.
  const cv::Mat& registeredColourNow();
  cv::Mat preprocessedDepth_, removed_, preprocessedPoints_;  // after the preprocessing panel's steps
  int recordingIndex_ = 0;       // which of the project's recordings is shown
  cv::Mat labels_;               // painted labels of the frame shown (shares its pixels with labelCache_)
  std::map<int, cv::Mat> labelCache_;  // labels of the recording's frames read or painted so far
  QThreadPool* labelWriter_ = nullptr; // one thread: label files are written in the order they were edited
  cv::Mat labelsOf(int frame);   // from the cache, read from the project on first use
  bool labelsReadable_ = false;  // false: the label file is damaged; painting would overwrite it
  std::vector<cv::Point> strokePath_;
  std::unique_ptr<LabelEdit> stroke_;  // the stroke being painted, one undo step when finished
  QVector<QPoint> polygon_;            // corners of the polygon being drawn (polygon tool)
  std::vector<QAction*> polygonKeys_;  // Enter and Esc, enabled while a polygon is drawn
  std::vector<cv::Mat> colourOwners_;  // per colour camera: the ToF pixel each colour pixel shows (lazily)
  std::vector<cv::Mat> depthEdges_;    // per colour camera: the registration check's depth edges (lazily)
  QAction* paint3D_ = nullptr;         // the 3D view's paint toggle
  struct Training;
  std::shared_ptr<Training> training_;  // frames' features and the feature cache, kept across retrainings
  std::shared_ptr<const forest::PixelModel> model_;
  cv::Mat prediction_, posterior_, entropy_;
  int predictionRecording_ = -1, predictionFrame_ = -1;
  bool pendingTrain_ = false;
  bool liveRun_ = false;  // the training about to start was asked for by Live mode
  int generation_ = 0;    // bumped when the project, recording or classes change: older results are dropped
  void clearPrediction();
  bool modelFitsClasses(const forest::PixelModel& m, QString* why) const;
  struct HistoryEntry {
    std::string file;                                  // in the project's models/ folder
    std::shared_ptr<const forest::PixelModel> model;   // null until restored (read from file)
    QString label;
    bool live = false;
  };
  std::vector<HistoryEntry> history_;
  int historyIndex_ = -1;
  void loadHistory();
  void addToHistory(std::shared_ptr<const forest::PixelModel> model, double ms, bool live);
  void showHistory();
  QString lastError_;
};

}  // namespace tof::workbench
