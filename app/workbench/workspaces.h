#pragma once
// Workspaces: the set of panels one task needs, and their layout, switched in one click (the
// Workspace tool bar) or with Ctrl+1..5 (View > Workspace): Browse, Label & Train, Calibrate,
// Evaluate & Tune, Objects. Each workspace shows only its own docks, so the 2D and 3D views keep
// most of the window; how the user arranges a workspace (docks moved, resized, closed, opened) is
// remembered when they leave it, for this session and the next (QSettings, per workspace).
#include <QByteArray>
#include <QList>
#include <QObject>
#include <QString>
#include <array>
#include <functional>

class QAction;
class QActionGroup;
class QDockWidget;
class QMainWindow;
class QMenu;
class QToolBar;

namespace tof::workbench {

enum class Workspace { Browse, LabelAndTrain, Calibrate, EvaluateAndTune, Objects };
constexpr int kWorkspaces = 5;

class Workspaces : public QObject {
  Q_OBJECT

 public:
  struct Panels {
    /// Opens the panel a workspace is about (making its dock on first use).
    std::function<void(Workspace)> open;
    /// The docks a workspace shows when the user has not arranged it yet (after open()).
    std::function<QList<QDockWidget*>(Workspace)> docks;
    /// Every dock the window has now.
    std::function<QList<QDockWidget*>()> allDocks;
  };
  Workspaces(QMainWindow* window, Panels panels, QObject* parent);

  /// View > Workspace (Ctrl+1..5) and the Workspace tool bar's buttons.
  void addActions(QMenu* view, QToolBar* bar);
  void switchTo(Workspace w);
  Workspace current() const { return current_; }
  static QString name(Workspace w);
  /// Forgets every arrangement the user made (View > Workspace > Reset Layouts).
  void resetLayouts();

 Q_SIGNALS:
  void switched(tof::workbench::Workspace w);

 private:
  void remember();
  static QString key(Workspace w);

  QMainWindow* window_;
  Panels panels_;
  Workspace current_ = Workspace::Browse;
  bool entered_ = false;  // a workspace was switched to (before that the window's own layout shows)
  std::array<QAction*, kWorkspaces> actions_{};
  QActionGroup* group_ = nullptr;
  QByteArray initial_;  // the window's layout before any workspace: what Reset Layouts goes back to
};

}  // namespace tof::workbench
