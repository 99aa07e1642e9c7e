#include "app/workbench/menu_builders.h"

#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QMenu>
#include <QToolBar>
#include <QUndoStack>

#include "app/workbench/controllers/frame_display.h"
#include "app/workbench/controllers/project_controller.h"
#include "app/workbench/main_window.h"
#include "app/workbench/reactions/export_reactions.h"
#include "app/workbench/reactions/file_reactions.h"
#include "app/workbench/reactions/help_reactions.h"
#include "app/workbench/reactions/objects_reactions.h"
#include "app/workbench/reactions/objects_export_reactions.h"
#include "app/workbench/controllers/objects_controller.h"
#include "widgets/objects/objects_panel.h"
#include "widgets/browser/frame_browser.h"
#include "widgets/views/frame_image_view.h"
#include "widgets/views/point_cloud_view.h"

namespace tof::workbench {

QAction* MenuBuilders::action(QMenu* menu, const QString& text, const QKeySequence& key, const QString& tip) {
  QAction* a = menu->addAction(text);
  if (!key.isEmpty()) a->setShortcut(key);
  if (!tip.isEmpty()) a->setToolTip(tip);
  return a;
}

MenuBuilders::FileMenu MenuBuilders::buildFileMenu(QMenu* menu, ReactionContext& ctx) {
  FileMenu m;
  new NewProjectReaction(action(menu, tr("&New Project..."), QKeySequence::New,
                                tr("Make a project: a folder that keeps your recordings' labels, classes and models")), ctx);
  m.open = action(menu, tr("&Open Project or Recording..."), QKeySequence::Open);
  new OpenReaction(m.open, ctx);
  QMenu* recent = menu->addMenu(tr("Open &Recent"));
  recent->setObjectName("recentMenu");
  QObject::connect(recent, &QMenu::aboutToShow, recent, [project = ctx.project, recent] { project->fillRecentMenu(recent); });
  // No shortcut: the platform's Save As key (Ctrl+Shift+S) is Save Screenshot's here.
  new SaveProjectAsReaction(action(menu, tr("Save Project &As..."), {},
                                   tr("A copy of the project (labels, models and the recordings inside it) in a new folder")), ctx);
  m.demo = action(menu, tr("Open &Demo Project"), QKeySequence(tr("Ctrl+D")));
  m.demoReaction = new DemoReaction(m.demo, ctx);
  new ImportReaction(action(menu, tr("&Import Recording..."), QKeySequence(tr("Ctrl+I")),
                            tr("Import a recording from a sensor's or dataset's files (TUM, image folders, Azure Kinect folders and .mkv, PCD, NYU, SUN, Washington)")),
                     ctx);
  new AddRecordingReaction(action(menu, tr("Add Recording to Pro&ject..."), {},
                                  tr("A recording folder joins the project (other formats go through Import Recording)")), ctx);
  new RemoveRecordingReaction(action(menu, tr("Remo&ve Recording from Project")), ctx);
  menu->addSeparator();
  m.exportModel = new ExportModelReaction(
      action(menu, tr("&Export Model..."), {}, tr("Save the trained forest as a model file for tofcli predict, with a Markdown model card")), ctx);
  m.exportPredictions = new ExportPredictionsReaction(
      action(menu, tr("Export &Predictions..."), {}, tr("The forest's labels, posteriors and uncertainty for every frame of the recording")), ctx);
  m.exportLabels = new ExportLabelsReaction(
      action(menu, tr("Export &Labels..."), {}, tr("The painted labels of the recording as palette PNGs with a class file")), ctx);
  m.exportCloud = new ExportFrameCloudReaction(action(menu, tr("Export Frame &Cloud...")), ctx);
  new ScreenshotReaction(action(menu, tr("Save &Screenshot..."), QKeySequence(tr("Ctrl+Shift+S"))), ctx);
  menu->addSeparator();
  menu->addAction(tr("&Quit"), qApp, &QApplication::closeAllWindows)->setShortcut(QKeySequence::Quit);

  return m;
}

void MenuBuilders::buildEditMenu(QMenu* menu, QUndoStack* undo, QWidget* window) {
  QAction* undoAction = undo->createUndoAction(window, tr("&Undo"));
  undoAction->setShortcut(QKeySequence::Undo);
  QAction* redo = undo->createRedoAction(window, tr("&Redo"));
  QList<QKeySequence> redoKeys = QKeySequence::keyBindings(QKeySequence::Redo);
  if (!redoKeys.contains(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z))) redoKeys.prepend(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z));
  redo->setShortcuts(redoKeys);
  menu->addAction(undoAction);
  menu->addAction(redo);

}

void MenuBuilders::buildViewMenu(QMenu* menu, ReactionContext& ctx) {
  ctx.display->addStreamActions(menu);  // with a separator after them
  menu->addAction(tr("&Fit Image"), ctx.display->imageView(), &widgets::FrameImageView::resetZoom)->setShortcut(QKeySequence(tr("F")));
  menu->addAction(tr("&Reset 3D View"), ctx.display->cloudView(), &widgets::PointCloudView::resetCamera)->setShortcut(QKeySequence(tr("Ctrl+R")));
  menu->addSeparator();
  new MemoryLimitReaction(action(menu, tr("Frame &Memory Limit...")), ctx);

}

void MenuBuilders::buildFrameMenu(QMenu* menu, QToolBar* nav, widgets::FrameBrowser* browser, ProjectController* project) {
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
    QAction* a = menu->addAction(n.text, browser, n.slot);
    a->setShortcut(n.key);
    a->setToolTip(QString("%1 (%2)").arg(n.text, n.key.toString(QKeySequence::NativeText)));
    nav->addAction(a);
  }
  nav->addSeparator();
  project->setRecordingChooserAction(nav->addWidget(project->recordingChooser()));

}

MenuBuilders::ObjectsMenu MenuBuilders::buildToolsMenu(QMenu* menu, MainWindow* window, ReactionContext& ctx) {
  QObject::connect(action(menu, tr("&Calibrate Rig..."), QKeySequence(tr("Ctrl+K")),
                 tr("Calibrate the ToF and colour cameras from the checkerboard recording shown")),
          &QAction::triggered, window, &MainWindow::openCalibration);
  QObject::connect(action(menu, tr("&Preprocessing..."), QKeySequence(tr("Ctrl+P")),
                 tr("Amplitude threshold, median filter and jump-edge removal, as the forests see the depth")),
          &QAction::triggered, window, [window] {
            window->openPreprocessing();
            window->setStream(Stream::PreprocessedDepth);
          });
  QObject::connect(action(menu, tr("&Label and Train..."), QKeySequence(tr("Ctrl+L")), tr("Paint classes on the frames and train a per-pixel forest on them")),
          &QAction::triggered, window, &MainWindow::openLabelling);
  QObject::connect(action(menu, tr("&Evaluate Models..."), QKeySequence(tr("Ctrl+E")),
                 tr("Two of the project's models side by side on the ground-truth frames nobody painted")),
          &QAction::triggered, window, &MainWindow::openEvaluation);
  QObject::connect(action(menu, tr("Parameter S&weep..."), QKeySequence(tr("Ctrl+Shift+E")),
                          tr("One forest per setting of one or two parameters, evaluated on held-out frames and plotted")),
                   &QAction::triggered, window, &MainWindow::openSweep);
  menu->addSeparator();
  QObject::connect(action(menu, tr("&Objects..."), QKeySequence(tr("Ctrl+Shift+O")),
                          tr("The whole objects on the table in the frame shown, found and named by an object model")),
                   &QAction::triggered, window, &MainWindow::openObjects);
  ObjectsMenu m;
  m.loadModel = new LoadObjectModelReaction(
      action(menu, tr("Load Object &Model..."), {}, tr("A model from tofcli objects train that names the objects found")), ctx);
  m.saveModel = new SaveObjectModelReaction(
      action(menu, tr("&Save Object Model..."), {}, tr("The object model in use, loaded or learnt, for tofcli objects predict and track")), ctx);
  m.exportTracks = new ExportTracksReaction(
      action(menu, tr("Export &Tracks..."), {}, tr("The tracks of the recording shown as CSV or JSON (Objects panel, Track Recording)")), ctx);
  m.compareClassifiers = new CompareObjectClassifiersReaction(
      action(menu, tr("Compare Object Cl&assifiers..."), {}, tr("Cross-validation of descriptor sets x classifiers on labelled object views")), ctx);
  m.exportCrops = new ExportObjectCropsReaction(
      action(menu, tr("Export Object C&rops..."), {}, tr("Every object of the recording shown as a colour crop and mask, one folder per class")), ctx,
      [objects = ctx.objects]() { return objects ? objects->model() : nullptr; },
      [window] { return window->objectsPanel()->settings(); });
  m.exportDescriptors = new ExportDescriptorTableReaction(
      action(menu, tr("Export &Descriptor Table..."), {}, tr("Labelled object views described as ARFF (Weka) or CSV")), ctx);
  return m;
}

void MenuBuilders::buildHelpMenu(QMenu* menu, ReactionContext& ctx) {
  new UserGuideReaction(action(menu, tr("&User Guide"), QKeySequence::HelpContents), ctx);
  new AboutReaction(action(menu, tr("&About ToF Workbench")), ctx);
}

}  // namespace tof::workbench
