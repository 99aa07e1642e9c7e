#pragma once
// Tools > Compare Object Classifiers (issue 23 item 4): the cross-validation table of descriptor
// sets x classifiers that `tofcli objects crossval` prints (core/objects/object_crossval.h), for a
// source of labelled object views (loadLabelledViews: a synthetic object-views recording, a UW
// RGB-D Object folder, ...), computed in the background by a TaskRunner of its own with progress
// and Stop. Each cell shows accuracy and class average; clicking one shows its confusion matrix
// (a heat map, as the evaluation panel's) and, for the k-NN, how often it kept and dropped each
// descriptor of the set (ObjectPrediction::used / dropped) with their mean reliability.
#include <QDialog>
#include <QString>
#include <memory>
#include <vector>

class QCheckBox;
class QComboBox;
class QLabel;
class QLineEdit;
class QListWidget;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTableWidget;

class QChartView;

namespace tof::objects {
struct CrossvalResult;
struct FeatureReliability;
struct CrossvalSettings;
struct LabelledViewsOptions;
}  // namespace tof::objects

namespace tof::widgets {

class TaskRunner;

class ClassifierComparison : public QDialog {
  Q_OBJECT

 public:
  /// Item data of a result cell (Qt::UserRole + n): accuracy and class average in 0..1.
  static constexpr int kAccuracyRole = 0x0100 + 1;
  static constexpr int kClassAverageRole = 0x0100 + 2;

  explicit ClassifierComparison(QWidget* parent = nullptr);
  ~ClassifierComparison() override;

  /// The folder of labelled views (as loadLabelledViews reads it).
  void setSource(const QString& folder);
  QString source() const;
  void setFolds(int folds);
  /// Checks only the default descriptor sets named here (all of them are listed).
  void setCheckedSets(const QStringList& names);
  void setClassifiers(bool knn, bool forest);

  /// What Run computes with: the checked sets and classifiers, the folds and their grouping.
  objects::CrossvalSettings crossvalSettings() const;
  objects::LabelledViewsOptions viewsOptions() const;

  /// Starts the computation (what the Run button does). False, with the reason in the status
  /// line, when it cannot start (no source, no set or classifier checked, running).
  bool run();
  void cancel();
  bool isRunning() const;
  /// The last result, null before one.
  const objects::CrossvalResult* result() const { return result_.get(); }

  /// Reliability over a recording: every frame of `recording` segmented (default settings) and
  /// its objects classified by the k-NN model file `model` (tofcli objects train); the chart then
  /// shows how often each of the model's descriptors was kept and dropped. False, with the reason
  /// in the status line, when it cannot start.
  void setReliabilityInputs(const QString& model, const QString& recording);
  bool runReliability();
  /// The last reliability over a recording, null before one.
  const objects::FeatureReliability* reliability() const { return reliability_.get(); }

  /// Shows cell (set row, classifier column)'s confusion matrix and reliability (what a click does).
  void showCell(int set, int classifier);
  int shownSet() const { return shownSet_; }
  int shownClassifier() const { return shownClassifier_; }

  QTableWidget* resultsTable() const { return table_; }
  QTableWidget* confusionTable() const { return confusion_; }
  QChartView* reliabilityChart() const { return chart_; }
  QString statusText() const;
  /// What runs the comparison and the reliability: its started, progress and finished signals
  /// let the main window's status bar show them while the dialog is closed.
  TaskRunner* runner() const { return runner_; }

 Q_SIGNALS:
  /// A run ended (`ok` false: cancelled or failed, `message` says why).
  void finished(bool ok, const QString& message);
  /// A reliability over a recording ended.
  void reliabilityFinished(bool ok, const QString& message);

 private:
  void browse();
  void showResult();
  void setRunning(bool running);
  void clearCell(const QString& why);
  /// Kept / dropped bars per descriptor kind, with their mean reliability in the labels.
  void showBars(const QString& title, const std::vector<QString>& kinds, const std::vector<int>& kept, const std::vector<int>& dropped,
                const std::vector<double>& meanReliability, int total);

  QLineEdit* source_;
  QPushButton* browse_;
  QComboBox* objects_;
  QComboBox* grouping_;
  QSpinBox* folds_;
  QListWidget* sets_;
  QCheckBox* knn_;
  QCheckBox* forest_;
  QPushButton* run_;
  QProgressBar* progress_;
  QLabel* status_;
  QTableWidget* table_;
  QLabel* cellTitle_;
  QTableWidget* confusion_;
  QChartView* chart_;
  QLineEdit* model_;
  QLineEdit* recording_;
  QPushButton* reliabilityRun_;
  std::shared_ptr<const objects::FeatureReliability> reliability_;
  TaskRunner* runner_;
  std::shared_ptr<const objects::CrossvalResult> result_;
  int shownSet_ = -1, shownClassifier_ = -1;
};

}  // namespace tof::widgets
