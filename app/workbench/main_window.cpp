#include "app/workbench/main_window.h"
#include "app/workbench/label_overlay.h"

#include <QAction>
#include <QPainter>
#include <QApplication>
#include <QAbstractButton>
#include <QCheckBox>
#include <QAbstractItemView>
#include <QComboBox>
#include <QStandardItemModel>
#include <QDateTime>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QIcon>
#include <QInputDialog>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QPointer>
#include <QProgressBar>
#include <QSaveFile>
#include <QScrollArea>
#include <QSettings>
#include <QSlider>
#include <QSplitter>
#include <QStatusBar>
#include <QThreadPool>
#include <QTimer>
#include <QToolBar>
#include <QUndoCommand>
#include <QUndoStack>
#include <QVBoxLayout>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <set>
#include <utility>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error/errors.h"
#include "core/evaluation/metrics.h"
#include "core/exporters/cloud_export.h"
#include "core/features/feature_cache.h"
#include "core/features/frame_features.h"
#include "core/forest/batch_predict.h"
#include "core/forest/label_next.h"
#include "core/forest/model_card.h"
#include "core/forest/model_file.h"
#include "core/forest/training_budget.h"
#include "core/forest/pixel_forest.h"
#include "core/geometry/point_cloud.h"
#include "core/imaging/colour_map.h"
#include "core/io/atomic_file.h"
#include "core/io/frame_cache.h"
#include "core/io/recording.h"
#include "core/labels/label_edit.h"
#include "core/memory/allocator.h"
#include "core/preprocess/preprocess.h"
#include "core/project/label_export.h"
#include "core/project/project.h"
#include "core/project/project_setup.h"
#include "core/registration/registration.h"
#include "core/synth/demo_project.h"
#include "core/task/thread_priority.h"
#include "widgets/browser/frame_browser.h"
#include "widgets/browser/timeline_strip.h"
#include "widgets/calibration/calibration_panel.h"
#include "widgets/evaluation/evaluation_panel.h"
#include "widgets/importing/import_dialog.h"
#include "widgets/common/flow_bar.h"
#include "widgets/common/image_convert.h"
#include "widgets/common/scrolling.h"
#include "widgets/common/task_runner.h"
#include "widgets/common/wheel_guard.h"
#include "widgets/labelling/label_panel.h"
#include "widgets/preprocess/preprocess_panel.h"
#include "widgets/views/frame_image_view.h"
#include "widgets/views/point_cloud_view.h"

namespace tof::workbench {
namespace {

bool onToFGrid(Stream s) { return s != Stream::ColourLeft && s != Stream::ColourRight; }
/// The forest's own maps: they change with every new prediction, and no prediction is drawn over them.
bool isForestMap(Stream s) { return s == Stream::Uncertainty || s == Stream::ClassProbability || s == Stream::Margin; }

/// The smallest rectangle around the pixels of a label image `cols` wide (row-major indices).
cv::Rect boundsOf(const std::vector<int>& pixels, int cols) {
  if (pixels.empty() || cols <= 0) return {};
  int x0 = cols, x1 = -1, y0 = pixels.front() / cols, y1 = y0;
  for (const int i : pixels) {
    const int y = i / cols, x = i - y * cols;
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

QString fromStd(const std::string& s) { return QString::fromStdString(s); }

/// One label edit on the undo stack. The edit is already applied when pushed, so the first
/// redo() does nothing.
class LabelCommand : public QUndoCommand {
 public:
  LabelCommand(MainWindow* w, int recording, LabelEdit e, const QString& text)
      : QUndoCommand(text), window_(w), recording_(recording), edit_(std::move(e)) {}
  void redo() override {
    if (first_) {
      first_ = false;
      return;
    }
    window_->applyLabelEdit(recording_, edit_, false);
  }
  void undo() override { window_->applyLabelEdit(recording_, edit_, true); }

 private:
  MainWindow* window_;
  int recording_;
  LabelEdit edit_;
  bool first_ = true;
};

/// A class edit: the table before and after, and the label edits it made on every frame.
class ClassCommand : public QUndoCommand {
 public:
  ClassCommand(MainWindow* w, ClassTable before, ClassTable after, std::vector<std::pair<int, LabelEdit>> edits, const QString& text)
      : QUndoCommand(text), window_(w), before_(std::move(before)), after_(std::move(after)), edits_(std::move(edits)) {}
  void redo() override {
    if (first_) {
      first_ = false;
      return;
    }
    for (const auto& [recording, e] : edits_) window_->applyLabelEdit(recording, e, false);
    window_->setClassTable(after_);
  }
  void undo() override {
    window_->setClassTable(before_);
    for (const auto& [recording, e] : edits_) window_->applyLabelEdit(recording, e, true);
  }

 private:
  MainWindow* window_;
  ClassTable before_, after_;
  std::vector<std::pair<int, LabelEdit>> edits_;
  bool first_ = true;
};

}  // namespace

/// What retraining keeps: the features of every frame labelled so far (in the order they were
/// first labelled, which the feature cache's keys refer to) and the cache itself.
struct MainWindow::Training {
  features::FeatureSpec spec;
  PreprocessSettings preprocess;
  std::string recording;
  std::vector<int> frameOrder;
  std::vector<features::FrameFeatures> frames;
  std::unique_ptr<features::FeatureCache> cache;
};

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  runParallelWorkersInTheBackground();  // training and prediction give way to the GUI thread
  memoryLimitBytes_ = static_cast<std::size_t>(
                          std::clamp(QSettings("ToFWorkbench", "tofworkbench").value("frames/memoryLimitMiB", 2048).toInt(), 256, 1 << 20))
                      << 20;
  tasks_ = new widgets::TaskRunner(this);
  undo_ = new QUndoStack(this);
  labelWriter_ = new QThreadPool(this);
  labelWriter_->setMaxThreadCount(1);
  liveTimer_ = new QTimer(this);
  liveTimer_->setSingleShot(true);
  liveTimer_->setInterval(60);  // debounce: a burst of strokes trains once
  connect(liveTimer_, &QTimer::timeout, this, [this] {
    liveRun_ = true;
    train();
  });
  rankTasks_ = new widgets::TaskRunner(this);
  registrationTasks_ = new widgets::TaskRunner(this);
  rankTimer_ = new QTimer(this);
  rankTimer_->setSingleShot(true);
  rankTimer_->setInterval(800);  // after Live mode's burst of trainings, not during it
  connect(rankTimer_, &QTimer::timeout, this, &MainWindow::rankFramesForLabelling);
  if (auto* app = qobject_cast<QApplication*>(QCoreApplication::instance())) widgets::installWheelGuard(*app);
  buildViews();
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
  tasks_->cancel();
  labelWriter_->waitForDone();  // every painted label reaches the disk before the window goes
}

int MainWindow::currentFrame() const { return shownFrame_; }
int MainWindow::frameCount() const { return browser_->frameCount(); }

void MainWindow::buildViews() {
  imageView_ = new widgets::FrameImageView(this);
  cloudView_ = new widgets::PointCloudView(this);

  // 2D side: a small tool bar over the image (it wraps when the view is narrow: every control
  // stays in sight with both docks open).
  auto* left = new QWidget(this);
  auto* leftBar = new widgets::FlowBar(left);
  leftBar->setObjectName("imageViewBar");
  streamBox_ = new QComboBox(left);
  streamBox_->setObjectName("streamBox");
  streamBox_->addItem(tr("Depth"), static_cast<int>(Stream::Depth));
  streamBox_->addItem(tr("Amplitude"), static_cast<int>(Stream::Amplitude));
  streamBox_->addItem(tr("Confidence"), static_cast<int>(Stream::Confidence));
  streamBox_->addItem(tr("Colour (left camera)"), static_cast<int>(Stream::ColourLeft));
  streamBox_->addItem(tr("Colour (right camera)"), static_cast<int>(Stream::ColourRight));
  streamBox_->addItem(tr("Colour on depth grid"), static_cast<int>(Stream::RegisteredColour));
  streamBox_->addItem(tr("Ground truth"), static_cast<int>(Stream::GroundTruth));
  streamBox_->addItem(tr("Preprocessed depth"), static_cast<int>(Stream::PreprocessedDepth));
  streamBox_->addItem(tr("Forest uncertainty"), static_cast<int>(Stream::Uncertainty));
  streamBox_->addItem(tr("Forest: probability of the chosen class"), static_cast<int>(Stream::ClassProbability));
  streamBox_->addItem(tr("Forest margin"), static_cast<int>(Stream::Margin));
  streamBox_->setToolTip(tr("Which stream the 2D view shows"));
  leftBar->addGroup({new QLabel(tr("Show "), left), streamBox_});
  leftBar->addSeparator();
  // As wide as "Colour (left camera)", not as the longest name: the toolbar keeps room for the
  // stream's own controls; the list opens wide enough for every name.
  streamBox_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  streamBox_->setMinimumContentsLength(18);
  streamBox_->view()->setMinimumWidth(streamBox_->view()->sizeHintForColumn(0) + 24);
  autoWindow_ = new QCheckBox(tr("Auto window"), left);
  autoWindow_->setObjectName("autoWindow");
  autoWindow_->setChecked(true);
  autoWindow_->setToolTip(tr("Window depth and amplitude to the 1st..99th percentile of each frame"));
  lowBox_ = new QDoubleSpinBox(left);
  highBox_ = new QDoubleSpinBox(left);
  for (QDoubleSpinBox* b : {lowBox_, highBox_}) {
    b->setMaximumWidth(95);
    b->setRange(-1e6, 1e6);
    b->setDecimals(3);
    b->setKeyboardTracking(false);
  }
  lowBox_->setToolTip(tr("Value shown at the bottom of the colour scale (depth in metres)"));
  highBox_->setToolTip(tr("Value shown at the top of the colour scale (depth in metres)"));
  windowGroup_ = leftBar->addGroup({autoWindow_, lowBox_, new QLabel(QStringLiteral("\u2013"), left), highBox_});
  edgesBox_ = new QCheckBox(tr("Depth edges"), left);
  edgesBox_->setObjectName("depthEdges");
  edgesBox_->setToolTip(tr("Draw the depth image's edges on the colour image: with a good calibration they follow the outlines"));
  leftBar->addWidget(edgesBox_);
  blendSlider_ = new QSlider(Qt::Horizontal, left);
  blendSlider_->setObjectName("colourDepthBlend");
  blendSlider_->setRange(0, 100);
  blendSlider_->setValue(100);
  blendSlider_->setMaximumWidth(140);
  blendSlider_->setToolTip(tr("Blend the registered colour (right) with the depth picture (left)"));
  leftBar->addWidget(blendSlider_);
  connect(edgesBox_, &QCheckBox::toggled, this, [this] { refresh2D(false); });
  connect(blendSlider_, &QSlider::valueChanged, this, [this] { refresh2D(false); });
  auto* leftLayout = new QVBoxLayout(left);
  leftLayout->setContentsMargins(0, 0, 0, 0);
  leftLayout->setSpacing(0);
  leftLayout->addWidget(leftBar);
  leftLayout->addWidget(imageView_, 1);

  auto* right = new QWidget(this);
  auto* rightBar = new widgets::FlowBar(right);
  rightBar->setObjectName("cloudViewBar");
  colouringBox_ = new QComboBox(right);
  colouringBox_->addItem(tr("Colour"), static_cast<int>(CloudColouring::RegisteredColour));
  colouringBox_->addItem(tr("Depth"), static_cast<int>(CloudColouring::Depth));
  colouringBox_->addItem(tr("Amplitude"), static_cast<int>(CloudColouring::Amplitude));
  colouringBox_->addItem(tr("Ground truth"), static_cast<int>(CloudColouring::GroundTruth));
  colouringBox_->addItem(tr("Forest prediction"), static_cast<int>(CloudColouring::Prediction));
  colouringBox_->addItem(tr("Forest uncertainty"), static_cast<int>(CloudColouring::Uncertainty));
  colouringBox_->setToolTip(tr("How the 3D view colours its points"));
  colouringBox_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  colouringBox_->setMinimumContentsLength(12);
  colouringBox_->view()->setMinimumWidth(colouringBox_->view()->sizeHintForColumn(0) + 24);
  rightBar->addGroup({new QLabel(tr("Colour by "), right), colouringBox_});
  paint3D_ = new QAction(tr("Paint"), right);
  rightBar->addAction(paint3D_);
  paint3D_->setObjectName("paint3D");
  paint3D_->setCheckable(true);
  paint3D_->setEnabled(false);
  paint3D_->setToolTip(tr("Paint labels on the points with the left button, with the tool and class of the Labels panel "
                          "(Ctrl+left still turns the view); needs the Labels panel open"));
  auto* resetView = new QAction(tr("Reset view"), right);
  rightBar->addAction(resetView);
  resetView->setToolTip(tr("Look from the ToF camera (R)"));
  connect(resetView, &QAction::triggered, cloudView_, &widgets::PointCloudView::resetCamera);
  auto* rightLayout = new QVBoxLayout(right);
  rightLayout->setContentsMargins(0, 0, 0, 0);
  rightLayout->setSpacing(0);
  rightLayout->addWidget(rightBar);
  rightLayout->addWidget(cloudView_, 1);

  auto* split = new QSplitter(Qt::Horizontal, this);
  split->addWidget(left);
  split->addWidget(right);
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
  hoverLabel_ = new QLabel(this);
  hoverLabel_->setObjectName("hoverLabel");
  progress_ = new QProgressBar(this);
  progress_->setMaximumWidth(220);
  progress_->hide();
  statusBar()->addWidget(hoverLabel_, 1);
  statusBar()->addPermanentWidget(progress_);
  statusBar()->addPermanentWidget(frameLabel_);

  timeline_ = new widgets::TimelineStrip(this);
  timeline_->setObjectName("timeline");
  timelineDock_ = new QDockWidget(tr("Timeline"), this);
  timelineDock_->setObjectName("timelineDock");
  timelineDock_->setWidget(timeline_);
  timelineDock_->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable | QDockWidget::DockWidgetClosable);
  addDockWidget(Qt::BottomDockWidgetArea, timelineDock_);
  connect(timeline_, &widgets::TimelineStrip::frameRequested, browser_, &widgets::FrameBrowser::setCurrentFrame);
  connect(timeline_, &widgets::TimelineStrip::scrubbingChanged, this, [this](bool scrubbing) {
    if (!scrubbing && pendingFrame_ >= 0) showFrame(browser_->currentFrame());
  });
  connect(browser_, &widgets::FrameBrowser::scrubbingChanged, this, [this](bool scrubbing) {
    if (!scrubbing && pendingFrame_ >= 0) showFrame(browser_->currentFrame());
  });
  connect(browser_, &widgets::FrameBrowser::currentFrameChanged, this, &MainWindow::showFrame);
  connect(imageView_, &widgets::FrameImageView::pixelHovered, this, &MainWindow::onHover);
  connect(streamBox_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] {
    onHover(QPoint(-1, -1));  // a cursor in one stream's pixels means nothing in another's
    cancelPolygon();          // and a polygon's corners too
    if (static_cast<Stream>(streamBox_->currentData().toInt()) == Stream::PreprocessedDepth) openPreprocessing();
    refresh2D(true);
    updatePaintMode();
  });
  preprocessPanel_ = new widgets::PreprocessPanel(this);
  preprocessDock_ = new QDockWidget(tr("Preprocessing"), this);
  preprocessDock_->setObjectName("preprocessDock");
  preprocessDock_->setWidget(widgets::scrolling(preprocessPanel_, "preprocessScroll", 240, this));
  addDockWidget(Qt::LeftDockWidgetArea, preprocessDock_);
  preprocessDock_->hide();
  labelPanel_ = new widgets::LabelPanel(this);
  labelDock_ = new QDockWidget(tr("Labels and Forest"), this);
  labelDock_->setObjectName("labelDock");
  labelDock_->setWidget(widgets::scrolling(labelPanel_, "labelScroll", 240, this));
  addDockWidget(Qt::RightDockWidgetArea, labelDock_);
  labelDock_->hide();
  connect(labelDock_, &QDockWidget::visibilityChanged, this, [this] {
    updatePaintMode();
    refresh2D(false);
    refresh3D();
  });
  connect(labelPanel_, &widgets::LabelPanel::toolChanged, this, &MainWindow::updatePaintMode);
  connect(labelPanel_, &widgets::LabelPanel::displayChanged, this, [this] {
    refresh2D(false);
    if (static_cast<CloudColouring>(colouringBox_->currentData().toInt()) == CloudColouring::Prediction) refresh3D();
  });
  connect(labelPanel_, &widgets::LabelPanel::trainRequested, this, &MainWindow::train);
  connect(labelPanel_, &widgets::LabelPanel::addClassRequested, this, [this](const QString& name) {
    const Rgb c = distinctClassColour(project_ ? project_->classes.size() : 0);  // far from the others' colours
    addClass(name, QColor(c.r, c.g, c.b));
  });
  connect(labelPanel_, &widgets::LabelPanel::renameClassRequested, this, &MainWindow::renameClass);
  connect(labelPanel_, &widgets::LabelPanel::recolourClassRequested, this, &MainWindow::recolourClass);
  connect(labelPanel_, &widgets::LabelPanel::mergeClassRequested, this, &MainWindow::mergeClass);
  connect(labelPanel_, &widgets::LabelPanel::moveClassRequested, this, [this](std::uint16_t id, int index) {
    if (moveClass(id, index)) labelPanel_->chooseClassRow(index);  // the moved class stays chosen
  });
  connect(labelPanel_, &widgets::LabelPanel::historyChosen, this, &MainWindow::restoreModel);
  connect(labelPanel_, &widgets::LabelPanel::createProjectRequested, this, &MainWindow::createProjectForShownRecording);
  connect(labelPanel_, &widgets::LabelPanel::labelNextChosen, this, [this](int frame, const QRect& region) {
    browser_->setCurrentFrame(frame);
    statusBar()->showMessage(tr("Frame %1: the forest is least sure around pixels %2..%3, %4..%5")
                                 .arg(frame).arg(region.left()).arg(region.right()).arg(region.top()).arg(region.bottom()),
                             10000);
  });
  connect(labelPanel_, &widgets::LabelPanel::liveToggled, this, [this](bool on) {
    if (on) liveTimer_->start();
  });
  connect(imageView_, &widgets::FrameImageView::strokePoint, this, &MainWindow::onStrokePoint);
  connect(imageView_, &widgets::FrameImageView::strokeFinished, this, &MainWindow::onStrokeFinished);
  connect(cloudView_, &widgets::PointCloudView::pointPicked, this, &MainWindow::onPointPicked);
  connect(cloudView_, &widgets::PointCloudView::pickFinished, this, &MainWindow::onStrokeFinished);
  connect(paint3D_, &QAction::toggled, this, [this] {
    updatePaintMode();
    refresh3D();  // the labels appear on the points, or go
  });
  connect(preprocessPanel_, &widgets::PreprocessPanel::settingsChanged, this, [this] {
    recomputePreprocessing();
    refresh2D(false);
    refresh3D();
  });
  connect(colouringBox_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] { refresh3D(); });
  connect(autoWindow_, &QCheckBox::toggled, this, [this](bool on) { if (on) refresh2D(true); });
  for (QDoubleSpinBox* b : {lowBox_, highBox_})
    connect(b, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this] {
      if (lowBox_->signalsBlocked()) return;
      autoWindow_->setChecked(false);
      refresh2D(false);
    });
  // Short jobs (a Live retraining) come and go without touching the status bar; the progress
  // bar appears when a job has run for 400 ms.
  auto* progressDelay = new QTimer(this);
  progressDelay->setSingleShot(true);
  progressDelay->setInterval(400);
  connect(progressDelay, &QTimer::timeout, this, [this] {
    if (!tasks_->isBusy()) return;
    progress_->show();
    statusBar()->showMessage(progress_->format());
  });
  connect(tasks_, &widgets::TaskRunner::started, this, [this, progressDelay](const QString& title) {
    progress_->setRange(0, 0);
    progress_->setFormat(title);
    progressDelay->start();
  });
  connect(tasks_, &widgets::TaskRunner::progress, this, [this](long done, long total, const QString& what) {
    progress_->setRange(0, static_cast<int>(total));
    progress_->setValue(static_cast<int>(done));
    if (progress_->isVisible()) statusBar()->showMessage(what);
    if (labelPanel_->isTraining() && !what.isEmpty()) labelPanel_->setTrainingStep(what);
  });
  connect(tasks_, &widgets::TaskRunner::finished, this, [this, progressDelay] {
    progressDelay->stop();
    // A training asked for while any job ran (a prediction, the demo, another training) starts
    // now, after that job's own result has been handled.
    if (pendingTrain_)
      QTimer::singleShot(0, this, [this] {
        if (!pendingTrain_ || tasks_->isBusy()) return;
        pendingTrain_ = false;
        train();
      });
    if (progress_->isVisible()) {
      progress_->hide();
      statusBar()->clearMessage();
    }
  });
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
                                                   project_ ? fromStd(project_->folder) + "-copy" : QString());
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
    if (!project_ || !recording_) return;
    const QString id = fromStd(recordingId());
    if (!qApp->property("tof_no_dialogs").toBool() &&
        QMessageBox::question(this, tr("Remove Recording"),
                              tr("Remove '%1' from the project? Its recording stays where it is, and its labels stay in the "
                                 "project folder until you delete them; adding it again brings them back.")
                                  .arg(id)) != QMessageBox::Yes)
      return;
    removeShownRecording();
  });
  file->addSeparator();
  QAction* exportModelAction = file->addAction(tr("&Export Model..."), this, [this] {
    const QString f = QFileDialog::getSaveFileName(this, tr("Export Model"), "model.tofforest", tr("ToF Workbench models (*.tofforest)"));
    if (!f.isEmpty()) exportModel(f);
  });
  exportModelAction->setToolTip(tr("Save the trained forest as a model file for tofcli predict, with a Markdown model card"));
  file->addAction(tr("Export &Predictions..."), this, [this] {
    const QString f = QFileDialog::getSaveFileName(this, tr("Export Predictions (a new folder)"), "predictions");
    if (!f.isEmpty()) exportPredictions(f);
  })->setToolTip(tr("The forest's labels, posteriors and uncertainty for every frame of the recording"));
  file->addAction(tr("Export &Labels..."), this, [this] {
    const QString f = QFileDialog::getSaveFileName(this, tr("Export Labels (a new folder)"), "labels");
    if (!f.isEmpty()) exportLabels(f);
  })->setToolTip(tr("The painted labels of the recording as palette PNGs with a class file"));
  file->addAction(tr("Export Frame &Cloud..."), this, [this] {
    const QString f = QFileDialog::getSaveFileName(this, tr("Export Frame Cloud"), QString("frame%1.ply").arg(currentFrame()),
                                                   tr("Point clouds (*.ply *.pcd)"));
    if (!f.isEmpty()) exportFrameCloud(f);
  });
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
  const Stream streams[] = {Stream::Depth,       Stream::Amplitude,        Stream::Confidence,  Stream::ColourLeft,
                            Stream::ColourRight, Stream::RegisteredColour, Stream::GroundTruth, Stream::PreprocessedDepth,
                            Stream::Uncertainty};
  for (int i = 0; i < 9; ++i) {  // Alt+1..9; the forest's other maps are in the stream list
    QAction* a = view->addAction(streamBox_->itemText(i), this, [this, s = streams[i]] { setStream(s); });
    a->setShortcut(QKeySequence(Qt::ALT | static_cast<Qt::Key>(Qt::Key_1 + i)));
    streamActions_.push_back(a);
  }
  view->addSeparator();
  QAction* fit = view->addAction(tr("&Fit Image"), imageView_, &widgets::FrameImageView::resetZoom);
  fit->setShortcut(QKeySequence(tr("F")));
  QAction* reset3d = view->addAction(tr("&Reset 3D View"), cloudView_, &widgets::PointCloudView::resetCamera);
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
  key(QKeySequence(Qt::Key_T), [this] { train(); });
  // Enter and Esc belong to the polygon only while one is drawn (spin boxes and lists keep them otherwise).
  polygonKeys_ = {key(QKeySequence(Qt::Key_Return), [this] { closePolygon(); }),
                  key(QKeySequence(Qt::Key_Enter), [this] { closePolygon(); }),
                  key(QKeySequence(Qt::Key_Escape), [this] { cancelPolygon(); })};
  for (QAction* a : polygonKeys_) a->setEnabled(false);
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
  if (project_) t = QString("%1 - %2").arg(fromStd(project_->name), t);
  if (recording_) t = QString("%1 [%2]").arg(t, fromStd(recording_->info().name));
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
      project_ = std::move(project);
      recordingIndex_ = index;
      undo_->clear();
      labelPanel_->setClasses(project_->classes);
      loadHistory();
      if (reader)
        showRecording(std::move(reader));
      else
        showNoRecording(project_->recordings.empty() ? tr("No recording yet: File > Add Recording to Project")
                                                     : tr("None of the project's recordings can be read"));
    } else if (fs::exists(fs::path(p) / recordingManifestName())) {
      auto reader = openRecordingChecked(p);
      releaseShownRecording();
      project_.reset();
      recordingIndex_ = 0;
      undo_->clear();
      model_.reset();
      history_.clear();
      historyIndex_ = -1;
      showHistory();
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
  updatePaintMode();
  if (!missing.isEmpty()) {
    statusBar()->showMessage(tr("Opened %1; cannot read: %2").arg(path, missing), 20000);
    offerToLocate(missingIds);
  } else
    statusBar()->showMessage(tr("Opened %1").arg(path), 5000);
  return true;
}

void MainWindow::openImport(const QString& source) {
  const QString target = project_ ? fromStd((std::filesystem::path(project_->folder) / "recordings").string()) : QString();
  auto* dialog = new widgets::ImportDialog(target, project_ != nullptr, this);
  dialog->setAttribute(Qt::WA_DeleteOnClose);
  connect(dialog, &widgets::ImportDialog::importFinished, this, [this, dialog](bool ok) {
    if (ok) addImportedRecording(dialog->importedFolder(), dialog->addToProject());
  });
  if (!source.isEmpty()) dialog->setSource(source);
  dialog->open();
}

bool MainWindow::addImportedRecording(const QString& folder, bool toProject) {
  if (!toProject || !project_) return openPath(folder);
  return addRecordingToProject(folder);
}

int MainWindow::applyRigToProject(const Rig& rig) {
  if (!recording_) return 0;
  std::vector<std::string> folders;
  if (project_)
    for (const auto& r : project_->recordings) folders.push_back(project_->recordingPath(r));
  else
    folders.push_back(recording_->folder());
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
    showRecording(openRecordingChecked(recording_->folder()));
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

void MainWindow::clearPrediction() {
  prediction_.release();
  posterior_.release();
  entropy_.release();
  predictionFrame_ = predictionRecording_ = -1;
}

bool MainWindow::modelFitsClasses(const forest::PixelModel& m, QString* why) const {
  if (!project_) return false;
  for (const ClassInfo& c : m.classes.classes()) {
    const ClassInfo* now = project_->classes.find(c.id);
    if (!now || now->name != c.name) {
      if (why) *why = tr("The forest was trained with class '%1', which has changed; train again.").arg(fromStd(c.name));
      return false;
    }
  }
  return true;
}

void MainWindow::releaseShownRecording() {
  onStrokeFinished();  // a stroke belongs to the frame it was painted on
  labelWriter_->waitForDone();
  labelCache_.clear();
  clearPrediction();
  ++generation_;
  frame_.reset();
  shownFrame_ = pendingFrame_ = -1;
  rankTasks_->cancel();
  labelPanel_->setLabelNext({}, 0, tr("Label next: train a forest to rank this recording's frames."));
  timeline_->setRecording(nullptr);  // nothing may read through the old reader from here on
  browser_->setRecording(nullptr);
  frameCache_.reset();
  recording_.reset();
}

void MainWindow::showRecording(std::unique_ptr<RecordingReader> reader) {
  releaseShownRecording();
  recording_ = std::move(reader);
  frameCache_ = std::make_unique<FrameCache>(*recording_, frameCacheBudget(memoryLimitBytes_, residentBytes()));
  QPointer<MainWindow> self(this);
  const RecordingReader* shownReader = recording_.get();
  frameCache_->setReadyCallback([self, shownReader](int index, bool) {
    // On the loader's thread: show it on the GUI thread, if still wanted.
    QMetaObject::invokeMethod(
        self, [self, shownReader, index] {
          if (self && self->recording_.get() == shownReader && self->pendingFrame_ == index) self->showFrame(index);
        },
        Qt::QueuedConnection);
  });
  browser_->setRecording(recording_.get());
  timeline_->setRecording(recording_.get());
  labelPanel_->suggestBrushFor(recording_->rig().tof.width(), recording_->rig().tof.height());
  updateStreamChoices();
  updateTitle();
  browser_->setCurrentFrame(0);
}

bool MainWindow::selectRecording(int index) {
  if (!project_ || index < 0 || index >= static_cast<int>(project_->recordings.size())) return false;
  try {
    auto reader = openRecordingChecked(project_->recordingPath(project_->recordings[static_cast<size_t>(index)]));
    releaseShownRecording();  // before the index moves: a stroke in progress belongs to the old recording
    recordingIndex_ = index;
    showRecording(std::move(reader));
  } catch (const Error& e) {
    showError(tr("Cannot open recording"), fromStd(e.what()));
    recordingBox_->blockSignals(true);  // the chooser keeps naming what is shown
    recordingBox_->setCurrentIndex(recording_ ? recordingIndex_ : -1);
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
  tasks_->run(
      tr("Preparing the demo project"), [folder](const JobControl& job) { synth::ensureDemoProject(folder, job); },
      [this, folder] { openPath(fromStd(folder)); },
      [this](const QString& error) { showError(tr("Demo project"), error); });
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
  if (recording_) calibration_->setRecording(fromStd(recording_->folder()));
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

void MainWindow::recomputePreprocessing() {
  preprocessedDepth_.release(), removed_.release(), preprocessedPoints_.release();
  if (!frame_) return;
  try {
    const PreprocessResult r = preprocessDepth(frame_->depth, frame_->amplitude, recording_->rig().tof, preprocessPanel_->settings());
    preprocessedDepth_ = r.depth;
    removed_ = r.removed;
    preprocessedPoints_ = backProject(r.depth, recording_->rig().tof);
    preprocessPanel_->setResult(r, countValidDepth(frame_->depth));
  } catch (const Error& e) {
    statusBar()->showMessage(tr("Preprocessing: %1").arg(fromStd(e.what())), 8000);
  }
}

std::string MainWindow::recordingId() const {
  if (!project_ || recordingIndex_ < 0 || recordingIndex_ >= static_cast<int>(project_->recordings.size())) return {};
  return project_->recordings[static_cast<size_t>(recordingIndex_)].id;
}

cv::Mat MainWindow::prediction() const {
  return predictionRecording_ == recordingIndex_ && predictionFrame_ == currentFrame() ? prediction_ : cv::Mat();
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
  QStringList names;
  for (const auto& h : history_) names << h.label;
  const int n = static_cast<int>(names.size());
  evaluation_->setModels(names, std::max(0, n - 2), std::max(0, n - 1));  // the two newest
  evaluationDock_->show();
  evaluationDock_->raise();
}

void MainWindow::evaluateModels(int a, int b) {
  if (!evaluation_) openEvaluation();
  const int n = static_cast<int>(history_.size());
  if (!project_ || !recording_ || a < 0 || a >= n || b >= n) {
    evaluation_->showMessage(tr("Choose models of the project's history (train one first)."));
    Q_EMIT evaluated(false);
    return;
  }
  if (!recording_->info().hasGroundTruth) {
    evaluation_->showMessage(tr("This recording has no ground truth to evaluate on; choose one that has."));
    Q_EMIT evaluated(false);
    return;
  }
  if (tasks_->isBusy()) {
    evaluation_->showMessage(tr("Busy: evaluate again when the running job has finished."));
    Q_EMIT evaluated(false);
    return;
  }
  // Frames with ground truth that nobody painted: the models were not trained on them.
  labelWriter_->waitForDone();
  std::vector<int> frames;
  for (int i = 0; i < recording_->frameCount(); ++i)
    if (!labelCache_.count(i) ? !hasLabels(*project_, recordingId(), i) : cv::countNonZero(labelCache_.at(i)) == 0)
      frames.push_back(i);
  if (frames.empty()) {
    evaluation_->showMessage(tr("Every frame carries painted labels: no frame is left that the models were not trained on."));
    Q_EMIT evaluated(false);
    return;
  }
  struct Job {
    std::string file;
    std::shared_ptr<const forest::PixelModel> model;
  };
  std::vector<Job> jobs = {{history_[static_cast<size_t>(a)].file, history_[static_cast<size_t>(a)].model}};
  if (b >= 0 && b != a) jobs.push_back({history_[static_cast<size_t>(b)].file, history_[static_cast<size_t>(b)].model});
  const std::string folder = recording_->folder();
  auto results = std::make_shared<std::vector<evaluation::ConfusionMatrix>>();
  tasks_->run(
      tr("Evaluating models"),
      [jobs, folder, frames, results](const JobControl& job) {
        const RecordingReader reader(folder);
        for (size_t m = 0; m < jobs.size(); ++m) {
          const auto model = jobs[m].model ? jobs[m].model : std::make_shared<const forest::PixelModel>(forest::readPixelModel(jobs[m].file));
          evaluation::ConfusionMatrix cm(model->classes);
          for (size_t k = 0; k < frames.size(); ++k) {
            job.checkCancelled();
            job.report(static_cast<long>(m * frames.size() + k), static_cast<long>(jobs.size() * frames.size()), "evaluating");
            const Frame f = reader.readFrame(frames[k]);
            cm.add(f.groundTruth, forest::predictFrame(*model, features::prepareFrame(f, reader.rig(), forest::predictionSpec(*model), model->preprocess, job)).label);
          }
          results->push_back(std::move(cm));
        }
      },
      [this, results, frames] {
        evaluation_->showResults(results->at(0), results->size() > 1 ? &results->at(1) : nullptr,
                                 tr("On %n ground-truth frame(s) without painted labels (%1 pixels).", nullptr, static_cast<int>(frames.size()))
                                     .arg(results->at(0).total()));
        Q_EMIT evaluated(true);
      },
      [this](const QString& error) {
        evaluation_->showMessage(tr("Evaluation failed: %1").arg(error));
        Q_EMIT evaluated(false);
      });
}

void MainWindow::openLabelling() {
  labelDock_->show();
  labelDock_->raise();
  updatePaintMode();
}

void MainWindow::updatePaintMode() {
  const auto stream = static_cast<Stream>(streamBox_->currentData().toInt());
  const bool canPaint = project_ && labelsReadable_;
  labelPanel_->setEnabledForPainting(
      canPaint,
      project_ ? (recording_ ? tr("The labels of this frame cannot be read; see the status bar.")
                             : tr("Add a recording to the project to paint on it (File > Add Recording to Project)."))
               : tr("Labels belong to a project: make one for this recording (one click below), open a project, or File > New Project."),
      !project_ && recording_, project_ && !recording_);
  imageView_->setPaintMode(labelDock_->isVisible() && canPaint && (onToFGrid(stream) || paintedColourCamera() >= 0));
  paint3D_->setEnabled(labelDock_->isVisible() && canPaint);
  cloudView_->setPaintMode(paint3D_->isEnabled() && paint3D_->isChecked());
  const widgets::LabelTool tool = labelPanel_->tool();
  if (tool != widgets::LabelTool::Polygon) cancelPolygon();
  // A brush in centimetres gets its outline from the depth under the cursor (onHover).
  const bool pointTool = tool == widgets::LabelTool::Fill || tool == widgets::LabelTool::Polygon;
  if (pointTool || labelPanel_->brushRadiusMetres() <= 0)
    imageView_->setBrushRadius(pointTool ? 0 : static_cast<int>(std::lround(labelPanel_->brushRadius() * viewPixelsPerToFPixel())));
}

int MainWindow::paintedColourCamera() const {
  const auto stream = static_cast<Stream>(streamBox_->currentData().toInt());
  if (onToFGrid(stream) || !frame_ || !recording_) return -1;
  const int c = stream == Stream::ColourLeft ? 0 : 1;
  const bool ok = static_cast<size_t>(c) < recording_->rig().colour.size() && static_cast<size_t>(c) < frame_->colour.size() &&
                  !frame_->colour[static_cast<size_t>(c)].empty();
  return ok ? c : -1;
}

double MainWindow::viewPixelsPerToFPixel() const {
  const int c = paintedColourCamera();
  if (c < 0) return 1.0;
  // A ToF pixel's footprint on the colour image, about the ratio of the focal lengths.
  return recording_->rig().colour[static_cast<size_t>(c)].camera.intrinsics().fx / recording_->rig().tof.intrinsics().fx;
}

const cv::Mat& MainWindow::colourOwners(int camera) {
  if (static_cast<size_t>(camera) >= colourOwners_.size()) colourOwners_.resize(static_cast<size_t>(camera) + 1);
  cv::Mat& owners = colourOwners_[static_cast<size_t>(camera)];
  if (owners.empty()) owners = tofPixelsOnColour(points_, recording_->rig().tof, recording_->rig().colour[static_cast<size_t>(camera)]);
  return owners;
}

cv::Point MainWindow::tofPixelUnder(QPoint viewPixel) {
  const int c = paintedColourCamera();
  if (c < 0) return cv::Point(viewPixel.x(), viewPixel.y());
  const cv::Mat& owners = colourOwners(c);
  if (viewPixel.x() < 0 || viewPixel.y() < 0 || viewPixel.x() >= owners.cols || viewPixel.y() >= owners.rows) return cv::Point(-1, -1);
  const int o = owners.at<int>(viewPixel.y(), viewPixel.x());
  return o < 0 ? cv::Point(-1, -1) : cv::Point(o % points_.cols, o / points_.cols);
}

void MainWindow::onStrokePoint(QPoint pixel, bool first) { strokeAt(pixel, first, paintedColourCamera()); }

void MainWindow::onPointPicked(QPoint tofPixel, bool first) {
  if (labelPanel_->tool() == widgets::LabelTool::Polygon) {
    if (first) statusBar()->showMessage(tr("The polygon tool draws in the 2D view; in 3D use the brush, eraser or fill"), 5000);
    return;
  }
  strokeAt(tofPixel, first, -1);
  refresh3D();
}

bool MainWindow::cloudShowsForest() const {
  const auto mode = static_cast<CloudColouring>(colouringBox_->currentData().toInt());
  return mode == CloudColouring::Prediction || mode == CloudColouring::Uncertainty;
}

bool MainWindow::cloudShowsLabels() const { return labelDock_->isVisible() && paint3D_->isChecked(); }

void MainWindow::strokeAt(QPoint pixel, bool first, int colourCamera) {
  if (labels_.empty() || !labelsReadable_) return;
  const widgets::LabelTool tool = labelPanel_->tool();
  const std::uint16_t value = tool == widgets::LabelTool::Eraser ? kUnlabelled : labelPanel_->currentClass();
  if (tool != widgets::LabelTool::Eraser && value == kUnlabelled) {
    statusBar()->showMessage(tr("Choose a class to paint first"), 4000);
    return;
  }
  const cv::Point p(pixel.x(), pixel.y());
  // On a colour image (colourCamera >= 0) labels land on the ToF pixels shown there.
  auto onTofGrid = [&](QPoint q) { return colourCamera < 0 ? cv::Point(q.x(), q.y()) : tofPixelUnder(q); };
  const cv::Size viewSize = colourCamera < 0 ? labels_.size() : colourOwners(colourCamera).size();
  if (tool == widgets::LabelTool::Polygon) {
    if (!first || p.x < 0 || p.y < 0 || p.x >= viewSize.width || p.y >= viewSize.height) return;
    // A click on (or next to) the first corner closes the polygon.
    if (polygon_.size() >= 3 && std::abs(p.x - polygon_.front().x()) <= 1 && std::abs(p.y - polygon_.front().y()) <= 1) {
      closePolygon();
      return;
    }
    polygon_.push_back(pixel);
    imageView_->setPolygon(polygon_);
    for (QAction* a : polygonKeys_) a->setEnabled(true);
    statusBar()->showMessage(tr("Polygon: %n corner(s); click the first corner or press Enter to fill, Esc to cancel", "",
                                static_cast<int>(polygon_.size())),
                             6000);
    return;
  }
  if (tool == widgets::LabelTool::Fill) {
    if (!first) return;
    LabelEdit e = surfaceFill(labels_, points_, onTofGrid(pixel), labelPanel_->fillToleranceM(), value);
    e.frame = currentFrame();
    if (e.empty()) {
      statusBar()->showMessage(tr("Nothing to fill here (no depth, or already this class)"), 4000);
      return;
    }
    pushEdit(std::move(e));
    return;
  }
  if (first || !stroke_) {
    stroke_ = std::make_unique<LabelEdit>();
    stroke_->frame = currentFrame();
    strokePath_ = {p};
  }
  const std::vector<cv::Point> segment = {strokePath_.back(), p};
  strokePath_.push_back(p);
  const double metres = labelPanel_->brushRadiusMetres();
  LabelEdit part;
  if (colourCamera < 0) {
    part = metres > 0 ? paintSurfaceStroke(labels_, points_, segment, metres, value)
                      : paintStroke(labels_, segment, labelPanel_->brushRadius(), value);
  } else if (metres > 0) {
    // The ball brush around the points the colour pixels show.
    std::vector<cv::Point> onTof;
    for (const cv::Point& q : segment)
      if (const cv::Point t = onTofGrid(QPoint(q.x, q.y)); t.x >= 0) onTof.push_back(t);
    if (!onTof.empty()) part = paintSurfaceStroke(labels_, points_, onTof, metres, value);
  } else {
    // The brush drawn on the colour image, at the size it has on the ToF grid.
    const cv::Mat& owners = colourOwners(colourCamera);
    cv::Mat mask = cv::Mat::zeros(owners.size(), CV_8UC1);
    const int r = static_cast<int>(std::lround((labelPanel_->brushRadius() + 0.5) * viewPixelsPerToFPixel()));
    cv::line(mask, segment.front(), segment.back(), cv::Scalar(255), 2 * r + 1);
    cv::circle(mask, segment.back(), r, cv::Scalar(255), cv::FILLED);
    part = labelThroughOwners(labels_, owners, mask, value);
  }
  stroke_->pixels.insert(stroke_->pixels.end(), part.pixels.begin(), part.pixels.end());
  stroke_->before.insert(stroke_->before.end(), part.before.begin(), part.before.end());
  stroke_->after.insert(stroke_->after.end(), part.after.begin(), part.after.end());
  // Only where the brush changed labels; on a colour image all of it (its pixels are not the grid's).
  if (!part.empty()) refreshOverlay(colourCamera < 0 ? boundsOf(part.pixels, labels_.cols) : cv::Rect());
}

void MainWindow::closePolygon() {
  if (polygon_.isEmpty()) return;
  if (polygon_.size() < 3 || labels_.empty() || !labelsReadable_) {
    statusBar()->showMessage(tr("A polygon needs at least three corners"), 4000);
    return;
  }
  const std::uint16_t value = labelPanel_->currentClass();
  if (value == kUnlabelled) {
    statusBar()->showMessage(tr("Choose a class to paint first"), 4000);
    return;
  }
  std::vector<cv::Point> corners;
  for (const QPoint& c : polygon_) corners.emplace_back(c.x(), c.y());
  cancelPolygon();
  LabelEdit e;
  if (const int camera = paintedColourCamera(); camera >= 0) {
    const cv::Mat& owners = colourOwners(camera);
    cv::Mat shape(owners.size(), CV_16UC1, cv::Scalar(0));
    fillPolygon(shape, corners, 1);
    e = labelThroughOwners(labels_, owners, shape != 0, value);
  } else {
    e = fillPolygon(labels_, corners, value);
  }
  e.frame = currentFrame();
  if (e.empty()) {
    statusBar()->showMessage(tr("The polygon holds no pixel of another class"), 4000);
    return;
  }
  pushEdit(std::move(e));
}

void MainWindow::cancelPolygon() {
  polygon_.clear();
  imageView_->setPolygon(polygon_);
  for (QAction* a : polygonKeys_) a->setEnabled(false);
}

void MainWindow::onStrokeFinished() {
  if (!stroke_) return;
  LabelEdit e = std::move(*stroke_);
  stroke_.reset();
  if (!e.empty()) pushEdit(std::move(e));
}

void MainWindow::pushEdit(LabelEdit edit) {
  const QString what = labelPanel_->tool() == widgets::LabelTool::Eraser ? tr("Erase %n pixel(s)", "", static_cast<int>(edit.pixels.size()))
                                                                         : tr("Label %n pixel(s)", "", static_cast<int>(edit.pixels.size()));
  const cv::Rect changed = paintedColourCamera() < 0 ? boundsOf(edit.pixels, labels_.cols) : cv::Rect();
  undo_->push(new LabelCommand(this, recordingIndex_, std::move(edit), what));
  saveFrameLabels();
  refreshOverlay(changed);
  if (cloudShowsLabels()) refresh3D();
  if (labelPanel_->liveTraining()) liveTimer_->start();
}

cv::Mat MainWindow::labelsOf(int frame) {
  auto it = labelCache_.find(frame);
  if (it == labelCache_.end())
    it = labelCache_.emplace(frame, loadLabels(*project_, recordingId(), frame, recording_->rig().tof.width(),
                                              recording_->rig().tof.height())).first;
  return it->second;
}

void MainWindow::saveLabelsInBackground(int frame, const cv::Mat& labels) {
  // PNG encoding and fsync stay off the GUI thread; one writer thread keeps the order of edits.
  const Project project = *project_;
  const std::string id = recordingId();
  const cv::Mat copy = labels.clone();
  QPointer<MainWindow> self(this);
  labelWriter_->start([project, id, frame, copy, self] {
    try {
      saveLabels(project, id, frame, copy);
    } catch (const Error& e) {
      // The labels stay in memory (and on the undo stack); the next edit of the frame tries again.
      const QString message = fromStd(e.what());
      QMetaObject::invokeMethod(qApp, [self, message] {
        if (!self) return;
        self->statusBar()->showMessage(tr("Labels not saved: %1").arg(message), 15000);
        self->lastError_ = message;
      }, Qt::QueuedConnection);
    }
  });
}

void MainWindow::saveFrameLabels() {
  if (!project_ || labels_.empty()) return;
  saveLabelsInBackground(currentFrame(), labels_);
}

void MainWindow::applyLabelEdit(int recording, const LabelEdit& edit, bool undo) {
  // recording >= 0: the project's; < 0: removedRecordings[-1 - recording] (class edits reach them).
  if (!project_ || recording >= static_cast<int>(project_->recordings.size()) ||
      -1 - recording >= static_cast<int>(project_->removedRecordings.size()))
    return;
  const bool shown = recording_ && recording == recordingIndex_;
  if (shown && edit.frame == currentFrame() && !labels_.empty()) {
    applyEdit(labels_, edit, undo);
    saveFrameLabels();
    refreshOverlay(paintedColourCamera() < 0 ? boundsOf(edit.pixels, labels_.cols) : cv::Rect());
    if (cloudShowsLabels()) refresh3D();
  } else {
    try {
      if (shown) {  // another frame of this recording: its cached labels
        cv::Mat l = labelsOf(edit.frame);
        applyEdit(l, edit, undo);
        saveLabelsInBackground(edit.frame, l);
      } else {
        labelWriter_->waitForDone();
        const std::string id = recording < 0 ? project_->removedRecordings[static_cast<size_t>(-1 - recording)].id
                                             : project_->recordings[static_cast<size_t>(recording)].id;
        cv::Mat l = hasLabels(*project_, id, edit.frame) ? loadPaintedLabels(*project_, id, edit.frame) : cv::Mat();
        if (l.empty()) {  // never painted: as big as the recording's ToF grid
          const RecordingReader reader(project_->recordingPath(project_->recordings.at(static_cast<size_t>(recording))));
          l = cv::Mat::zeros(reader.rig().tof.height(), reader.rig().tof.width(), CV_16UC1);
        }
        applyEdit(l, edit, undo);
        saveLabels(*project_, id, edit.frame, l);
      }
      statusBar()->showMessage(tr("Changed the labels of frame %1").arg(edit.frame), 4000);
    } catch (const Error& e) {
      statusBar()->showMessage(tr("Undo failed: %1").arg(fromStd(e.what())), 15000);
    } catch (const std::out_of_range&) {
      statusBar()->showMessage(tr("Undo failed: the recording is no longer in the project"), 15000);
    }
  }
  if (labelPanel_->liveTraining()) liveTimer_->start();
}

void MainWindow::setClassTable(const ClassTable& classes) {
  if (!project_) return;
  project_->classes = classes;
  try {
    saveProject(*project_);
  } catch (const Error& e) {
    statusBar()->showMessage(tr("Classes not saved: %1").arg(fromStd(e.what())), 15000);
    lastError_ = fromStd(e.what());
  }
  labelPanel_->setClasses(classes);
  ++generation_;  // a training or prediction under way was made with the old classes
  // A model that predicts a class the project no longer has would show it under a wrong name.
  QString why;
  if (model_ && !modelFitsClasses(*model_, &why)) {
    labelPanel_->setStatus(why);
    model_.reset();
    clearPrediction();
  }
  refresh2D(false);
}

bool MainWindow::changeClasses(const ClassTable& table, const QString& what, std::uint16_t from, std::uint16_t into, bool remap) {
  std::vector<std::pair<int, LabelEdit>> edits;
  if (remap) {
    try {
      labelWriter_->waitForDone();
      // Every painted frame of every recording, and of those removed whose labels are kept (index
      // -1 - k for removedRecordings[k]): a merged or deleted class must not come back with them.
      // Read from the label files, so a recording that moved does not stop the edit.
      const int kept = static_cast<int>(project_->removedRecordings.size());
      for (int r = -kept; r < static_cast<int>(project_->recordings.size()); ++r) {
        const std::string id = r < 0 ? project_->removedRecordings[static_cast<size_t>(-1 - r)].id
                                     : project_->recordings[static_cast<size_t>(r)].id;
        const bool shown = recording_ && r == recordingIndex_;
        std::set<int> frames;
        for (int f : paintedFrames(*project_, id)) frames.insert(f);
        if (shown)
          for (const auto& [f, l] : labelCache_) frames.insert(f);
        for (int f : frames) {
          cv::Mat l = shown ? labelsOf(f) : loadPaintedLabels(*project_, id, f);
          LabelEdit e = remapLabels(l, {from}, into);
          if (e.empty()) continue;
          e.frame = f;
          if (shown)
            saveLabelsInBackground(f, l);
          else
            saveLabels(*project_, id, f, l);
          edits.emplace_back(r, std::move(e));
        }
      }
    } catch (const Error& e) {
      // Put back what was changed so far, then say what failed.
      for (auto it = edits.rbegin(); it != edits.rend(); ++it) applyLabelEdit(it->first, it->second, true);
      showError(tr("Classes"), fromStd(e.what()));
      return false;
    }
  }
  const ClassTable before = project_->classes;
  setClassTable(table);
  undo_->push(new ClassCommand(this, before, table, std::move(edits), what));
  refresh2D(false);
  return true;
}

bool MainWindow::editClasses(const QString& title, const QString& undoText, const std::function<void(ClassTable&)>& edit) {
  if (!project_) return false;
  ClassTable t = project_->classes;
  try {
    edit(t);  // on a copy: a refused edit changes nothing
  } catch (const Error& e) {
    showError(title, fromStd(e.what()));
    return false;
  }
  return changeClasses(t, undoText);
}

namespace {
Rgb rgbOf(const QColor& c) {
  return {static_cast<std::uint8_t>(c.red()), static_cast<std::uint8_t>(c.green()), static_cast<std::uint8_t>(c.blue())};
}
}  // namespace

bool MainWindow::addClass(const QString& name, const QColor& colour) {
  return editClasses(tr("Add class"), tr("Add class %1").arg(name), [&](ClassTable& t) { t.add(name.toStdString(), rgbOf(colour)); });
}

bool MainWindow::renameClass(std::uint16_t id, const QString& name) {
  return editClasses(tr("Rename class"), tr("Rename class to %1").arg(name), [&](ClassTable& t) { t.rename(id, name.toStdString()); });
}

bool MainWindow::recolourClass(std::uint16_t id, const QColor& colour) {
  return editClasses(tr("Class colour"), tr("Recolour class"), [&](ClassTable& t) { t.recolour(id, rgbOf(colour)); });
}

bool MainWindow::moveClass(std::uint16_t id, int index) {
  if (index < 0) return false;
  return editClasses(tr("Move class"), tr("Move class"), [&](ClassTable& t) { t.move(id, static_cast<size_t>(index)); });
}

bool MainWindow::mergeClass(std::uint16_t from, std::uint16_t into) {
  if (!project_) return false;
  ClassTable t = project_->classes;
  const ClassInfo* source = t.find(from);
  if (!source || from == into || (into != kUnlabelled && !t.find(into))) {
    showError(tr("Merge classes"), tr("Choose two different classes of the project."));
    return false;
  }
  const QString name = fromStd(source->name);
  t.remove(from);
  return changeClasses(t, into == kUnlabelled ? tr("Delete class %1").arg(name) : tr("Merge class %1").arg(name), from, into, true);
}

void MainWindow::loadHistory() {
  namespace fs = std::filesystem;
  history_.clear();
  historyIndex_ = -1;
  model_.reset();
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::path(project_->folder) / "models", ec))
    if (e.path().extension() == ".tofforest") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());  // names start with the time of training
  for (const auto& f : files)
    history_.push_back({f, nullptr, fromStd(fs::path(f).stem().string()), fs::path(f).stem().string().find("-live") != std::string::npos});
  showHistory();
}

void MainWindow::showHistory() {
  QStringList entries;
  for (const auto& h : history_) entries << h.label;
  labelPanel_->setHistory(entries, historyIndex_);
}

void MainWindow::addToHistory(std::shared_ptr<const forest::PixelModel> model, double ms, bool live) {
  if (!project_) return;
  namespace fs = std::filesystem;
  const QString stamp = QDateTime::currentDateTimeUtc().toString("yyyyMMdd-HHmmss-zzz");
  const std::string file =
      (fs::path(project_->folder) / "models" / (stamp.toStdString() + (live ? "-live" : "") + ".tofforest")).string();
  const QString label = tr("%1: %2 pixels, %3 classes, %4 ms%5")
                            .arg(QDateTime::currentDateTime().toString("HH:mm:ss"))
                            .arg(model->provenance.trainingPixels)
                            .arg(model->classCount())
                            .arg(ms, 0, 'f', 0)
                            .arg((std::isfinite(model->provenance.oobAccuracy)
                                      ? tr(", out-of-bag %1 %").arg(100 * model->provenance.oobAccuracy, 0, 'f', 1)
                                      : QString()) +
                                 (live ? tr(" (live)") : QString()));
  history_.push_back({file, model, label, live});
  historyIndex_ = static_cast<int>(history_.size()) - 1;
  // Live mode trains after every stroke: of its models only the newest ten stay on disk.
  std::vector<std::string> drop;
  int liveCount = 0;
  for (auto it = history_.rbegin(); it != history_.rend(); ++it)
    if (it->live && ++liveCount > 10) drop.push_back(it->file);
  if (!drop.empty()) {
    history_.erase(std::remove_if(history_.begin(), history_.end(),
                                  [&](const HistoryEntry& h) { return std::find(drop.begin(), drop.end(), h.file) != drop.end(); }),
                   history_.end());
    historyIndex_ = static_cast<int>(history_.size()) - 1;
  }
  showHistory();
  // Written by the label writer thread: off the GUI thread, in order, finished before closing.
  forest::PixelModel copy = *model;
  copy.provenance.software = "tofworkbench 0.1.0";
  QPointer<MainWindow> self(this);
  labelWriter_->start([copy, file, drop, self] {
    try {
      std::filesystem::create_directories(std::filesystem::path(file).parent_path());
      forest::writePixelModel(copy, file);
      for (const auto& f : drop) std::filesystem::remove(f);
    } catch (const std::exception& e) {
      const QString message = QString::fromStdString(e.what());
      QMetaObject::invokeMethod(qApp, [self, message] {
        if (self) self->statusBar()->showMessage(tr("Model not kept in the project: %1").arg(message), 15000);
      }, Qt::QueuedConnection);
    }
  });
}

bool MainWindow::restoreModel(int index) {
  if (index < 0 || index >= static_cast<int>(history_.size())) return false;
  HistoryEntry& h = history_[static_cast<size_t>(index)];
  try {
    if (!h.model) {
      labelWriter_->waitForDone();
      h.model = std::make_shared<forest::PixelModel>(forest::readPixelModel(h.file));
    }
  } catch (const Error& e) {
    showError(tr("Restore model"), fromStd(e.what()));
    showHistory();
    return false;
  }
  QString why;
  if (!modelFitsClasses(*h.model, &why)) {
    showError(tr("Restore model"), why);
    showHistory();
    return false;
  }
  model_ = h.model;
  historyIndex_ = index;
  showHistory();
  clearPrediction();
  labelPanel_->setStatus(tr("Restored %1").arg(h.label));
  predictShownFrame();
  rankTimer_->start();
  return true;
}

bool MainWindow::isTraining() const { return tasks_->isBusy() || pendingTrain_ || liveTimer_->isActive(); }

void MainWindow::rankFramesForLabelling() {
  if (!model_ || !recording_) return;
  if (tasks_->isBusy() || liveTimer_->isActive() || pendingTrain_) {
    rankTimer_->start();  // training first: both cores go to it
    return;
  }
  if (rankTasks_->isBusy()) {
    rankTasks_->cancel();  // ranking for an older forest
    rankTimer_->start();
    return;
  }
  auto model = model_;
  const std::string folder = recording_->folder();
  const int frames = recording_->frameCount(), generation = generation_;
  const RecordingReader* shown = recording_.get();
  auto ranked = std::make_shared<std::vector<forest::FrameUncertainty>>();
  labelPanel_->setLabelNext({}, frames, tr("Label next: ranking the frames..."));
  rankTasks_->run(
      tr("Ranking frames"),
      [model, folder, ranked](const JobControl& job) {
        const RecordingReader reader(folder);
        *ranked = forest::rankFramesForLabelling(*model, reader, {}, 200, 16, job);
      },
      [this, ranked, frames, generation, shown, model] {
        if (generation != generation_ || recording_.get() != shown || model != model_) return;  // stale
        labelPanel_->setLabelNext(*ranked, frames);
        Q_EMIT framesRanked();
      },
      [this](const QString& error) {
        if (error != widgets::TaskRunner::tr("Cancelled; nothing was changed.")) labelPanel_->setLabelNext({}, 0, tr("Label next: %1").arg(error));
      });
}

namespace {
/// Live mode's budget of labelled pixels on the classification grid (about 40,000 painted pixels
/// at the default subsampling of 2: more than the SR4000's frames get in a session of strokes).
constexpr long kLiveTrainingPixels = 10000;
}  // namespace

void MainWindow::train() {
  const bool live = std::exchange(liveRun_, false);
  rankTasks_->cancel();  // a newer forest is coming
  if (!project_ || !recording_) {
    labelPanel_->setStatus(tr("Open a project to train on its labels."));
    return;
  }
  if (tasks_->isBusy()) {
    // One job at a time: a newer request replaces a running training (Live mode) or waits.
    pendingTrain_ = true;
    liveRun_ = live;
    if (labelPanel_->liveTraining()) tasks_->cancel();
    return;
  }
  // Every labelled frame of the recording, labels copied now (the worker never sees labels_).
  std::vector<std::pair<int, cv::Mat>> labelled;
  std::set<std::uint16_t> present;
  try {
    for (int i = 0; i < recording_->frameCount(); ++i) {
      // Frames never painted are skipped without reading (or caching) anything.
      if (!labelCache_.count(i) && !hasLabels(*project_, recordingId(), i)) continue;
      const cv::Mat cached = labelsOf(i);  // read from the project once, then from memory
      if (cv::countNonZero(cached) == 0) continue;
      const cv::Mat l = cached.clone();    // the worker's own copy
      const auto* v = reinterpret_cast<const std::uint16_t*>(l.data);
      for (size_t k = 0; k < l.total(); ++k)
        if (v[k] && present.size() < 2) present.insert(v[k]);
      labelled.emplace_back(i, l);
    }
  } catch (const Error& e) {
    labelPanel_->setStatus(tr("Cannot read the labels: %1").arg(fromStd(e.what())));
    return;
  }
  if (present.size() < 2) {
    labelPanel_->setStatus(tr("Paint at least two classes to train (%1 so far).").arg(present.size()));
    Q_EMIT trainingFinished(false);
    return;
  }
  const features::FeatureSpec spec = labelPanel_->featureSpec();
  const forest::ForestSettings settings = labelPanel_->forestSettings();
  const PreprocessSettings pre = preprocessPanel_->settings();
  const std::string folder = recording_->folder();
  if (!training_ || training_->recording != folder || !training_->cache || !training_->cache->serves(spec) ||
      !(training_->preprocess == pre)) {
    training_ = std::make_shared<Training>();
    training_->spec = spec;
    training_->preprocess = pre;
    training_->recording = folder;
    training_->cache = std::make_unique<features::FeatureCache>(spec);
  }
  struct Result {
    std::shared_ptr<forest::PixelModel> model;
    forest::PixelPrediction prediction;
    double ms = 0;
    long labelledOnGrid = 0;  ///< Live mode: the grid's labelled pixels before its budget thinned them
  };
  auto result = std::make_shared<Result>();
  auto state = training_;
  const ClassTable classes = project_->classes;
  const int shown = currentFrame(), recordingIndex = recordingIndex_, generation = generation_;
  labelPanel_->setTraining(true);
  tasks_->run(
      tr("Training the forest"),
      [state, labelled, classes, spec, settings, pre, folder, shown, result, live](const JobControl& job) {
        const auto t0 = std::chrono::steady_clock::now();
        const RecordingReader reader(folder);
        // Say what takes the time: a new 640x480 frame's features take a second or more.
        std::vector<int> fresh;
        for (const auto& [frame, l] : labelled)
          if (std::find(state->frameOrder.begin(), state->frameOrder.end(), frame) == state->frameOrder.end()) fresh.push_back(frame);
        for (size_t k = 0; k < fresh.size(); ++k) {
          job.report(static_cast<long>(k), static_cast<long>(fresh.size()),
                     MainWindow::tr("Preparing the features of frame %1 (%2 of %3)...").arg(fresh[k]).arg(k + 1).arg(fresh.size()).toStdString());
          state->frames.push_back(features::prepareFrame(reader.readFrame(fresh[k]), reader.rig(), spec, pre, job));
          state->frameOrder.push_back(fresh[k]);
        }
        const JobControl forestJob{
            job.progress ? ProgressSink([&job](long d, long t, const std::string&) {
              job.report(d, t, MainWindow::tr("Training the forest...").toStdString());
            })
                         : ProgressSink(),
            job.cancel};
        std::vector<cv::Mat> aligned;
        for (int frame : state->frameOrder) {
          cv::Mat l = cv::Mat::zeros(reader.rig().tof.height(), reader.rig().tof.width(), CV_16UC1);
          for (const auto& [f, lab] : labelled)
            if (f == frame) l = lab;
          aligned.push_back(l);
        }
        if (live) {
          // Live mode retrains after every stroke: on large frames on a coarser grid beyond its
          // budget (forest/training_budget.h), so that a stroke costs about what it does at 176x144.
          forest::ThinnedLabels thin = forest::thinLabelsToBudget(aligned, spec.subsampling, kLiveTrainingPixels);
          aligned = std::move(thin.labels);
          if (thin.after < thin.before) result->labelledOnGrid = thin.before;
        }
        result->model = std::make_shared<forest::PixelModel>(
            forest::trainPixelModel(state->frames, aligned, classes, spec, pre, settings, forestJob, state->cache.get()));
        const auto at = std::find(state->frameOrder.begin(), state->frameOrder.end(), shown);
        try {  // a frame that cannot be prepared (no depth, no colour) must not cost the model
          // The shown frame's features where they are (not copied: at 640x480 they are tens of MB).
          features::FrameFeatures unlabelled;
          if (at == state->frameOrder.end()) unlabelled = features::prepareFrame(reader.readFrame(shown), reader.rig(), spec, pre, job);
          const features::FrameFeatures& shownFeatures =
              at != state->frameOrder.end() ? state->frames[static_cast<size_t>(at - state->frameOrder.begin())] : unlabelled;
          result->prediction = forest::predictFrame(*result->model, shownFeatures);
        } catch (const InvalidArgumentError&) {
          result->prediction = {};
        }
        result->ms = 1000 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      },
      [this, result, shown, recordingIndex, generation, live] {
        labelPanel_->setTraining(false);
        // Another project, recording or class table since the job started: the model no longer belongs here.
        QString why;
        if (generation != generation_ || !modelFitsClasses(*result->model, &why)) {
          labelPanel_->setStatus(tr("A training finished for data that has changed since; it was dropped. %1").arg(why));
          Q_EMIT trainingFinished(false);
          return;
        }
        model_ = result->model;
        prediction_ = result->prediction.label;
        posterior_ = result->prediction.posterior;
        entropy_ = result->prediction.entropy;
        predictionFrame_ = shown;
        predictionRecording_ = recordingIndex;
        QString trained = tr("Trained on %1 pixels of %2 frame(s) in %3 ms; %4 classes.")
                              .arg(model_->provenance.trainingPixels)
                              .arg(model_->provenance.trainingFrames)
                              .arg(result->ms, 0, 'f', 0)
                              .arg(model_->classCount());
        if (std::isfinite(model_->provenance.oobAccuracy))
          trained += tr(" Out-of-bag accuracy %1 % (class average %2 %; optimistic: neighbouring pixels are alike).")
                         .arg(100 * model_->provenance.oobAccuracy, 0, 'f', 1)
                         .arg(100 * model_->provenance.oobClassAverage, 0, 'f', 1);
        if (result->labelledOnGrid > 0)
          trained += tr(" Live mode: %1 of the %2 labelled grid pixels (a coarser grid beyond %3; Train uses them all).")
                         .arg(model_->provenance.trainingPixels)
                         .arg(result->labelledOnGrid)
                         .arg(kLiveTrainingPixels);
        labelPanel_->setStatus(trained);
        addToHistory(model_, result->ms, live);
        refreshOverlay({}, true);
        if (cloudShowsForest()) refresh3D();  // a 3D render costs a frame or two on software GL: only when it changes
        rankTimer_->start();  // "label next" for the new forest, once training is quiet
        Q_EMIT trainingFinished(true);
      },
      [this](const QString& error) {
        labelPanel_->setTraining(false);
        if (pendingTrain_) return;  // cancelled for a newer request, which starts when the runner is free
        labelPanel_->setStatus(tr("Training failed: %1").arg(error));
        Q_EMIT trainingFinished(false);
      });
}

bool MainWindow::exportModel(const QString& path) {
  if (!model_) {
    showError(tr("Export model"), tr("Train a forest first (Labels and Forest panel)."));
    return false;
  }
  try {
    const std::string file = path.toStdString();
    forest::PixelModel m = *model_;
    m.provenance.software = "tofworkbench 0.1.0";
    if (m.provenance.sources.empty() && recording_) m.provenance.sources.push_back(recording_->folder() + " (painted labels)");
    forest::writePixelModel(m, file);
    writeFileAtomic(file + ".md", forest::modelCardMarkdown(m, QFileInfo(path).fileName().toStdString()));
    statusBar()->showMessage(tr("Wrote %1 and its model card").arg(path), 8000);
    return true;
  } catch (const Error& e) {
    showError(tr("Export model"), fromStd(e.what()));
    return false;
  }
}

bool MainWindow::exportFrameCloud(const QString& path) {
  if (!frame_) return false;
  try {
    CloudFields fields;
    fields.points = points_;
    fields.colour = registeredColourNow();
    const cv::Mat predicted = prediction();
    if (!predicted.empty() && model_) {
      fields.labels = predicted;
      if (posterior_.size() == predicted.size()) {
        fields.posterior = posterior_;
        for (const auto& c : model_->classes.classes()) fields.classNames.push_back(c.name);
      }
    } else if (!labels_.empty() && cv::countNonZero(labels_) > 0) {
      fields.labels = labels_;
    } else {
      fields.labels = frame_->groundTruth;
    }
    const long n = writeCloud(path.toStdString(), fields);
    statusBar()->showMessage(tr("Wrote %1 (%2 points)").arg(path).arg(n), 8000);
    return true;
  } catch (const Error& e) {
    showError(tr("Export frame cloud"), fromStd(e.what()));
    return false;
  }
}

bool MainWindow::exportWhileBusy() {
  if (!tasks_->isBusy()) return false;
  statusBar()->showMessage(tr("Busy: export again when the running job has finished"), 8000);
  Q_EMIT exportFinished(false, tr("busy"));
  return true;
}

void MainWindow::exportPredictions(const QString& folder) {
  if (!model_ || !recording_) {
    showError(tr("Export predictions"), tr("Train a forest first (Labels and Forest panel)."));
    Q_EMIT exportFinished(false, lastError_);
    return;
  }
  if (exportWhileBusy()) return;
  auto model = model_;
  const std::string recording = recording_->folder(), out = folder.toStdString();
  auto frames = std::make_shared<int>(0);
  tasks_->run(
      tr("Exporting predictions"),
      [model, recording, out, frames](const JobControl& job) {
        const RecordingReader reader(recording);
        forest::BatchPredictOptions options;
        options.modelName = "workbench model of " + model->provenance.createdUtc;
        *frames = forest::predictRecording(*model, reader, out, options, job).frames;
      },
      [this, folder, frames] {
        const QString message = tr("Wrote the predictions of %n frame(s) to %1", nullptr, *frames).arg(folder);
        statusBar()->showMessage(message, 10000);
        Q_EMIT exportFinished(true, message);
      },
      [this](const QString& error) {
        showError(tr("Export predictions"), error);
        Q_EMIT exportFinished(false, error);
      });
}

void MainWindow::exportLabels(const QString& folder) {
  if (!project_ || !recording_) {
    showError(tr("Export labels"), tr("Open a project: labels are painted into projects."));
    Q_EMIT exportFinished(false, lastError_);
    return;
  }
  if (exportWhileBusy()) return;
  labelWriter_->waitForDone();  // every stroke on disk first
  const Project project = *project_;
  const std::string id = recordingId(), out = folder.toStdString();
  const int n = recording_->frameCount(), w = recording_->rig().tof.width(), h = recording_->rig().tof.height();
  auto written = std::make_shared<int>(0);
  tasks_->run(
      tr("Exporting labels"),
      [project, id, out, n, w, h, written](const JobControl& job) { *written = exportLabelImages(project, id, n, w, h, out, false, job); },
      [this, folder, written] {
        const QString message = tr("Wrote the labels of %n frame(s) to %1", nullptr, *written).arg(folder);
        statusBar()->showMessage(message, 10000);
        Q_EMIT exportFinished(true, message);
      },
      [this](const QString& error) {
        showError(tr("Export labels"), error);
        Q_EMIT exportFinished(false, error);
      });
}

void MainWindow::predictShownFrame() {
  if (!model_ || !recording_ || tasks_->isBusy()) return;
  auto model = model_;
  auto out = std::make_shared<forest::PixelPrediction>();
  const std::string folder = recording_->folder();
  const int frame = currentFrame(), recordingIndex = recordingIndex_, generation = generation_;
  tasks_->run(
      tr("Predicting"),
      [model, out, folder, frame](const JobControl& job) {
        const RecordingReader reader(folder);
        *out = forest::predictFrame(*model, features::prepareFrame(reader.readFrame(frame), reader.rig(), forest::predictionSpec(*model), model->preprocess, job));
      },
      [this, out, frame, recordingIndex, generation, model] {
        if (model != model_ || generation != generation_) {  // another model was chosen meanwhile
          if (model_ && labelDock_->isVisible()) QTimer::singleShot(0, this, &MainWindow::predictShownFrame);
          return;
        }
        prediction_ = out->label;
        posterior_ = out->posterior;
        entropy_ = out->entropy;
        predictionFrame_ = frame;
        predictionRecording_ = recordingIndex;
        refreshOverlay({}, true);
        if (cloudShowsForest()) refresh3D();
      },
      [this](const QString& error) { statusBar()->showMessage(tr("Prediction failed: %1").arg(error), 8000); });
}

int MainWindow::memoryLimitMiB() const { return static_cast<int>(memoryLimitBytes_ >> 20); }

void MainWindow::setMemoryLimitMiB(int mib) {
  mib = std::clamp(mib, 256, 1 << 20);
  memoryLimitBytes_ = static_cast<std::size_t>(mib) << 20;
  QSettings("ToFWorkbench", "tofworkbench").setValue("frames/memoryLimitMiB", mib);
  if (frameCache_) {
    // What the process holds besides the cached frames is the baseline.
    const std::size_t cached = frameCache_->stats().residentBytes, now = residentBytes();
    frameCache_->setLimitBytes(frameCacheBudget(memoryLimitBytes_, now > cached ? now - cached : 0));
  }
  statusBar()->showMessage(tr("Frames kept in memory: up to %1 MiB in all").arg(mib), 5000);
}

void MainWindow::showFrame(int index) {
  if (!recording_ || !frameCache_) return;
  onStrokeFinished();  // PageDown during a drag: the stroke so far stays with its own frame
  cancelPolygon();     // its corners belong to the frame they were clicked on
  std::shared_ptr<const Frame> next;
  const bool scrubbing = browser_->isScrubbing() || timeline_->isScrubbing();
  try {
    // While scrubbing, never wait for the disk: show what is loaded, the rest when it arrives.
    next = scrubbing ? frameCache_->tryGet(index) : frameCache_->get(index);
  } catch (const Error& e) {
    // The views keep the last good frame; the message names the broken file.
    pendingFrame_ = -1;
    showError(tr("Cannot read frame"), fromStd(e.what()));
    return;
  }
  if (!next) {
    pendingFrame_ = index;
    frameLabel_->setText(tr("Frame %1 / %2   loading...").arg(index).arg(recording_->frameCount()));
    timeline_->setCurrentFrame(index);
    return;
  }
  pendingFrame_ = -1;
  frame_ = std::move(next);
  shownFrame_ = index;
  timeline_->setCurrentFrame(index);
  points_ = backProject(frame_->depth, recording_->rig().tof);
  colourOwners_.assign(recording_->rig().colour.size(), cv::Mat());
  depthEdges_.assign(recording_->rig().colour.size(), cv::Mat());
  registerShownColour();
  frameLabel_->setText(tr("Frame %1 / %2   valid depth %3 %")
                           .arg(index)
                           .arg(recording_->frameCount())
                           .arg(100.0 * countValidDepth(frame_->depth) / static_cast<double>(frame_->depth.total()), 0, 'f', 1));
  recomputePreprocessing();
  labels_.release();
  labelsReadable_ = false;
  if (project_) {
    try {
      labels_ = labelsOf(index);
      labelsReadable_ = true;
    } catch (const Error& e) {
      statusBar()->showMessage(tr("Labels of this frame cannot be read (%1); painting is off so nothing overwrites them")
                                   .arg(fromStd(e.what())), 15000);
    }
  }
  updatePaintMode();
  refresh2D(autoWindow_->isChecked());
  refresh3D();
  if (model_ && labelDock_->isVisible() && !(predictionRecording_ == recordingIndex_ && predictionFrame_ == index))
    predictShownFrame();
  Q_EMIT frameShown(index);
}

namespace {
/// Up to this many ToF pixels (an SR4000's 176x144 twice over) the colour is registered on the
/// GUI thread as the frame is shown: about 15 ms for two 640x480 cameras (tofcli bench
/// registration). Bigger frames (640x480 onto two 1280x960 cameras: ~95 ms) go to the background.
constexpr std::size_t kSynchronousRegistrationPixels = 2 * 176 * 144;
}  // namespace

void MainWindow::registerShownColour() {
  ++registrationGeneration_;
  registeredColour_.release();
  registrationPending_ = false;
  if (!frame_ || frame_->colour.empty() || frame_->colour.size() != recording_->rig().colour.size()) return;
  if (points_.total() <= kSynchronousRegistrationPixels) {
    // Colour from the left camera, hidden pixels filled from the right one (the second seed).
    registeredColour_ = registerColour(points_, recording_->rig(), frame_->colour).colour;
    Q_EMIT colourRegistered(shownFrame_);
    return;
  }
  registrationPending_ = true;
  startColourRegistration();
}

void MainWindow::startColourRegistration() {
  if (registrationTasks_->isBusy()) return;  // an older frame's; when it ends, the shown one starts
  auto frame = frame_;
  const cv::Mat points = points_;  // shares the pixels; points_ is replaced, never written, per frame
  const Rig rig = recording_->rig();
  const int generation = registrationGeneration_, index = shownFrame_;
  // The colour image shown (if one is) gets its map to the ToF pixels made here too: the
  // hover readout and painting on it need it, and at this size it takes tens of milliseconds.
  const int shownCamera = paintedColourCamera();
  auto out = std::make_shared<cv::Mat>(), owners = std::make_shared<cv::Mat>();
  registrationTasks_->run(
      tr("Registering colour"),
      [frame, points, rig, out, owners, shownCamera](const JobControl&) {
        *out = registerColour(points, rig, frame->colour).colour;
        if (shownCamera >= 0) *owners = tofPixelsOnColour(points, rig.tof, rig.colour[static_cast<size_t>(shownCamera)]);
      },
      [this, out, owners, shownCamera, generation, index] {
        if (generation != registrationGeneration_) {  // the user moved on meanwhile
          if (registrationPending_) startColourRegistration();
          return;
        }
        if (shownCamera >= 0 && static_cast<size_t>(shownCamera) < colourOwners_.size() &&
            colourOwners_[static_cast<size_t>(shownCamera)].empty())
          colourOwners_[static_cast<size_t>(shownCamera)] = *owners;
        colourArrived(*out, index);
      },
      [this, generation](const QString& error) {
        if (generation == registrationGeneration_) {
          registrationPending_ = false;
          refresh3D();  // with depth colours
          statusBar()->showMessage(tr("The colour of this frame cannot be registered: %1").arg(error), 8000);
        } else if (registrationPending_) {
          startColourRegistration();
        }
      });
}

void MainWindow::colourArrived(const cv::Mat& colour, int index) {
  registeredColour_ = colour;
  registrationPending_ = false;
  if (static_cast<Stream>(streamBox_->currentData().toInt()) == Stream::RegisteredColour) refresh2D(false);
  refresh3D();
  Q_EMIT colourRegistered(index);
}

const cv::Mat& MainWindow::registeredColourNow() {
  if (registrationPending_) {
    ++registrationGeneration_;  // the background one, if any, is not needed
    colourArrived(registerColour(points_, recording_->rig(), frame_->colour).colour, shownFrame_);
  }
  return registeredColour_;
}

void MainWindow::updateStreamChoices() {
  if (!recording_) return;
  const RecordingInfo& info = recording_->info();
  const size_t cameras = recording_->rig().colour.size();
  auto* items = qobject_cast<QStandardItemModel*>(streamBox_->model());
  for (int i = 0; i < streamBox_->count(); ++i) {
    QString missing;
    switch (static_cast<Stream>(streamBox_->itemData(i).toInt())) {
      case Stream::Amplitude:
        if (!info.hasAmplitude) missing = tr("This recording has no amplitude (IR) images");
        break;
      case Stream::Confidence:
        if (!info.hasConfidence) missing = tr("This recording has no confidence images");
        break;
      case Stream::ColourLeft:
      case Stream::RegisteredColour:
        if (cameras < 1) missing = tr("This recording has no colour camera");
        break;
      case Stream::ColourRight:
        if (cameras < 2) missing = tr("This recording has no second colour camera");
        break;
      case Stream::GroundTruth:
        if (!info.hasGroundTruth) missing = tr("This recording has no ground-truth labels");
        break;
      default:
        break;
    }
    if (items) items->item(i)->setEnabled(missing.isEmpty());
    streamBox_->setItemData(i, missing.isEmpty() ? QVariant() : QVariant(missing), Qt::ToolTipRole);
    if (static_cast<size_t>(i) < streamActions_.size()) {
      streamActions_[static_cast<size_t>(i)]->setEnabled(missing.isEmpty());
      streamActions_[static_cast<size_t>(i)]->setToolTip(missing);
    }
    if (!missing.isEmpty() && streamBox_->currentIndex() == i) setStream(Stream::Depth);
  }
}

void MainWindow::setStream(Stream s) { streamBox_->setCurrentIndex(streamBox_->findData(static_cast<int>(s))); }

void MainWindow::setCloudColouring(CloudColouring c) {
  colouringBox_->setCurrentIndex(colouringBox_->findData(static_cast<int>(c)));
}

void MainWindow::refresh2D(bool recomputeWindow) {
  baseFrame_ = nullptr;  // until a picture is made below
  if (!frame_) return;
  const auto stream = static_cast<Stream>(streamBox_->currentData().toInt());
  const bool windowed = stream == Stream::Depth || stream == Stream::Amplitude || stream == Stream::Confidence ||
                        stream == Stream::PreprocessedDepth;
  // Only the controls that apply to this stream take toolbar space.
  windowGroup_->setVisible(windowed);
  edgesBox_->setVisible(stream == Stream::ColourLeft || stream == Stream::ColourRight);
  blendSlider_->setVisible(stream == Stream::RegisteredColour);
  const cv::Mat* source = stream == Stream::Depth               ? &frame_->depth
                          : stream == Stream::PreprocessedDepth ? &preprocessedDepth_
                          : stream == Stream::Amplitude         ? &frame_->amplitude
                                                                : &frame_->confidence;
  DisplayWindow win{lowBox_->value(), highBox_->value()};
  if (windowed && recomputeWindow && !source->empty()) {
    win = percentileWindow(*source, 1, 99);
    lowBox_->blockSignals(true);
    highBox_->blockSignals(true);
    const bool metres = stream == Stream::Depth || stream == Stream::PreprocessedDepth;
    lowBox_->setDecimals(metres ? 3 : 0);
    highBox_->setDecimals(metres ? 3 : 0);
    lowBox_->setValue(win.low);
    highBox_->setValue(win.high);
    lowBox_->blockSignals(false);
    highBox_->blockSignals(false);
  }
  cv::Mat picture;
  switch (stream) {
    case Stream::Depth: picture = renderDepth(frame_->depth, win); break;
    case Stream::Amplitude:
      if (!frame_->amplitude.empty()) picture = renderGrey(frame_->amplitude, win);
      break;
    case Stream::Confidence:
      if (!frame_->confidence.empty()) picture = renderGrey(frame_->confidence, win);
      break;
    case Stream::ColourLeft:
    case Stream::ColourRight: {
      const size_t c = stream == Stream::ColourLeft ? 0 : 1;
      if (c >= frame_->colour.size()) break;
      picture = frame_->colour[c];
      if (edgesBox_->isChecked() && c < recording_->rig().colour.size()) {
        picture = picture.clone();
        if (depthEdges_.size() <= c) depthEdges_.resize(c + 1);
        if (depthEdges_[c].empty()) depthEdges_[c] = depthEdgesOnColour(points_, recording_->rig().tof, recording_->rig().colour[c]);
        picture.setTo(cv::Scalar(255, 0, 255), depthEdges_[c]);
      }
      break;
    }
    case Stream::RegisteredColour:
      if (registrationPending_) return;  // the view keeps its picture until the colour arrives
      if (registeredColour_.empty()) break;
      picture = registeredColour_;
      if (blendSlider_->value() < 100) {
        const double a = blendSlider_->value() / 100.0;
        cv::Mat blended;  // a new image: `picture` shares registeredColour_'s pixels
        cv::addWeighted(registeredColour_, a, renderDepth(frame_->depth, percentileWindow(frame_->depth)), 1 - a, 0, blended);
        picture = blended;
      }
      break;
    case Stream::GroundTruth:
      if (!frame_->groundTruth.empty()) picture = renderLabels(frame_->groundTruth, recording_->info().classes);
      break;
    case Stream::Uncertainty:
      // Entropy of the posterior: 0 bits (sure) blue to log2(classes) bits (no idea) red.
      if (!prediction().empty() && model_ && !entropy_.empty())
        picture = renderDepth(entropy_, {0.0, std::log2(std::max(2, model_->classCount()))}, cv::Vec3b(40, 40, 40));
      break;
    case Stream::ClassProbability:
    case Stream::Margin: {
      if (prediction().empty() || !model_ || posterior_.empty() || posterior_.channels() != model_->classCount()) break;
      const int C = model_->classCount();
      int chosen = -1;
      for (int k = 0; k < C; ++k)
        if (model_->classes.classes()[static_cast<size_t>(k)].id == labelPanel_->currentClass()) chosen = k;
      if (stream == Stream::ClassProbability && chosen < 0) {
        statusBar()->showMessage(tr("The forest does not know the class chosen in the Labels panel"), 4000);
        break;
      }
      cv::Mat value(posterior_.size(), CV_32FC1, cv::Scalar(NAN));
      for (int y = 0; y < value.rows; ++y)
        for (int x = 0; x < value.cols; ++x) {
          if (prediction_.at<std::uint16_t>(y, x) == 0) continue;  // not classified (no depth)
          const float* p = posterior_.ptr<float>(y) + static_cast<size_t>(C) * x;
          if (stream == Stream::ClassProbability) {
            value.at<float>(y, x) = p[chosen];
          } else {
            float a = 0, b = 0;
            for (int k = 0; k < C; ++k)
              if (p[k] > a) b = a, a = p[k];
              else if (p[k] > b) b = p[k];
            value.at<float>(y, x) = a - b;
          }
        }
      picture = renderDepth(value, {0.0, 1.0}, cv::Vec3b(40, 40, 40));
      break;
    }
    case Stream::PreprocessedDepth:
      if (preprocessedDepth_.empty()) break;
      // Kept pixels in the depth colours, removed ones in the colour of the step that removed them.
      picture = renderDepth(preprocessedDepth_, win);
      for (int y = 0; y < picture.rows; ++y)
        for (int x = 0; x < picture.cols; ++x) {
          const auto why = static_cast<Removed>(removed_.at<unsigned char>(y, x));
          if (why != Removed::Kept) picture.at<cv::Vec3b>(y, x) = widgets::removedColour(why);
        }
      break;
  }
  if (picture.empty()) statusBar()->showMessage(tr("This recording has no such stream"), 4000);
  // Kept for the overlay's redraws: a stroke or a new prediction changes only the overlay.
  basePicture_ = picture;
  baseStream_ = static_cast<int>(stream);
  baseFrame_ = frame_.get();
  showOverlaid({});
}

bool MainWindow::overlayShown() {
  const auto stream = static_cast<Stream>(baseStream_);
  const int colourCamera = paintedColourCamera();
  return labelDock_->isVisible() && (onToFGrid(stream) || colourCamera >= 0) && !basePicture_.empty() &&
         basePicture_.type() == CV_8UC3 && !labels_.empty() &&
         basePicture_.size() == (colourCamera >= 0 ? colourOwners(colourCamera).size() : labels_.size());
}

void MainWindow::refreshOverlay(const cv::Rect& changed, bool forestChanged) {
  const auto stream = static_cast<Stream>(streamBox_->currentData().toInt());
  const bool forestMap = isForestMap(stream);
  // The picture under the overlay is the forest's own map, or is not the one kept: all of it again.
  if (!frame_ || baseFrame_ != frame_.get() || baseStream_ != static_cast<int>(stream) || basePicture_.empty() ||
      (forestChanged && forestMap)) {
    refresh2D(false);
    return;
  }
  showOverlaid(changed);
}

void MainWindow::showOverlaid(const cv::Rect& changed) {
  const cv::Mat& picture = basePicture_;
  if (!overlayShown()) {
    shownImage_ = widgets::toQImage(picture);
    composed_.release();
    imageView_->setImage(shownImage_);
    return;
  }
  // Labels and the forest's prediction over any picture on the ToF grid.
  const auto stream = static_cast<Stream>(baseStream_);
  const int colourCamera = paintedColourCamera();
  const ClassTable& classes = project_ ? project_->classes : recording_->info().classes;
  const double a = labelPanel_->labelOpacity();
  const bool forestMap = isForestMap(stream);
  cv::Mat pred = forestMap || !labelPanel_->showPrediction() ? cv::Mat() : prediction();  // a forest map is the forest's view itself
  if (pred.size() != labels_.size()) pred.release();
  // Painted labels where there are any, the prediction (at half the opacity) elsewhere; on a
  // colour image, those of the ToF pixel each colour pixel shows. Each id's colour and opacities
  // are looked up once (a 640x480 frame is redrawn on every move of the brush); ids outside the
  // table are black, as renderLabels draws them.
  const std::set<std::uint16_t>& hidden = labelPanel_->hiddenClasses();
  OverlayLooks looks([&](std::uint16_t id) {
    OverlayClassLook l;
    if (const ClassInfo* c = id ? classes.find(id) : nullptr) l.colour = cv::Vec3b(c->colour.b, c->colour.g, c->colour.r);
    if (!hidden.count(id)) {
      const double o = labelPanel_->classOpacity(id);
      l.painted = a * o, l.predicted = id ? 0.5 * a * o : 0.0;
    }
    return l;
  });
  const cv::Mat owners = colourCamera >= 0 ? colourOwners(colourCamera) : cv::Mat();
  const cv::Rect whole(0, 0, picture.cols, picture.rows);
  // Only the region a stroke touched, where the picture shown is this one with its overlay.
  const cv::Rect region = changed & whole;
  const bool partial = !changed.empty() && composed_.size() == picture.size() && shownImage_.width() == picture.cols &&
                       shownImage_.height() == picture.rows && shownImage_.format() == QImage::Format_RGB888;
  if (partial && region.empty()) return;
  if (!partial) {
    picture.copyTo(composed_);
    composeLabelOverlay(composed_, labels_, pred, owners, looks, whole);
    shownImage_ = widgets::toQImage(composed_);
    imageView_->setImage(shownImage_);
    return;
  }
  picture(region).copyTo(composed_(region));
  composeLabelOverlay(composed_, labels_, pred, owners, looks, region);
  // Into the shown image's own pixels (RGB), as toQImage converts the whole picture.
  cv::Mat shown(shownImage_.height(), shownImage_.width(), CV_8UC3, shownImage_.bits(), static_cast<size_t>(shownImage_.bytesPerLine()));
  cv::cvtColor(composed_(region), shown(region), cv::COLOR_BGR2RGB);
  imageView_->setImage(shownImage_, QRect(region.x, region.y, region.width, region.height));
}

void MainWindow::refresh3D() {
  if (!frame_) return;
  const auto mode = static_cast<CloudColouring>(colouringBox_->currentData().toInt());
  cv::Mat colours;
  switch (mode) {
    case CloudColouring::RegisteredColour:
      if (registrationPending_) return;  // the view keeps its cloud until the colour arrives
      colours = registeredColour_.empty() ? renderDepth(frame_->depth, percentileWindow(frame_->depth)) : registeredColour_;
      break;
    case CloudColouring::Depth: colours = renderDepth(frame_->depth, percentileWindow(frame_->depth)); break;
    case CloudColouring::Amplitude:
      if (!frame_->amplitude.empty()) colours = renderGrey(frame_->amplitude, percentileWindow(frame_->amplitude));
      break;
    case CloudColouring::GroundTruth:
      colours = frame_->groundTruth.empty() ? cv::Mat() : renderLabels(frame_->groundTruth, recording_->info().classes);
      break;
    case CloudColouring::Prediction:
    case CloudColouring::Uncertainty: {
      const cv::Mat pred = prediction();
      if (pred.empty() || pred.size() != frame_->depth.size() || !model_) {
        colours = cv::Mat(frame_->depth.size(), CV_8UC3, cv::Scalar(128, 128, 128));  // no forest for this frame yet
        break;
      }
      colours = mode == CloudColouring::Prediction
                    ? renderLabels(pred, project_ ? project_->classes : recording_->info().classes)
                    : renderDepth(entropy_, {0.0, std::log2(std::max(2, model_->classCount()))}, cv::Vec3b(128, 128, 128));
      if (mode == CloudColouring::Prediction)  // classes unticked in the Labels panel stay grey here too
        for (std::uint16_t id : labelPanel_->hiddenClasses()) colours.setTo(cv::Scalar(128, 128, 128), pred == id);
      break;
    }
  }
  // While painting in 3D, the painted labels over whatever the points are coloured by, as in 2D.
  if (cloudShowsLabels() && !labels_.empty() && colours.size() == labels_.size() && colours.type() == CV_8UC3 &&
      mode != CloudColouring::GroundTruth && mode != CloudColouring::Prediction) {
    const cv::Mat painted = renderLabels(labels_, project_ ? project_->classes : recording_->info().classes);
    colours = colours.clone();
    const double a = labelPanel_->labelOpacity();
    for (int y = 0; y < colours.rows; ++y)
      for (int x = 0; x < colours.cols; ++x) {
        const std::uint16_t id = labels_.at<std::uint16_t>(y, x);
        if (!id || labelPanel_->hiddenClasses().count(id)) continue;
        const double w = a * labelPanel_->classOpacity(id);
        cv::Vec3b& c = colours.at<cv::Vec3b>(y, x);
        const cv::Vec3b l = painted.at<cv::Vec3b>(y, x);
        for (int k = 0; k < 3; ++k) c[k] = static_cast<unsigned char>(std::lround((1 - w) * c[k] + w * l[k]));
      }
  }
  const bool preprocessed = preprocessPanel_->showIn3D() && !preprocessedPoints_.empty();
  cloudView_->setCloud(preprocessed ? preprocessedPoints_ : points_, colours);
}

void MainWindow::onHover(QPoint pixel) {
  const auto stream = static_cast<Stream>(streamBox_->currentData().toInt());
  if (!frame_ || pixel.x() < 0) {
    hoverLabel_->clear();
    imageView_->setMarker(QPoint(-1, -1));
    cloudView_->setMarker(cv::Vec3f(NAN, NAN, NAN));
    return;
  }
  imageView_->setMarker(pixel);
  if (const double metres = labelPanel_->brushRadiusMetres(); metres > 0 && imageView_->paintMode() &&
                                                               labelPanel_->tool() != widgets::LabelTool::Fill &&
                                                               labelPanel_->tool() != widgets::LabelTool::Polygon) {
    const int onTof = surfaceBrushPixels(points_, tofPixelUnder(pixel), metres);
    imageView_->setBrushRadius(std::max(0, static_cast<int>(std::lround(onTof * viewPixelsPerToFPixel()))));
  }
  if (polygon_.isEmpty()) statusBar()->clearMessage();  // a passing message would hide the readout
  if (!onToFGrid(stream)) {
    const cv::Mat& img = frame_->colour[stream == Stream::ColourLeft ? 0 : 1];
    const cv::Vec3b c = img.at<cv::Vec3b>(pixel.y(), pixel.x());
    QString text = tr("colour pixel (%1, %2)  RGB %3 %4 %5").arg(pixel.x()).arg(pixel.y()).arg(c[2]).arg(c[1]).arg(c[0]);
    // With the rig's calibration: the ToF pixel shown there, its point and its label.
    cv::Vec3f marker(NAN, NAN, NAN);
    if (const cv::Point t = paintedColourCamera() >= 0 ? tofPixelUnder(pixel) : cv::Point(-1, -1); t.x >= 0) {
      marker = points_.at<cv::Vec3f>(t.y, t.x);
      text += tr("  shows ToF pixel (%1, %2) at %3 m").arg(t.x).arg(t.y).arg(marker[2], 0, 'f', 3);
      if (!labels_.empty() && labels_.size() == points_.size())
        if (const ClassInfo* l = (project_ ? project_->classes : recording_->info().classes).find(labels_.at<std::uint16_t>(t.y, t.x)))
          text += tr("  labelled %1").arg(fromStd(l->name));
    }
    hoverLabel_->setText(text);
    if (!stroke_) cloudView_->setMarker(marker);
    return;
  }
  const float d = frame_->depth.at<float>(pixel.y(), pixel.x());
  const cv::Vec3f p = points_.at<cv::Vec3f>(pixel.y(), pixel.x());
  QString text = frame_->amplitude.empty()  // RGB-D recordings have none
                     ? tr("pixel (%1, %2)").arg(pixel.x()).arg(pixel.y())
                     : tr("pixel (%1, %2)  amplitude %3").arg(pixel.x()).arg(pixel.y()).arg(frame_->amplitude.at<std::uint16_t>(pixel.y(), pixel.x()));
  if (std::isfinite(d))
    text += tr("  depth %1 m  point (%2, %3, %4) m").arg(d, 0, 'f', 3).arg(p[0], 0, 'f', 3).arg(p[1], 0, 'f', 3).arg(p[2], 0, 'f', 3);
  else
    text += tr("  depth invalid");
  if (!prediction().empty() && model_ && !posterior_.empty() && posterior_.channels() == model_->classCount() &&
      pixel.x() < posterior_.cols && pixel.y() < posterior_.rows) {
    // The forest's posterior at the pixel, most likely classes first.
    const float* post = posterior_.ptr<float>(pixel.y()) + static_cast<size_t>(model_->classCount()) * pixel.x();
    std::vector<int> order(static_cast<size_t>(model_->classCount()));
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int i, int j) { return post[i] > post[j]; });
    QString best;
    for (size_t k = 0; k < std::min<size_t>(3, order.size()) && post[order[k]] > 0; ++k)
      best += QString("%1%2 %3").arg(k ? ", " : "").arg(fromStd(model_->classes.classes()[static_cast<size_t>(order[k])].name)).arg(post[order[k]], 0, 'f', 2);
    if (!best.isEmpty()) text += tr("  forest: %1 (entropy %2 bits)").arg(best).arg(entropy_.at<float>(pixel.y(), pixel.x()), 0, 'f', 2);
    labelPanel_->setHoverPosterior(std::vector<float>(post, post + model_->classCount()), model_->classes.classes());
  } else {
    labelPanel_->setHoverPosterior({}, {});
  }
  if (stream == Stream::PreprocessedDepth && !removed_.empty()) {
    switch (static_cast<Removed>(removed_.at<unsigned char>(pixel.y(), pixel.x()))) {
      case Removed::LowAmplitude: text += tr("  removed: low amplitude"); break;
      case Removed::JumpEdge: text += tr("  removed: jump edge"); break;
      default: break;
    }
  }
  if (!frame_->groundTruth.empty()) {
    if (const ClassInfo* c = recording_->info().classes.find(frame_->groundTruth.at<std::uint16_t>(pixel.y(), pixel.x())))
      text += tr("  class %1").arg(fromStd(c->name));
  }
  hoverLabel_->setText(text);
  // Each marker move re-renders the 3D view (milliseconds on software OpenGL); while a stroke
  // is painted the 2D view has the user's eye, and the marker catches up at the next hover.
  if (!stroke_) cloudView_->setMarker(p);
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

}  // namespace tof::workbench
