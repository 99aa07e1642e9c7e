#pragma once
// Parameter sweeps in the workbench (issue 26, item 1): the user chooses one or two parameters
// and their values and how the models are evaluated; the points arrive as their forests finish
// (core/forest/sweep runs them: the window's sweep controller) and are drawn with Qt Charts:
// accuracy (global, class average, mean IoU; with or without background) and training and
// prediction time against the parameter, or for two parameters a heat map of the chosen measure.
// A table lists every point. A click on a point (in either chart, the heat map or the table)
// chooses it: the window makes its setting the training setting and preselects its model in
// Evaluate Models; "Show in Evaluate Models" evaluates it there. The panel holds no job: it asks (runRequested, cancelRequested, ...) and is told.
#include <QWidget>
#include <memory>

class QChartView;
class QCheckBox;
class QComboBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;
class QTableWidget;

namespace tof::forest {
struct SweepPoint;
struct SweepSpec;
}  // namespace tof::forest

namespace tof::widgets {

class SweepHeatMap;

class SweepPanel : public QWidget {
  Q_OBJECT

 public:
  explicit SweepPanel(QWidget* parent = nullptr);
  ~SweepPanel() override;

  /// The axes Run asks for, as core's "NAME=V1,V2,..." (one, or two when the second is on).
  QStringList axes() const;
  /// Sets axis 0 or 1 (an empty `parameter` turns the second off).
  void setAxis(int axis, const QString& parameter, const QString& values);
  /// 0: the ground-truth frames nobody painted; n > 0: every n-th labelled frame.
  int holdOutEvery() const;
  void setHoldOutEvery(int n);

  /// A sweep of `spec` starts: the points shown so far go; `plan` says what it trains on and how
  /// long it should take.
  void start(const forest::SweepSpec& spec, const QString& plan);
  /// A point finished (any order): drawn, listed, and the best one marked.
  void addPoint(const forest::SweepPoint& point);
  /// What the sweep is doing now ("3 of 12 settings; about 2 min left").
  void setProgress(const QString& text);
  /// The sweep ended (finished, cancelled or failed): `text` says how; the points stay.
  void finish(const QString& text);
  bool isRunning() const { return running_; }
  /// A line under the controls; `problem` shows it as an error (red).
  void showMessage(const QString& text, bool problem = false);
  /// No frame to evaluate on: `why`, and a button that sets "every 3rd labelled frame".
  void offerHoldOut(const QString& why);

  int pointCount() const;
  /// The finished point of spec index `index`, or null.
  const forest::SweepPoint* point(int index) const;
  /// "max-depth=10, trees=5" for the point of spec index `index`.
  QString describe(int index) const;
  /// The best finished point by class average (without background when that is shown), or -1.
  int bestPoint() const;
  int selectedPoint() const { return selected_; }
  /// Selects (highlights) the point of spec index `index` and emits pointSelected.
  void selectPoint(int index);
  /// Where the point of spec index `index` is drawn in the accuracy chart's viewport (one
  /// parameter) or in the heat map (two); (-1, -1) when it is not drawn.
  QPoint pointPosition(int index) const;

  QChartView* accuracyChart() const { return accuracy_; }
  QChartView* timeChart() const { return time_; }
  SweepHeatMap* heatMap() const { return heat_; }
  QTableWidget* table() const { return table_; }

 Q_SIGNALS:
  void runRequested(const QStringList& axes, int holdOutEvery);
  void cancelRequested();
  /// A point was chosen (clicked): the window makes its setting the training setting.
  void pointSelected(int index);
  /// "Show in Evaluate Models": the point's model, side by side with the model shown.
  void showModelRequested(int index);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  struct Points;
  void redraw();
  void buildCharts();
  void drawLines();
  /// Where the point of spec index `index` lies on the parameter axis.
  double xOf(int index) const;
  void fillTable();
  void updateButtons();
  /// The spec index of the point nearest to `x` on the chart's parameter axis.
  int pointAt(double x) const;
  double measure(const forest::SweepPoint& p) const;

  std::unique_ptr<Points> points_;
  bool running_ = false;
  int selected_ = -1;
  QComboBox *param_[2] = {nullptr, nullptr};
  QLineEdit *values_[2] = {nullptr, nullptr};
  QCheckBox* second_ = nullptr;
  QComboBox* heldOut_ = nullptr;
  QSpinBox* every_ = nullptr;
  QPushButton *run_ = nullptr, *cancel_ = nullptr, *holdOut_ = nullptr;
  QLabel *plan_ = nullptr, *progress_ = nullptr, *message_ = nullptr;
  QCheckBox* noBackground_ = nullptr;
  QComboBox* heatMeasure_ = nullptr;
  QChartView *accuracy_ = nullptr, *time_ = nullptr;
  SweepHeatMap* heat_ = nullptr;
  QTableWidget* table_ = nullptr;
  QPushButton* show_ = nullptr;
  QLabel* selectedText_ = nullptr;
};

}  // namespace tof::widgets
