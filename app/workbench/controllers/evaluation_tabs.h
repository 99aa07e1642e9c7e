#pragma once
// The Evaluation dock's contents: Two Models (an evaluation of two models of the history side by
// side), What the Forest Uses (the channels, node functions and depths of the forest shown, kept
// up to date while its tab is in front) and Sweep (one forest per setting, issue 26). Made when
// the dock is first opened; the main window docks `widget()`.
#include <QObject>
#include <QString>

class QTabWidget;
class QWidget;

namespace tof::widgets {
class EvaluationPanel;
class LabelPanel;
class ModelInfoView;
class PreprocessPanel;
class SweepPanel;
class TaskScheduler;
}  // namespace tof::widgets

namespace tof::workbench {

struct WorkbenchState;
class LabellingController;
class SweepController;
class TrainingController;

class EvaluationTabs : public QObject {
  Q_OBJECT

 public:
  struct Parts {
    widgets::LabelPanel* labelPanel;
    widgets::PreprocessPanel* preprocess;
    widgets::TaskScheduler* tasks;
    TrainingController* training;
    LabellingController* labelling;
  };
  EvaluationTabs(WorkbenchState& state, Parts parts, QWidget* window);

  /// The tab widget the dock holds.
  QWidget* widget() const;
  widgets::EvaluationPanel* panel() const { return evaluation_; }
  widgets::ModelInfoView* modelInfo() const { return modelInfo_; }
  widgets::SweepPanel* sweepPanel() const { return sweepPanel_; }
  SweepController* sweep() const { return sweep_; }

  /// Two Models offers the history's two newest models.
  void offerNewestModels();
  void showSweep();
  /// Evaluates history entries `a` and `b` in Two Models.
  void evaluate(int a, int b);

 Q_SIGNALS:
  void message(const QString& text, int timeoutMs);

 private:
  /// What the Forest Uses shows the forest shown, when its tab is in front.
  void updateModelInfo();

  WorkbenchState& s_;
  Parts parts_;
  QTabWidget* tabs_ = nullptr;
  widgets::EvaluationPanel* evaluation_ = nullptr;
  widgets::ModelInfoView* modelInfo_ = nullptr;
  widgets::SweepPanel* sweepPanel_ = nullptr;
  SweepController* sweep_ = nullptr;
};

}  // namespace tof::workbench
