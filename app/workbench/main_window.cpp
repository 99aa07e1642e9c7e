#include "app/workbench/main_window.h"

#include <QAbstractButton>
#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDockWidget>
#include <QFileDialog>
#include <QIcon>
#include <QInputDialog>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QPainter>
#include <QPointer>
#include <QProgressBar>
#include <QSaveFile>
#include <QScrollArea>
#include <QSettings>
#include <QSplitter>
#include <QStatusBar>
#include <QTimer>
#include <QToolBar>
#include <QUndoStack>
#include <algorithm>
#include <filesystem>
#include <set>
#include <utility>

#include "app/workbench/controllers/frame_display.h"
#include "app/workbench/controllers/labelling_controller.h"
#include "app/workbench/controllers/training_controller.h"
#include "app/workbench/reactions/export_reactions.h"
#include "core/error/errors.h"
#include "core/forest/pixel_forest.h"
#include "core/geometry/point_cloud.h"
#include "core/imaging/colour_map.h"
#include "core/io/frame_cache.h"
#include "core/io/recording.h"
#include "core/memory/allocator.h"
#include "core/project/project.h"
#include "core/project/project_setup.h"
#include "core/synth/demo_project.h"
#include "core/task/thread_priority.h"
#include "widgets/browser/frame_browser.h"
#include "widgets/browser/timeline_strip.h"
#include "widgets/calibration/calibration_panel.h"
#include "widgets/common/scrolling.h"
#include "widgets/common/task_scheduler.h"
#include "widgets/common/wheel_guard.h"
#include "widgets/evaluation/evaluation_panel.h"
#include "widgets/importing/import_dialog.h"
#include "widgets/labelling/label_panel.h"
#include "widgets/preprocess/preprocess_panel.h"
#include "widgets/views/frame_image_view.h"
#include "widgets/views/point_cloud_view.h"

namespace tof::workbench {
namespace {
QString fromStd(const std::string& s) { return QString::fromStdString(s); }
using Lane = widgets::TaskScheduler::Lane;
}  // namespace

/// The reactions the main window's API also runs without their dialogs.
class ExportReactions {
 public:
  ExportModelReaction* model = nullptr;
  ExportPredictionsReaction* predictions = nullptr;
  ExportLabelsReaction* labels = nullptr;
  ExportFrameCloudReaction* cloud = nullptr;
  std::unique_ptr<ReactionContext> context;
};

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  runParallelWorkersInTheBackground();  // training and prediction give way to the GUI thread
  memoryLimitBytes_ = static_cast<std::size_t>(
                          std::clamp(QSettings("ToFWorkbench", "tofworkbench").value("frames/memoryLimitMiB", 2048).toInt(), 256, 1 << 20))
                      << 20;
  tasks_ = new widgets::TaskScheduler(this);
  undo_ = new QUndoStack(this);
  if (auto* app = qobject_cast<QApplication*>(QCoreApplication::instance())) widgets::installWheelGuard(*app);
  buildViews();
  connectControllers();
  buildActions();
  updateTitle();
  updateProjectActions();
  setWindowIcon(QIcon(":/icons/tofworkbench.svg"));
  resize(1400, 860);
}

MainWindow::~MainWindow() {
  // Docks report hiding while the window is torn down; nothing may be refreshed then.
  for (QDockWidget* d : {labelDock_, preprocessDock_, calibrationDock_})
    if (d) disconnect(d, nullptr, this, nullptr);
  tasks_->cancel(Lane::Foreground);
  tasks_->drainWrites(10000);  // every painted label reaches the disk before the window goes (a stuck disk: 10 s)
  delete exports_;
}

int MainWindow::currentFrame() const { return state_.shownFrame; }
int MainWindow::frameCount() const { return browser_->frameCount(); }
widgets::FrameImageView* MainWindow::imageView() const { return display_->imageView(); }
widgets::PointCloudView* MainWindow::cloudView() const { return display_->cloudView(); }
const cv::Mat& MainWindow::registeredColour() const { return display_->registeredColour(); }
bool MainWindow::colourRegistrationPending() const { return display_->registrationPending(); }
cv::Mat MainWindow::prediction() const { return state_.shownPrediction(); }
void MainWindow::setStream(Stream s) { display_->setStream(s); }
void MainWindow::setCloudColouring(CloudColouring c) { display_->setCloudColouring(c); }

void MainWindow::buildViews() {
  // The panels the views and controllers read (their docks come below).
  preprocessPanel_ = new widgets::PreprocessPanel(this);
  labelPanel_ = new widgets::LabelPanel(this);
  auto labellingOpen = [this] { return labelDock_ && labelDock_->isVisible(); };
  display_ = new FrameDisplay(state_, tasks_, labelPanel_, preprocessPanel_,
                              {labellingOpen, [this] { return labelling_ && labelling_->strokeInProgress(); },
                               [this] { return labelling_ && labelling_->polygonInProgress(); }},
                              this);
  labelling_ = new LabellingController(state_, display_, labelPanel_, undo_, tasks_, labellingOpen, this);
  training_ = new TrainingController(state_, {display_, labelling_, labelPanel_, preprocessPanel_, tasks_}, labellingOpen, this);

  auto* split = new QSplitter(Qt::Horizontal, this);
  split->addWidget(display_->imagePane());
  split->addWidget(display_->cloudPane());
  split->setStretchFactor(0, 1);
  split->setStretchFactor(1, 1);
  split->setSizes({600, 600});
  setCentralWidget(split);

  browser_ = new widgets::FrameBrowser(this);
  auto* dock = new QDockWidget(tr("Frames"), this);
  dock->setObjectName("framesDock");
  dock->setWidget(browser_);
  dock->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable);
  addDockWidget(Qt::LeftDockWidgetArea, dock);
  resizeDocks({dock}, {220}, Qt::Horizontal);

  frameLabel_ = new QLabel(this);
  frameLabel_->setObjectName("frameLabel");
  progress_ = new QProgressBar(this);
  progress_->setMaximumWidth(220);
  progress_->hide();
  statusBar()->addWidget(display_->hoverLabel(), 1);
  statusBar()->addPermanentWidget(progress_);
  statusBar()->addPermanentWidget(frameLabel_);

  timeline_ = new widgets::TimelineStrip(this);
  timeline_->setObjectName("timeline");
  timelineDock_ = new QDockWidget(tr("Timeline"), this);
  timelineDock_->setObjectName("timelineDock");
  timelineDock_->setWidget(timeline_);
  timelineDock_->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable | QDockWidget::DockWidgetClosable);
  addDockWidget(Qt::BottomDockWidgetArea, timelineDock_);

  preprocessDock_ = new QDockWidget(tr("Preprocessing"), this);
  preprocessDock_->setObjectName("preprocessDock");
  preprocessDock_->setWidget(widgets::scrolling(preprocessPanel_, "preprocessScroll", 240, this));
  addDockWidget(Qt::LeftDockWidgetArea, preprocessDock_);
  preprocessDock_->hide();
  labelDock_ = new QDockWidget(tr("Labels and Forest"), this);
  labelDock_->setObjectName("labelDock");
  labelDock_->setWidget(widgets::scrolling(labelPanel_, "labelScroll", 240, this));
  addDockWidget(Qt::RightDockWidgetArea, labelDock_);
  labelDock_->hide();

  // Short jobs (a Live retraining) come and go without touching the status bar; the progress
  // bar appears when a job has run for 400 ms.
  auto* progressDelay = new QTimer(this);
  progressDelay->setSingleShot(true);
  progressDelay->setInterval(400);
  connect(progressDelay, &QTimer::timeout, this, [this] {
    if (!tasks_->isBusy(Lane::Foreground)) return;
    progress_->show();
    statusBar()->showMessage(progress_->format());
  });
  connect(tasks_, &widgets::TaskScheduler::started, this, [this, progressDelay](Lane lane, const QString& title) {
    if (lane != Lane::Foreground) return;
    progress_->setRange(0, 0);
    progress_->setFormat(title);
    progressDelay->start();
  });
  connect(tasks_, &widgets::TaskScheduler::progress, this, [this](Lane lane, long done, long total, const QString& what) {
    if (lane != Lane::Foreground) return;
    progress_->setRange(0, static_cast<int>(total));
    progress_->setValue(static_cast<int>(done));
    if (progress_->isVisible()) statusBar()->showMessage(what);
    if (labelPanel_->isTraining() && !what.isEmpty()) labelPanel_->setTrainingStep(what);
  });
  connect(tasks_, &widgets::TaskScheduler::finished, this, [this, progressDelay](Lane lane) {
    if (lane != Lane::Foreground) return;
    progressDelay->stop();
    if (progress_->isVisible()) {
      progress_->hide();
      statusBar()->clearMessage();
    }
  });
}

void MainWindow::connectControllers() {
  auto error = [this](const QString& title, const QString& message) { showError(title, message); };
  connect(display_, &FrameDisplay::message, statusBar(), &QStatusBar::showMessage);
  connect(labelling_, &LabellingController::message, statusBar(), &QStatusBar::showMessage);
  connect(training_, &TrainingController::message, statusBar(), &QStatusBar::showMessage);
  connect(display_, &FrameDisplay::clearMessage, statusBar(), &QStatusBar::clearMessage);
  connect(labelling_, &LabellingController::failed, this, error);
  connect(training_, &TrainingController::failed, this, error);
  connect(labelling_, &LabellingController::writeFailed, this, [this](const QString& message) { lastError_ = message; });

  // Frames: the browser and the timeline choose, the window shows.
  connect(timeline_, &widgets::TimelineStrip::frameRequested, browser_, &widgets::FrameBrowser::setCurrentFrame);
  auto scrubbed = [this](bool scrubbing) {
    if (!scrubbing && state_.pendingFrame >= 0) showFrame(browser_->currentFrame());
  };
  connect(timeline_, &widgets::TimelineStrip::scrubbingChanged, this, scrubbed);
  connect(browser_, &widgets::FrameBrowser::scrubbingChanged, this, scrubbed);
  connect(browser_, &widgets::FrameBrowser::currentFrameChanged, this, &MainWindow::showFrame);

  // The views.
  connect(display_, &FrameDisplay::streamChanged, this, [this] {
    labelling_->cancelPolygon();  // a polygon's corners mean nothing in another stream's pixels
    if (display_->stream() == Stream::PreprocessedDepth) openPreprocessing();
    labelling_->updatePaintMode();
  });
  connect(display_, &FrameDisplay::paint3DToggled, labelling_, &LabellingController::updatePaintMode);
  connect(display_, &FrameDisplay::colourRegistered, this, &MainWindow::colourRegistered);
  connect(display_->imageView(), &widgets::FrameImageView::strokePoint, labelling_, &LabellingController::onStrokePoint);
  connect(display_->imageView(), &widgets::FrameImageView::strokeFinished, labelling_, &LabellingController::onStrokeFinished);
  connect(display_->cloudView(), &widgets::PointCloudView::pointPicked, labelling_, &LabellingController::onPointPicked);
  connect(display_->cloudView(), &widgets::PointCloudView::pickFinished, labelling_, &LabellingController::onStrokeFinished);
  connect(preprocessPanel_, &widgets::PreprocessPanel::settingsChanged, this, [this] {
    display_->recomputePreprocessing();
    display_->refresh2D(false);
    display_->refresh3D();
  });

  // The Labels and Forest panel.
  connect(labelDock_, &QDockWidget::visibilityChanged, this, [this] {
    labelling_->updatePaintMode();
    display_->refresh2D(false);
    display_->refresh3D();
  });
  connect(labelPanel_, &widgets::LabelPanel::toolChanged, labelling_, &LabellingController::updatePaintMode);
  connect(labelPanel_, &widgets::LabelPanel::displayChanged, this, [this] {
    display_->refresh2D(false);
    if (display_->colouring() == CloudColouring::Prediction) display_->refresh3D();
  });
  connect(labelPanel_, &widgets::LabelPanel::trainRequested, training_, &TrainingController::train);
  connect(labelPanel_, &widgets::LabelPanel::addClassRequested, this, [this](const QString& name) {
    const Rgb c = distinctClassColour(state_.project ? state_.project->classes.size() : 0);  // far from the others' colours
    addClass(name, QColor(c.r, c.g, c.b));
  });
  connect(labelPanel_, &widgets::LabelPanel::renameClassRequested, labelling_, &LabellingController::renameClass);
  connect(labelPanel_, &widgets::LabelPanel::recolourClassRequested, labelling_, &LabellingController::recolourClass);
  connect(labelPanel_, &widgets::LabelPanel::mergeClassRequested, labelling_, &LabellingController::mergeClass);
  connect(labelPanel_, &widgets::LabelPanel::moveClassRequested, this, [this](std::uint16_t id, int index) {
    if (labelling_->moveClass(id, index)) labelPanel_->chooseClassRow(index);  // the moved class stays chosen
  });
  connect(labelPanel_, &widgets::LabelPanel::historyChosen, training_, &TrainingController::restoreModel);
  connect(labelPanel_, &widgets::LabelPanel::createProjectRequested, this, &MainWindow::createProjectForShownRecording);
  connect(labelPanel_, &widgets::LabelPanel::labelNextChosen, this, [this](int frame, const QRect& region) {
    browser_->setCurrentFrame(frame);
    statusBar()->showMessage(tr("Frame %1: the forest is least sure around pixels %2..%3, %4..%5")
                                 .arg(frame).arg(region.left()).arg(region.right()).arg(region.top()).arg(region.bottom()),
                             10000);
  });
  connect(labelPanel_, &widgets::LabelPanel::liveToggled, training_, &TrainingController::liveToggled);

  // Labels and classes change; the forest follows.
  connect(labelling_, &LabellingController::labelsEdited, training_, &TrainingController::labelsEdited);
  connect(labelling_, &LabellingController::classTableChanged, this, [this] {
    tasks_->dataChanged();  // a training or prediction under way was made with the old classes
    training_->classesChanged();
    display_->refresh2D(false);
  });
  connect(labelling_, &LabellingController::classEditFinished, this, &MainWindow::classEditFinished);
  connect(training_, &TrainingController::trainingFinished, this, &MainWindow::trainingFinished);
  connect(training_, &TrainingController::framesRanked, this, &MainWindow::framesRanked);
  connect(training_, &TrainingController::evaluated, this, &MainWindow::evaluated);
}
void MainWindow::buildActions() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  QAction* newProjectAction = file->addAction(tr("&New Project..."), this, &MainWindow::openNewProjectDialog);
  newProjectAction->setShortcut(QKeySequence::New);
  newProjectAction->setToolTip(tr("Make a project: a folder that keeps your recordings' labels, classes and models"));
  QAction* open = file->addAction(tr("&Open Project or Recording..."), this, &MainWindow::openDialog);
  open->setShortcut(QKeySequence::Open);
  recentMenu_ = file->addMenu(tr("Open &Recent"));
  recentMenu_->setObjectName("recentMenu");
  connect(recentMenu_, &QMenu::aboutToShow, this, &MainWindow::fillRecentMenu);
  saveAsAction_ = file->addAction(tr("Save Project &As..."), this, [this] {
    const QString f = QFileDialog::getSaveFileName(this, tr("Save Project As (a new folder)"),
                                                   state_.project ? fromStd(state_.project->folder) + "-copy" : QString());
    if (!f.isEmpty()) saveProjectAs(f);
  });
  // No shortcut: the platform's Save As key (Ctrl+Shift+S) is Save Screenshot's here.
  saveAsAction_->setToolTip(tr("A copy of the project (labels, models and the recordings inside it) in a new folder"));
  QAction* demo = file->addAction(tr("Open &Demo Project"), this, &MainWindow::openDemo);
  QAction* importAction = file->addAction(tr("&Import Recording..."), this, [this] { openImport(); });
  importAction->setShortcut(QKeySequence(tr("Ctrl+I")));
  importAction->setToolTip(tr("Import a recording from a sensor's or dataset's files (TUM, image folders, Azure Kinect folders and .mkv, PCD, NYU, SUN, Washington)"));
  demo->setShortcut(QKeySequence(tr("Ctrl+D")));
  addRecordingAction_ = file->addAction(tr("Add Recording to Pro&ject..."), this, [this] {
    const QString dir = QFileDialog::getExistingDirectory(this, tr("Add Recording to Project"));
    if (!dir.isEmpty()) addRecordingToProject(dir);
  });
  addRecordingAction_->setToolTip(tr("A recording folder joins the project (other formats go through Import Recording)"));
  removeRecordingAction_ = file->addAction(tr("Remo&ve Recording from Project"), this, [this] {
    if (!state_.project || !state_.recording) return;
    const QString id = fromStd(state_.recordingId());
    if (!qApp->property("tof_no_dialogs").toBool() &&
        QMessageBox::question(this, tr("Remove Recording"),
                              tr("Remove '%1' from the project? Its recording stays where it is, and its labels stay in the "
                                 "project folder until you delete them; adding it again brings them back.")
                                  .arg(id)) != QMessageBox::Yes)
      return;
    removeShownRecording();
  });
  file->addSeparator();
  QAction* exportModelAction = file->addAction(tr("&Export Model..."));
  exportModelAction->setToolTip(tr("Save the trained forest as a model file for tofcli predict, with a Markdown model card"));
  QAction* exportPredictionsAction = file->addAction(tr("Export &Predictions..."));
  exportPredictionsAction->setToolTip(tr("The forest's labels, posteriors and uncertainty for every frame of the recording"));
  QAction* exportLabelsAction = file->addAction(tr("Export &Labels..."));
  exportLabelsAction->setToolTip(tr("The painted labels of the recording as palette PNGs with a class file"));
  QAction* exportCloudAction = file->addAction(tr("Export Frame &Cloud..."));
  exports_ = new ExportReactions;
  exports_->context = std::make_unique<ReactionContext>(ReactionContext{
      state_, this, tasks_, display_, labelling_, [this](const QString& title, const QString& message) { showError(title, message); },
      [this](const QString& text, int ms) { statusBar()->showMessage(text, ms); }});
  exports_->model = new ExportModelReaction(exportModelAction, *exports_->context);
  exports_->predictions = new ExportPredictionsReaction(exportPredictionsAction, *exports_->context);
  exports_->labels = new ExportLabelsReaction(exportLabelsAction, *exports_->context);
  exports_->cloud = new ExportFrameCloudReaction(exportCloudAction, *exports_->context);
  for (Reaction* r : std::initializer_list<Reaction*>{exports_->predictions, exports_->labels})
    connect(r, &Reaction::finished, this, &MainWindow::exportFinished);
  QAction* shot = file->addAction(tr("Save &Screenshot..."), this, [this] {
    const QString f = QFileDialog::getSaveFileName(this, tr("Save Screenshot"), "tofworkbench.png", tr("PNG images (*.png)"));
    if (!f.isEmpty() && !saveScreenshot(f)) showError(tr("Screenshot"), tr("Could not write %1").arg(f));
  });
  shot->setShortcut(QKeySequence(tr("Ctrl+Shift+S")));
  file->addSeparator();
  QAction* quit = file->addAction(tr("&Quit"), qApp, &QApplication::closeAllWindows);
  quit->setShortcut(QKeySequence::Quit);

  QMenu* edit = menuBar()->addMenu(tr("&Edit"));
  QAction* undo = undo_->createUndoAction(this, tr("&Undo"));
  undo->setShortcut(QKeySequence::Undo);
  QAction* redo = undo_->createRedoAction(this, tr("&Redo"));
  QList<QKeySequence> redoKeys = QKeySequence::keyBindings(QKeySequence::Redo);
  if (!redoKeys.contains(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z))) redoKeys.prepend(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z));
  redo->setShortcuts(redoKeys);
  edit->addAction(undo);
  edit->addAction(redo);

  QMenu* view = menuBar()->addMenu(tr("&View"));
  display_->addStreamActions(view);
  view->addSeparator();
  QAction* fit = view->addAction(tr("&Fit Image"), display_->imageView(), &widgets::FrameImageView::resetZoom);
  fit->setShortcut(QKeySequence(tr("F")));
  QAction* reset3d = view->addAction(tr("&Reset 3D View"), display_->cloudView(), &widgets::PointCloudView::resetCamera);
  reset3d->setShortcut(QKeySequence(tr("Ctrl+R")));
  view->addSeparator();
  view->addAction(tr("Frame &Memory Limit..."), this, [this] {
    bool ok = false;
    const int mib = QInputDialog::getInt(this, tr("Frame memory limit"),
                                         tr("Resident memory the workbench stays under while it keeps frames of the\n"
                                            "recording in memory for fast browsing (MiB):"),
                                         memoryLimitMiB(), 256, 1 << 20, 256, &ok);
    if (ok) setMemoryLimitMiB(mib);
  });

  QMenu* frame = menuBar()->addMenu(tr("F&rame"));
  QToolBar* nav = addToolBar(tr("Navigation"));
  nav->setObjectName("navigationToolbar");
  struct Nav {
    QString text;
    QKeySequence key;
    void (widgets::FrameBrowser::*slot)();
  };
  const Nav navs[] = {{tr("First Frame"), QKeySequence(Qt::Key_Home), &widgets::FrameBrowser::first},
                      {tr("Previous Frame"), QKeySequence(Qt::Key_PageUp), &widgets::FrameBrowser::previous},
                      {tr("Next Frame"), QKeySequence(Qt::Key_PageDown), &widgets::FrameBrowser::next},
                      {tr("Last Frame"), QKeySequence(Qt::Key_End), &widgets::FrameBrowser::last}};
  for (const Nav& n : navs) {
    QAction* a = frame->addAction(n.text, browser_, n.slot);
    a->setShortcut(n.key);
    a->setToolTip(QString("%1 (%2)").arg(n.text, n.key.toString(QKeySequence::NativeText)));
    nav->addAction(a);
  }
  nav->addSeparator();
  recordingBox_ = new QComboBox(nav);
  recordingBox_->setObjectName("recordingChooser");
  recordingBox_->setToolTip(tr("Recording of the project to show"));
  recordingBox_->setMinimumContentsLength(12);
  connect(recordingBox_, qOverload<int>(&QComboBox::activated), this, &MainWindow::selectRecording);
  recordingAction_ = nav->addWidget(recordingBox_);
  recordingAction_->setVisible(false);
  nav->addSeparator();
  nav->addAction(open);
  nav->addAction(demo);

  QMenu* tools = menuBar()->addMenu(tr("&Tools"));
  QAction* calibrate = tools->addAction(tr("&Calibrate Rig..."), this, &MainWindow::openCalibration);
  calibrate->setShortcut(QKeySequence(tr("Ctrl+K")));
  calibrate->setToolTip(tr("Calibrate the ToF and colour cameras from the checkerboard recording shown"));
  QAction* pre = tools->addAction(tr("&Preprocessing..."), this, [this] {
    openPreprocessing();
    setStream(Stream::PreprocessedDepth);
  });
  pre->setShortcut(QKeySequence(tr("Ctrl+P")));
  pre->setToolTip(tr("Amplitude threshold, median filter and jump-edge removal, as the forests see the depth"));
  QAction* label = tools->addAction(tr("&Label and Train..."), this, &MainWindow::openLabelling);
  label->setShortcut(QKeySequence(tr("Ctrl+L")));
  label->setToolTip(tr("Paint classes on the frames and train a per-pixel forest on them"));
  QAction* evaluate = tools->addAction(tr("&Evaluate Models..."), this, &MainWindow::openEvaluation);
  evaluate->setShortcut(QKeySequence(tr("Ctrl+E")));
  evaluate->setToolTip(tr("Two of the project's models side by side on the ground-truth frames nobody painted"));
  // Painting keys act while the label panel is open: 1-9 choose a class, [ ] the brush size,
  // B / E / G the tool, T trains.
  for (int k = 0; k < 9; ++k) {
    auto* a = new QAction(this);
    a->setShortcut(QKeySequence(Qt::Key_1 + k));
    connect(a, &QAction::triggered, this, [this, k] {
      if (labelDock_->isVisible()) labelPanel_->chooseClassRow(k);
    });
    addAction(a);
  }
  auto key = [this](QKeySequence seq, std::function<void()> fn) {
    auto* a = new QAction(this);
    a->setShortcut(seq);
    connect(a, &QAction::triggered, this, [this, fn] {
      if (labelDock_->isVisible()) fn();
    });
    addAction(a);
    return a;
  };
  key(QKeySequence(Qt::Key_BracketLeft), [this] { labelPanel_->setBrushRadius(labelPanel_->brushRadius() - 1); });
  key(QKeySequence(Qt::Key_BracketRight), [this] { labelPanel_->setBrushRadius(labelPanel_->brushRadius() + 1); });
  key(QKeySequence(Qt::Key_T), [this] { training_->train(); });
  // Enter and Esc belong to the polygon only while one is drawn (spin boxes and lists keep them otherwise).
  labelling_->setPolygonKeys({key(QKeySequence(Qt::Key_Return), [this] { labelling_->closePolygon(); }),
                              key(QKeySequence(Qt::Key_Enter), [this] { labelling_->closePolygon(); }),
                              key(QKeySequence(Qt::Key_Escape), [this] { labelling_->cancelPolygon(); })});
  for (auto [k, name] : {std::pair{Qt::Key_B, "brushTool"}, std::pair{Qt::Key_E, "eraserTool"}, std::pair{Qt::Key_G, "fillTool"},
                         std::pair{Qt::Key_P, "polygonTool"}})
    key(QKeySequence(k), [this, n = QString(name)] {
      if (auto* b = labelPanel_->findChild<QAbstractButton*>(n)) b->click();
    });

  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(tr("&About ToF Workbench"), this, [this] {
    QMessageBox::about(this, tr("About ToF Workbench"),
                       tr("<b>ToF Workbench</b> 0.1<p>Label Time-of-Flight and colour recordings, calibrate the rig "
                          "and train per-pixel random forests.</p>"));
  });
}
void MainWindow::updateTitle() {
  QString t = tr("ToF Workbench");
  if (state_.project) t = QString("%1 - %2").arg(fromStd(state_.project->name), t);
  if (state_.recording) t = QString("%1 [%2]").arg(t, fromStd(state_.recording->info().name));
  setWindowTitle(t);
}

void MainWindow::showError(const QString& title, const QString& message) {
  lastError_ = message;
  statusBar()->showMessage(message, 10000);
  Q_EMIT openFailed(message);
  // Under test and screenshot runs there is nobody to click the box away.
  if (!qApp->property("tof_no_dialogs").toBool()) QMessageBox::warning(this, title, message);
}

void MainWindow::openDialog() {
  const QString dir = QFileDialog::getExistingDirectory(this, tr("Open Project or Recording Folder"));
  if (!dir.isEmpty()) openPath(dir);
}

bool MainWindow::openPath(const QString& path) {
  namespace fs = std::filesystem;
  const std::string p = path.toStdString();
  QString missing;  // a project's recordings that cannot be read, said in the status bar
  QStringList missingIds;
  try {
    if (fs::exists(projectManifestPath(p))) {
      auto project = std::make_unique<Project>(loadProject(p));
      // The first recording that opens is shown; one that moved does not keep the project shut.
      std::unique_ptr<RecordingReader> reader;
      int index = 0;
      QStringList problems;
      std::set<std::string> reported;
      // Every recording whose manifest is not where the project says (moved or deleted).
      for (const RecordingStatus& st : recordingStatus(*project))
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
      state_.project = std::move(project);
      state_.recordingIndex = index;
      undo_->clear();
      labelPanel_->setClasses(state_.project->classes);
      training_->loadHistory();
      if (reader)
        showRecording(std::move(reader));
      else
        showNoRecording(state_.project->recordings.empty() ? tr("No recording yet: File > Add Recording to Project")
                                                     : tr("None of the project's recordings can be read"));
    } else if (fs::exists(fs::path(p) / recordingManifestName())) {
      auto reader = openRecordingChecked(p);
      releaseShownRecording();
      state_.project.reset();
      state_.recordingIndex = 0;
      undo_->clear();
      training_->clearHistory();
      labelPanel_->setClasses(reader->info().classes);
      showRecording(std::move(reader));
    } else {
      throw FileNotFoundError(p, "neither a project (project.json) nor a recording (recording.json)");
    }
  } catch (const Error& e) {
    showError(tr("Cannot open"), fromStd(e.what()));
    return false;
  }
  refreshRecordingChooser();
  rememberRecent(path);
  updateProjectActions();
  labelling_->updatePaintMode();
  if (!missing.isEmpty()) {
    statusBar()->showMessage(tr("Opened %1; cannot read: %2").arg(path, missing), 20000);
    offerToLocate(missingIds);
  } else
    statusBar()->showMessage(tr("Opened %1").arg(path), 5000);
  return true;
}

void MainWindow::openImport(const QString& source) {
  const QString target = state_.project ? fromStd((std::filesystem::path(state_.project->folder) / "recordings").string()) : QString();
  auto* dialog = new widgets::ImportDialog(target, state_.project != nullptr, this);
  dialog->setAttribute(Qt::WA_DeleteOnClose);
  connect(dialog, &widgets::ImportDialog::importFinished, this, [this, dialog](bool ok) {
    if (ok) addImportedRecording(dialog->importedFolder(), dialog->addToProject());
  });
  if (!source.isEmpty()) dialog->setSource(source);
  dialog->open();
}

bool MainWindow::addImportedRecording(const QString& folder, bool toProject) {
  if (!toProject || !state_.project) return openPath(folder);
  return addRecordingToProject(folder);
}

int MainWindow::applyRigToProject(const Rig& rig) {
  if (!state_.recording) return 0;
  std::vector<std::string> folders;
  if (state_.project)
    for (const auto& r : state_.project->recordings) folders.push_back(state_.project->recordingPath(r));
  else
    folders.push_back(state_.recording->folder());
  int applied = 0;
  QStringList skipped;
  for (const auto& f : folders) {
    try {
      applyRigToRecording(rig, f);
      ++applied;
    } catch (const Error& e) {
      skipped << fromStd(e.what());  // another rig's recording: left as it was
    }
  }
  // Show the recording again: registration and 3D now use the new calibration.
  const int frame = std::max(0, currentFrame());
  try {
    showRecording(openRecordingChecked(state_.recording->folder()));
    browser_->setCurrentFrame(frame);
  } catch (const Error& e) {
    showError(tr("Cannot reopen the recording"), fromStd(e.what()));
  }
  QString message = tr("The calibration is used by %n recording(s)", nullptr, applied);
  if (!skipped.isEmpty()) message += tr("; left alone (other cameras): %1").arg(skipped.join("; "));
  statusBar()->showMessage(message, 15000);
  return applied;
}

std::unique_ptr<RecordingReader> MainWindow::openRecordingChecked(const std::string& folder) {
  auto reader = std::make_unique<RecordingReader>(folder);
  if (reader->frameCount() == 0) throw BadInputError(folder, "the recording has no frames");
  (void)reader->readFrame(0);  // fail here, before anything on screen changes
  return reader;
}



void MainWindow::releaseShownRecording() {
  labelling_->releaseRecording();  // its stroke finished, every label written
  training_->releaseRecording();
  tasks_->dataChanged();
  state_.frame.reset();
  state_.shownFrame = state_.pendingFrame = -1;
  timeline_->setRecording(nullptr);  // nothing may read through the old reader from here on
  browser_->setRecording(nullptr);
  state_.frameCache.reset();
  state_.recording.reset();
}

void MainWindow::showRecording(std::unique_ptr<RecordingReader> reader) {
  releaseShownRecording();
  state_.recording = std::move(reader);
  state_.frameCache = std::make_unique<FrameCache>(*state_.recording, frameCacheBudget(memoryLimitBytes_, residentBytes()));
  QPointer<MainWindow> self(this);
  const RecordingReader* shownReader = state_.recording.get();
  state_.frameCache->setReadyCallback([self, shownReader](int index, bool) {
    // On the loader's thread: show it on the GUI thread, if still wanted.
    QMetaObject::invokeMethod(
        self, [self, shownReader, index] {
          if (self && self->state_.recording.get() == shownReader && self->state_.pendingFrame == index) self->showFrame(index);
        },
        Qt::QueuedConnection);
  });
  browser_->setRecording(state_.recording.get());
  timeline_->setRecording(state_.recording.get());
  labelPanel_->suggestBrushFor(state_.recording->rig().tof.width(), state_.recording->rig().tof.height());
  display_->recordingShown();
  updateTitle();
  browser_->setCurrentFrame(0);
}

bool MainWindow::selectRecording(int index) {
  if (!state_.project || index < 0 || index >= static_cast<int>(state_.project->recordings.size())) return false;
  try {
    auto reader = openRecordingChecked(state_.project->recordingPath(state_.project->recordings[static_cast<size_t>(index)]));
    releaseShownRecording();  // before the index moves: a stroke in progress belongs to the old recording
    state_.recordingIndex = index;
    showRecording(std::move(reader));
  } catch (const Error& e) {
    showError(tr("Cannot open recording"), fromStd(e.what()));
    recordingBox_->blockSignals(true);  // the chooser keeps naming what is shown
    recordingBox_->setCurrentIndex(state_.recording ? state_.recordingIndex : -1);
    recordingBox_->blockSignals(false);
    return false;
  }
  recordingBox_->blockSignals(true);
  recordingBox_->setCurrentIndex(index);
  recordingBox_->blockSignals(false);
  return true;
}

void MainWindow::openDemo() {
  const std::string folder = synth::defaultDemoFolder();
  tasks_->run(Lane::Foreground, tr("Preparing the demo project"), [folder](const JobControl& job) { synth::ensureDemoProject(folder, job); },
              [this, folder](const widgets::TaskResult& r) {
                if (r.ok())
                  openPath(fromStd(folder));
                else
                  showError(tr("Demo project"), r.message);
              });
}

void MainWindow::openCalibration() {
  if (!calibration_) {
    calibration_ = new widgets::CalibrationPanel(this);
    connect(calibration_, &widgets::CalibrationPanel::applyRigRequested, this, [this](const Rig& rig) { applyRigToProject(rig); });
    calibrationDock_ = new QDockWidget(tr("Calibration"), this);
    calibrationDock_->setObjectName("calibrationDock");
    calibrationDock_->setWidget(calibration_);  // its controls scroll (the rig view, a GL widget, does not)
    addDockWidget(Qt::BottomDockWidgetArea, calibrationDock_);
    splitDockWidget(timelineDock_, calibrationDock_, Qt::Vertical);  // the timeline stays a strip across the window
  }
  if (state_.recording) calibration_->setRecording(fromStd(state_.recording->folder()));
  const bool opening = !calibrationDock_->isVisible();
  calibrationDock_->show();
  calibrationDock_->raise();
  // Opened at the panel's preferred height where the window has room (all parameters and
  // controls in view); on a short screen it takes what is left and its controls scroll.
  if (opening) resizeDocks({calibrationDock_}, {calibrationDock_->sizeHint().height()}, Qt::Vertical);
}

void MainWindow::openPreprocessing() {
  preprocessDock_->show();
  preprocessDock_->raise();
}


void MainWindow::openEvaluation() {
  if (!evaluation_) {
    evaluation_ = new widgets::EvaluationPanel(this);
    evaluationDock_ = new QDockWidget(tr("Evaluation"), this);
    evaluationDock_->setObjectName("evaluationDock");
    evaluationDock_->setWidget(evaluation_);
    addDockWidget(Qt::BottomDockWidgetArea, evaluationDock_);
    splitDockWidget(timelineDock_, evaluationDock_, Qt::Vertical);
    connect(evaluation_, &widgets::EvaluationPanel::evaluateRequested, this, &MainWindow::evaluateModels);
  }
  const QStringList names = training_->historyLabels();
  const int n = static_cast<int>(names.size());
  evaluation_->setModels(names, std::max(0, n - 2), std::max(0, n - 1));  // the two newest
  evaluationDock_->show();
  evaluationDock_->raise();
}


void MainWindow::openLabelling() {
  labelDock_->show();
  labelDock_->raise();
  labelling_->updatePaintMode();
}

int MainWindow::memoryLimitMiB() const { return static_cast<int>(memoryLimitBytes_ >> 20); }

void MainWindow::setMemoryLimitMiB(int mib) {
  mib = std::clamp(mib, 256, 1 << 20);
  memoryLimitBytes_ = static_cast<std::size_t>(mib) << 20;
  QSettings("ToFWorkbench", "tofworkbench").setValue("frames/memoryLimitMiB", mib);
  if (state_.frameCache) {
    // What the process holds besides the cached frames is the baseline.
    const std::size_t cached = state_.frameCache->stats().residentBytes, now = residentBytes();
    state_.frameCache->setLimitBytes(frameCacheBudget(memoryLimitBytes_, now > cached ? now - cached : 0));
  }
  statusBar()->showMessage(tr("Frames kept in memory: up to %1 MiB in all").arg(mib), 5000);
}

void MainWindow::showFrame(int index) {
  if (!state_.recording || !state_.frameCache) return;
  labelling_->onStrokeFinished();  // PageDown during a drag: the stroke so far stays with its own frame
  labelling_->cancelPolygon();     // its corners belong to the frame they were clicked on
  std::shared_ptr<const Frame> next;
  const bool scrubbing = browser_->isScrubbing() || timeline_->isScrubbing();
  try {
    // While scrubbing, never wait for the disk: show what is loaded, the rest when it arrives.
    next = scrubbing ? state_.frameCache->tryGet(index) : state_.frameCache->get(index);
  } catch (const Error& e) {
    // The views keep the last good frame; the message names the broken file.
    state_.pendingFrame = -1;
    showError(tr("Cannot read frame"), fromStd(e.what()));
    return;
  }
  if (!next) {
    state_.pendingFrame = index;
    frameLabel_->setText(tr("Frame %1 / %2   loading...").arg(index).arg(state_.recording->frameCount()));
    timeline_->setCurrentFrame(index);
    return;
  }
  state_.pendingFrame = -1;
  state_.frame = std::move(next);
  state_.shownFrame = index;
  timeline_->setCurrentFrame(index);
  state_.points = backProject(state_.frame->depth, state_.recording->rig().tof);
  display_->frameShown();  // its colour registered, its preprocessing
  frameLabel_->setText(tr("Frame %1 / %2   valid depth %3 %")
                           .arg(index)
                           .arg(state_.recording->frameCount())
                           .arg(100.0 * countValidDepth(state_.frame->depth) / static_cast<double>(state_.frame->depth.total()), 0, 'f', 1));
  labelling_->frameShown(index);
  labelling_->updatePaintMode();
  display_->refresh2D(display_->autoWindow());
  display_->refresh3D();
  training_->frameShown(index);
  Q_EMIT frameShown(index);
}

bool MainWindow::saveScreenshot(const QString& file) {
  QSaveFile out(file);  // atomic: the PNG appears whole or not at all
  if (!out.open(QIODevice::WriteOnly)) return false;
  // The 3D views are native OpenGL windows, which a widget grab leaves blank: draw what they show.
  QPixmap shot = grab();
  {
    QPainter painter(&shot);
    for (widgets::PointCloudView* v : findChildren<widgets::PointCloudView*>())
      if (v->isVisible()) painter.drawImage(QRect(v->mapTo(this, QPoint(0, 0)), v->size()), v->grabFramebuffer());
  }
  if (!shot.save(&out, "PNG")) {
    out.cancelWriting();
    return false;
  }
  return out.commit();
}
// The API the tests and the other parts of the window drive, answered by the controllers.
void MainWindow::applyLabelEdit(int recording, const LabelEdit& edit, bool undo) { labelling_->applyLabelEdit(recording, edit, undo); }
void MainWindow::setClassTable(const ClassTable& classes) { labelling_->setClassTable(classes); }
bool MainWindow::addClass(const QString& name, const QColor& colour) { return labelling_->addClass(name, colour); }
bool MainWindow::renameClass(std::uint16_t id, const QString& name) { return labelling_->renameClass(id, name); }
bool MainWindow::recolourClass(std::uint16_t id, const QColor& colour) { return labelling_->recolourClass(id, colour); }
bool MainWindow::moveClass(std::uint16_t id, int index) { return labelling_->moveClass(id, index); }
bool MainWindow::mergeClass(std::uint16_t from, std::uint16_t into) { return labelling_->mergeClass(from, into); }
bool MainWindow::isEditingClasses() const { return labelling_->classEditRunning(); }
bool MainWindow::isWriting() const { return tasks_->pendingWrites() > 0; }
void MainWindow::train() { training_->train(); }
bool MainWindow::isTraining() const { return training_->isTraining(); }
int MainWindow::modelHistorySize() const { return training_->historySize(); }
bool MainWindow::restoreModel(int index) { return training_->restoreModel(index); }
bool MainWindow::exportModel(const QString& path) { return exports_->model->exportTo(path); }
bool MainWindow::exportFrameCloud(const QString& path) { return exports_->cloud->exportTo(path); }
void MainWindow::exportPredictions(const QString& folder) { exports_->predictions->exportTo(folder); }
void MainWindow::exportLabels(const QString& folder) { exports_->labels->exportTo(folder); }

void MainWindow::evaluateModels(int a, int b) {
  if (!evaluation_) openEvaluation();
  training_->evaluateModels(evaluation_, a, b);
}

}  // namespace tof::workbench
