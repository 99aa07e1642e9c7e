#pragma once
// The main window's menus and tool bar, built from reactions (ParaView's pqParaViewMenuBuilders
// pattern): each function fills one menu; what an action does is its reaction's.
#include <QCoreApplication>
#include <QKeySequence>

class QAction;
class QMenu;
class QToolBar;
class QUndoStack;
class QWidget;

namespace tof::widgets {
class FrameBrowser;
}

namespace tof::workbench {

struct ReactionContext;
class MainWindow;
class ProjectController;
class DemoReaction;
class ExportModelReaction;
class ExportPredictionsReaction;
class ExportLabelsReaction;
class ExportFrameCloudReaction;
class LoadObjectModelReaction;
class ExportTracksReaction;
class SaveObjectModelReaction;
class CompareObjectClassifiersReaction;
class ExportObjectCropsReaction;
class ExportDescriptorTableReaction;

class MenuBuilders {
  Q_DECLARE_TR_FUNCTIONS(tof::workbench::MenuBuilders)

 public:
  /// What the window keeps of the File menu: the actions its tool bar shows too, and the
  /// reactions its API runs without their dialogs.
  struct FileMenu {
    QAction* open = nullptr;
    QAction* demo = nullptr;
    DemoReaction* demoReaction = nullptr;
    ExportModelReaction* exportModel = nullptr;
    ExportPredictionsReaction* exportPredictions = nullptr;
    ExportLabelsReaction* exportLabels = nullptr;
    ExportFrameCloudReaction* exportCloud = nullptr;
  };
  static FileMenu buildFileMenu(QMenu* menu, ReactionContext& ctx);
  /// Undo and Redo (Ctrl+Z, Ctrl+Shift+Z and the platform's keys).
  static void buildEditMenu(QMenu* menu, QUndoStack* undo, QWidget* window);
  /// The streams (Alt+1..9), fitting the views, the frame memory limit.
  static void buildViewMenu(QMenu* menu, ReactionContext& ctx);
  /// Frame navigation (Home, PageUp, PageDown, End) in the menu and on the tool bar, with the
  /// project's recording chooser.
  static void buildFrameMenu(QMenu* menu, QToolBar* nav, widgets::FrameBrowser* browser, ProjectController* project);
  /// The Objects workspace's reactions, which its panel's buttons run too.
  struct ObjectsMenu {
    LoadObjectModelReaction* loadModel = nullptr;
    SaveObjectModelReaction* saveModel = nullptr;
    ExportTracksReaction* exportTracks = nullptr;
    CompareObjectClassifiersReaction* compareClassifiers = nullptr;
    ExportObjectCropsReaction* exportCrops = nullptr;
    ExportDescriptorTableReaction* exportDescriptors = nullptr;
  };
  /// The workspaces' panels: calibration, preprocessing, labels, evaluation, objects (with
  /// loading an object model and exporting tracks).
  static ObjectsMenu buildToolsMenu(QMenu* menu, MainWindow* window, ReactionContext& ctx);
  /// The user guide and the About box (version, build, libraries and licences).
  static void buildHelpMenu(QMenu* menu, ReactionContext& ctx);

 private:
  /// An action of `menu` with its text, key and tooltip.
  static QAction* action(QMenu* menu, const QString& text, const QKeySequence& key = {}, const QString& tip = {});
};

}  // namespace tof::workbench
