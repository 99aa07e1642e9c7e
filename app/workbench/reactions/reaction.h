#pragma once
// A reaction is what one menu or tool-bar action does (ParaView's pqReaction pattern): it is
// made with its QAction, runs when the action is triggered (usually a file dialog, then the
// work), and can be run without the dialog by the main window's API and the tests. What it may
// touch comes in a ReactionContext, never the main window itself.
#include <QObject>
#include <QString>
#include <functional>

class QAction;
class QWidget;

namespace tof::widgets {
class TaskScheduler;
struct TaskResult;
}  // namespace tof::widgets

namespace tof::workbench {

struct WorkbenchState;
class FrameDisplay;
class LabellingController;
class ProjectController;
class ObjectsController;

struct ReactionContext {
  WorkbenchState& state;
  QWidget* window;               ///< parent of dialogs
  widgets::TaskScheduler* tasks;  ///< background work (exports run in its foreground lane)
  FrameDisplay* display;
  LabellingController* labelling;
  ProjectController* project;
  std::function<void(const QString& title, const QString& message)> showError;  ///< dialog (outside tests), status bar, lastError
  std::function<void(const QString& text, int timeoutMs)> status;               ///< the status bar
  ObjectsController* objects = nullptr;                                          ///< the Objects workspace
};

class Reaction : public QObject {
  Q_OBJECT

 public:
  Reaction(QAction* action, ReactionContext& context);
  QAction* action() const { return action_; }
  /// Enables the action when it can run (what is open changed); all by default.
  virtual void updateEnableState() {}

 Q_SIGNALS:
  /// A background job the reaction started ended (`ok` false: `message` says why).
  void finished(bool ok, const QString& message);

 protected:
  virtual void onTriggered() = 0;
  /// True (and says so, emitting finished(false)) when the window's runner has a job: one at a time.
  bool refuseWhileBusy();
  /// How a background job the reaction ran ended: said (`done` in the status bar, a failure as an
  /// error under `title`) and emitted as finished().
  void report(const QString& title, const widgets::TaskResult& result, const QString& done);
  ReactionContext& ctx_;

 private:
  QAction* action_;
};

}  // namespace tof::workbench
