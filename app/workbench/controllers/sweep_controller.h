#pragma once
// Parameter sweeps in the workbench (issue 26, item 1): what the Sweep tab asks for, run by
// core's forest::runSweep on the scheduler's Foreground lane, from the Labels panel's training
// settings (features, forest) and the preprocessing panel's, on the project's painted labels (or
// a bare recording's ground truth, every n-th frame held out). Each finished setting is drawn as
// it arrives; its model is kept in the project's models/ history and joins the Labels panel's
// history list when the sweep ends (a stopped sweep keeps the settings it finished). A chosen
// point's settings go into the Labels panel, and its model can be evaluated in Evaluate Models.
#include <QObject>
#include <QString>
#include <QStringList>
#include <memory>

namespace tof::widgets {
class LabelPanel;
class PreprocessPanel;
class SweepPanel;
class TaskScheduler;
}  // namespace tof::widgets

namespace tof::workbench {

struct WorkbenchState;
class LabellingController;
class TrainingController;

class SweepController : public QObject {
  Q_OBJECT

 public:
  struct Parts {
    widgets::SweepPanel* panel;
    widgets::LabelPanel* labelPanel;
    widgets::PreprocessPanel* preprocess;
    widgets::TaskScheduler* tasks;
    TrainingController* training;
    LabellingController* labelling;
  };
  SweepController(WorkbenchState& state, Parts parts, QObject* parent);
  ~SweepController() override;

  /// Checks the request (parameters and values, frames to train and evaluate on) and starts the
  /// sweep once the label files painted so far are on disk; false, with the panel saying why, if
  /// refused. `holdOutEvery` 0: the ground-truth frames without painted labels.
  bool run(const QStringList& axes, int holdOutEvery);
  /// Stops after the setting being trained (the finished ones stay).
  void cancel();
  bool isRunning() const { return running_; }
  /// A point was clicked: its settings into the Labels panel (Train and Live then use them) and
  /// its model preselected in Evaluate Models (modelChosen) beside the model shown.
  void choose(int index);
  /// The point's settings into the Labels panel.
  void useSetting(int index);
  /// The point's model as model A of Evaluate Models, the model shown (or the newest other) as B.
  void showModel(int index);

  /// Above this many settings the workbench asks before it starts (with the time it expects).
  static constexpr int kConfirmAbove = 40;

 Q_SIGNALS:
  /// The sweep ended: `ok` when it ran to its end, false when refused, stopped or failed.
  void finished(bool ok);
  /// Evaluate Models with history entries `a` and `b` (b < 0: only a).
  void evaluateRequested(int a, int b);
  /// Evaluate Models should offer entries `a` and `b` (b < 0: only a), without evaluating yet.
  void modelChosen(int a, int b);
  void message(const QString& text, int timeoutMs);

 private:
  struct Run;
  void start(std::shared_ptr<Run> run);
  /// The history entry of the point's model, or -1 (not kept, or gone).
  int modelOf(int index) const;
  /// Model B beside `a`: the model shown, else the newest other one, else -1.
  int otherModel(int a) const;

  WorkbenchState& s_;
  Parts parts_;
  bool running_ = false;
};

}  // namespace tof::workbench
