#include "app/workbench/main_window.h"

#include <QAbstractButton>
#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDockWidget>
#include <QIcon>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QScrollArea>
#include <QSplitter>
#include <QStatusBar>
#include <QToolBar>
#include <QUndoStack>

#include "app/workbench/controllers/evaluation_tabs.h"
#include "app/workbench/controllers/frame_display.h"
#include "app/workbench/controllers/labelling_controller.h"
#include "app/workbench/controllers/object_learning.h"
#include "app/workbench/controllers/objects_controller.h"
#include "app/workbench/controllers/project_controller.h"
#include "app/workbench/controllers/training_controller.h"
#include "app/workbench/main_window_reactions.h"
#include "app/workbench/reactions/export_reactions.h"
#include "app/workbench/reactions/file_reactions.h"
#include "app/workbench/reactions/objects_reactions.h"
#include "core/forest/pixel_forest.h"
#include "core/imaging/colour_map.h"
#include "core/io/recording.h"
#include "core/project/project.h"
#include "core/task/thread_priority.h"
#include "widgets/browser/frame_browser.h"
#include "widgets/browser/timeline_strip.h"
#include "widgets/calibration/calibration_panel.h"
#include "widgets/common/scrolling.h"
#include "widgets/common/task_progress.h"
#include "widgets/common/task_scheduler.h"
#include "widgets/common/wheel_guard.h"
#include "widgets/labelling/label_panel.h"
#include "widgets/objects/objects_panel.h"
#include "widgets/preprocess/preprocess_panel.h"
#include "widgets/views/frame_image_view.h"
#include "widgets/views/point_cloud_view.h"

namespace tof::workbench {
namespace {
QString fromStd(const std::string& s) { return QString::fromStdString(s); }
using Lane = widgets::TaskScheduler::Lane;
}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent), reactions_(std::make_unique<Reactions>()) {
  runParallelWorkersInTheBackground();  // training and prediction give way to the GUI thread
  tasks_ = new widgets::TaskScheduler(this);
  undo_ = new QUndoStack(this);
  if (auto* app = qobject_cast<QApplication*>(QCoreApplication::instance())) widgets::installWheelGuard(*app);
  buildViews();
  connectControllers();
  buildActions();
  setWindowTitle(tr("ToF Workbench"));
  setWindowIcon(QIcon(":/icons/tofworkbench.svg"));
  resize(1400, 860);
}

MainWindow::~MainWindow() {
  // Docks report hiding while the window is torn down; nothing may be refreshed then.
  for (QDockWidget* d : {labelDock_, preprocessDock_, calibrationDock_, objectsDock_})
    if (d) disconnect(d, nullptr, this, nullptr);
  tasks_->cancel(Lane::Foreground);
  tasks_->cancel(Lane::Objects);
  tasks_->drainWrites(10000);  // every painted label reaches the disk before the window goes (a stuck disk: 10 s)
}

void MainWindow::buildViews() {
  // The panels the views and controllers read (their docks come below).
  preprocessPanel_ = new widgets::PreprocessPanel(this);
  labelPanel_ = new widgets::LabelPanel(this);
  objectsPanel_ = new widgets::ObjectsPanel(this);
  auto labellingOpen = [this] { return labelDock_ && labelDock_->isVisible(); };
  auto objectsOpen = [this] { return objectsDock_ && objectsDock_->isVisible(); };
  display_ = new FrameDisplay(state_, tasks_, labelPanel_, preprocessPanel_,
                              {labellingOpen, [this] { return labelling_ && labelling_->strokeInProgress(); },
                               [this] { return labelling_ && labelling_->polygonInProgress(); }, objectsOpen},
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
  framesDock_ = addDock(tr("Frames"), "framesDock", browser_, Qt::LeftDockWidgetArea);
  framesDock_->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable);
  resizeDocks({framesDock_}, {220}, Qt::Horizontal);

  frameLabel_ = new QLabel(this);
  frameLabel_->setObjectName("frameLabel");
  auto* progress = new widgets::TaskProgress(tasks_, Lane::Foreground, statusBar(), this);
  statusBar()->addWidget(display_->hoverLabel(), 1);
  statusBar()->addPermanentWidget(progress);
  statusBar()->addPermanentWidget(frameLabel_);

  timeline_ = new widgets::TimelineStrip(this);
  timeline_->setObjectName("timeline");
  timelineDock_ = addDock(tr("Timeline"), "timelineDock", timeline_, Qt::BottomDockWidgetArea);
  timelineDock_->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable | QDockWidget::DockWidgetClosable);
  project_ = new ProjectController(state_, {display_, labelling_, training_, tasks_, undo_, browser_, timeline_, labelPanel_, frameLabel_, this},
                                   this);
  objects_ = new ObjectsController(state_, display_, objectsPanel_, timeline_, tasks_, objectsOpen, this);
  learning_ = new ObjectLearningController(state_, display_, objectsPanel_, objects_, tasks_, this);

  preprocessDock_ = addDock(tr("Preprocessing"), "preprocessDock", widgets::scrolling(preprocessPanel_, "preprocessScroll", 240, this),
                            Qt::LeftDockWidgetArea);
  preprocessDock_->hide();
  labelDock_ = addDock(tr("Labels and Forest"), "labelDock", widgets::scrolling(labelPanel_, "labelScroll", 240, this), Qt::RightDockWidgetArea);
  labelDock_->hide();
  objectsDock_ = addDock(tr("Objects"), "objectsDock", widgets::scrolling(objectsPanel_, "objectsScroll", 240, this), Qt::RightDockWidgetArea);
  tabifyDockWidget(labelDock_, objectsDock_);  // both open: one tab each, the views keep their width
  objectsDock_->hide();

  connect(tasks_, &widgets::TaskScheduler::progress, this, [this](Lane lane, long, long, const QString& what) {
    if (lane == Lane::Foreground && labelPanel_->isTraining() && !what.isEmpty()) labelPanel_->setTrainingStep(what);
  });
}

void MainWindow::connectControllers() {
  auto error = [this](const QString& title, const QString& message) { showError(title, message); };
  connect(display_, &FrameDisplay::message, statusBar(), &QStatusBar::showMessage);
  connect(labelling_, &LabellingController::message, statusBar(), &QStatusBar::showMessage);
  connect(training_, &TrainingController::message, statusBar(), &QStatusBar::showMessage);
  connect(display_, &FrameDisplay::clearMessage, statusBar(), &QStatusBar::clearMessage);
  connect(display_, &FrameDisplay::hoveredToFPixel, training_, &TrainingController::explainPixel);
  connect(labelling_, &LabellingController::failed, this, error);
  connect(training_, &TrainingController::failed, this, error);
  connect(labelling_, &LabellingController::writeFailed, this, [this](const QString& message) { lastError_ = message; });

  // Frames: the browser and the timeline choose, the window shows.
  connect(timeline_, &widgets::TimelineStrip::frameRequested, browser_, &widgets::FrameBrowser::setCurrentFrame);
  auto scrubbed = [this](bool scrubbing) {
    if (!scrubbing && state_.pendingFrame >= 0) project_->showFrame(browser_->currentFrame());
  };
  connect(timeline_, &widgets::TimelineStrip::scrubbingChanged, this, scrubbed);
  connect(browser_, &widgets::FrameBrowser::scrubbingChanged, this, scrubbed);
  connect(browser_, &widgets::FrameBrowser::currentFrameChanged, project_, &ProjectController::showFrame);
  connect(project_, &ProjectController::frameShown, this, &MainWindow::frameShown);
  connect(project_, &ProjectController::titleChanged, this, &QWidget::setWindowTitle);
  connect(project_, &ProjectController::message, statusBar(), &QStatusBar::showMessage);
  connect(project_, &ProjectController::failed, this, error);
  connect(project_, &ProjectController::projectSaved, this, &MainWindow::projectSaved);
  connect(project_, &ProjectController::recordingChecked, this, &MainWindow::recordingChecked);

  // The views.
  connect(display_, &FrameDisplay::streamChanged, this, [this] {
    labelling_->cancelPolygon();  // a polygon's corners mean nothing in another stream's pixels
    if (display_->stream() == Stream::PreprocessedDepth) openPreprocessing();
    labelling_->updatePaintMode();
  });
  connect(display_, &FrameDisplay::colourRegistered, this, &MainWindow::colourRegistered);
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
  connect(labelPanel_, &widgets::LabelPanel::displayChanged, this, [this] {
    display_->refresh2D(false);
    if (display_->colouring() == CloudColouring::Prediction) display_->refresh3D();
  });
  connect(labelPanel_, &widgets::LabelPanel::createProjectRequested, project_, &ProjectController::createProjectForShownRecording);
  connect(labelPanel_, &widgets::LabelPanel::labelNextChosen, this, [this](int frame, const QRect& region) {
    browser_->setCurrentFrame(frame);
    statusBar()->showMessage(tr("Frame %1: the forest is least sure around pixels %2..%3, %4..%5")
                                 .arg(frame).arg(region.left()).arg(region.right()).arg(region.top()).arg(region.bottom()),
                             10000);
  });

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

  // The Objects panel: the shown frame's objects while it is open.
  // Tabbed with the Labels panel, the tab in front decides what the views draw.
  connect(objectsDock_, &QDockWidget::visibilityChanged, this, [this](bool visible) {
    if (visible)
      objects_->recognise();
    else
      objects_->closed();
  });
  connect(project_, &ProjectController::frameShown, objects_, [this] { objects_->recognise(); });
  connect(objects_, &ObjectsController::recognised, this, &MainWindow::objectsRecognised);
  connect(objects_, &ObjectsController::modelLoaded, this, &MainWindow::objectsModelLoaded);
  connect(objects_, &ObjectsController::tracked, this, &MainWindow::objectsTracked);
  // Learning: a click on the 2D view marks the object; each frame found adds its view.
  connect(display_->imageView(), &widgets::FrameImageView::clicked, learning_, [this](QPoint p) {
    if (objectsDock_->isVisible()) learning_->mark(p);
  });
  connect(objects_, &ObjectsController::recognised, learning_, &ObjectLearningController::frameRecognised);
  connect(project_, &ProjectController::shownChanged, learning_, [this] {
    const std::string folder = state_.project ? state_.project->folder : std::string();
    if (folder != learningProject_) {
      learningProject_ = folder;
      learning_->projectShown();
    }
  });
  connect(learning_, &ObjectLearningController::learnt, this, &MainWindow::objectsLearnt);
  connect(learning_, &ObjectLearningController::message, statusBar(), &QStatusBar::showMessage);
  connect(objects_, &ObjectsController::message, statusBar(), &QStatusBar::showMessage);
  connect(objects_, &ObjectsController::failed, this, error);
}

void MainWindow::buildActions() {
  reactions_->context = std::make_unique<ReactionContext>(ReactionContext{
      state_, this, tasks_, display_, labelling_, project_, [this](const QString& title, const QString& message) { showError(title, message); },
      [this](const QString& text, int ms) { statusBar()->showMessage(text, ms); }, objects_});
  ReactionContext& ctx = *reactions_->context;
  reactions_->file = MenuBuilders::buildFileMenu(menuBar()->addMenu(tr("&File")), ctx);
  for (Reaction* r : std::initializer_list<Reaction*>{reactions_->file.exportPredictions, reactions_->file.exportLabels})
    connect(r, &Reaction::finished, this, &MainWindow::exportFinished);
  MenuBuilders::buildEditMenu(menuBar()->addMenu(tr("&Edit")), undo_, this);
  QMenu* view = menuBar()->addMenu(tr("&View"));
  MenuBuilders::buildViewMenu(view, ctx);
  buildWorkspaces(view);
  QToolBar* nav = addToolBar(tr("Navigation"));
  nav->setObjectName("navigationToolbar");
  MenuBuilders::buildFrameMenu(menuBar()->addMenu(tr("F&rame")), nav, browser_, project_);
  nav->addSeparator();
  nav->addAction(reactions_->file.open);
  nav->addAction(reactions_->file.demo);
  reactions_->objects = MenuBuilders::buildToolsMenu(menuBar()->addMenu(tr("&Tools")), this, ctx);
  connect(objectsPanel_, &widgets::ObjectsPanel::loadModelRequested, reactions_->objects.loadModel->action(), &QAction::trigger);
  connect(objectsPanel_, &widgets::ObjectsPanel::saveModelRequested, reactions_->objects.saveModel->action(), &QAction::trigger);
  connect(objectsPanel_, &widgets::ObjectsPanel::exportTracksRequested, reactions_->objects.exportTracks->action(), &QAction::trigger);
  labelling_->addPaintingKeys(this, [this] { return labelDock_->isVisible(); }, [this] { training_->train(); });
  MenuBuilders::buildHelpMenu(menuBar()->addMenu(tr("&Help")), ctx);
  // Actions that need a project or a recording follow what is open.
  for (Reaction* r : findChildren<Reaction*>()) {
    connect(project_, &ProjectController::shownChanged, r, &Reaction::updateEnableState);
    r->updateEnableState();
  }
}

void MainWindow::buildWorkspaces(QMenu* view) {
  using W = Workspace;
  workspaces_ = new Workspaces(
      this,
      {[this](W w) {
         switch (w) {
           case W::LabelAndTrain: openLabelling(); break;
           case W::Calibrate: openCalibration(); break;
           case W::EvaluateAndTune:
             openEvaluation();
             openLabelling();
             break;
           case W::Objects: openObjects(); break;
           case W::Browse: break;
         }
       },
       [this](W w) -> QList<QDockWidget*> {
         switch (w) {
           case W::Browse: return {framesDock_, timelineDock_};
           case W::LabelAndTrain: return {framesDock_, timelineDock_, labelDock_};
           case W::Calibrate: return {framesDock_, calibrationDock_};
           case W::EvaluateAndTune: return {labelDock_, evaluationDock_};
           case W::Objects: return {timelineDock_, objectsDock_};
         }
         return {};
       },
       [this] { return findChildren<QDockWidget*>(); }},
      this);
  QToolBar* bar = addToolBar(tr("Workspace"));
  bar->setObjectName("workspaceToolbar");
  workspaces_->addActions(view, bar);
}

QDockWidget* MainWindow::addDock(const QString& title, const char* name, QWidget* content, Qt::DockWidgetArea area) {
  auto* dock = new QDockWidget(title, this);
  dock->setObjectName(name);
  dock->setWidget(content);
  addDockWidget(area, dock);
  return dock;
}

void MainWindow::showError(const QString& title, const QString& message) {
  lastError_ = message;
  statusBar()->showMessage(message, 10000);
  Q_EMIT openFailed(message);
  // Under test and screenshot runs there is nobody to click the box away.
  if (!qApp->property("tof_no_dialogs").toBool()) QMessageBox::warning(this, title, message);
}

void MainWindow::openCalibration() {
  if (!calibration_) {
    calibration_ = new widgets::CalibrationPanel(this);
    connect(calibration_, &widgets::CalibrationPanel::applyRigRequested, this, [this](const Rig& rig) { project_->applyRigToProject(rig); });
    // Its controls scroll (the rig view, a GL widget, does not).
    calibrationDock_ = addDock(tr("Calibration"), "calibrationDock", calibration_, Qt::BottomDockWidgetArea);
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

void MainWindow::openLabelling() {
  labelDock_->show();
  labelDock_->raise();
  labelling_->updatePaintMode();
}

void MainWindow::openEvaluation() {
  if (!evaluation_) {
    evaluation_ = new EvaluationTabs(state_, {labelPanel_, preprocessPanel_, tasks_, training_, labelling_}, this);
    connect(evaluation_, &EvaluationTabs::message, statusBar(), &QStatusBar::showMessage);
    evaluationDock_ = addDock(tr("Evaluation"), "evaluationDock", evaluation_->widget(), Qt::BottomDockWidgetArea);
    splitDockWidget(timelineDock_, evaluationDock_, Qt::Vertical);
  }
  evaluation_->offerNewestModels();
  evaluationDock_->show();
  evaluationDock_->raise();
}

void MainWindow::openSweep() {
  openEvaluation();
  evaluation_->showSweep();
}

void MainWindow::openObjects() {
  objectsDock_->show();
  objectsDock_->raise();
  objects_->recognise();
}


void MainWindow::evaluateModels(int a, int b) {
  if (!evaluation_) openEvaluation();
  evaluation_->evaluate(a, b);
}

}  // namespace tof::workbench
