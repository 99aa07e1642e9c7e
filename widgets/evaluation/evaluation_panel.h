#pragma once
// The evaluation view: two of the project's models side by side on frames with ground truth
// that no label was painted on (so not trained on): global and class-average accuracy with and
// without background, mean IoU, per-class accuracy and IoU, and each model's confusion matrix.
#include <QWidget>
#include <memory>

#include "core/evaluation/metrics.h"

class QComboBox;
class QLabel;
class QPushButton;
class QTableWidget;

namespace tof::widgets {

class EvaluationPanel : public QWidget {
  Q_OBJECT

 public:
  explicit EvaluationPanel(QWidget* parent = nullptr);
  ~EvaluationPanel() override;

  /// The models to choose from (the project's history, newest last); `a` and `b` preselected.
  void setModels(const QStringList& names, int a, int b);
  int modelA() const;
  int modelB() const;
  /// Shows the two results (`b` may be null: one model alone) with a line on the frames used.
  void showResults(const evaluation::ConfusionMatrix& a, const evaluation::ConfusionMatrix* b, const QString& note);
  void showMessage(const QString& text);
  QTableWidget* figures() const { return figures_; }
  QTableWidget* confusion(int model) const { return model == 0 ? confusionA_ : confusionB_; }

 Q_SIGNALS:
  void evaluateRequested(int modelA, int modelB);

 private:
  void fillConfusion(QTableWidget* t, const evaluation::ConfusionMatrix& m);

  QComboBox *a_, *b_;
  QPushButton* run_;
  QLabel* note_;
  QTableWidget *figures_, *confusionA_, *confusionB_;
};

}  // namespace tof::widgets
