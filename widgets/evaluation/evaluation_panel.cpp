#include "widgets/evaluation/evaluation_panel.h"

#include <QComboBox>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>

namespace tof::widgets {
namespace {

QString percent(double v) { return std::isfinite(v) ? QString::number(100 * v, 'f', 1) + " %" : QStringLiteral("-"); }
QString points(double a, double b) {
  return std::isfinite(a) && std::isfinite(b) ? QString("%1%2").arg(b >= a ? "+" : "").arg(100 * (b - a), 0, 'f', 1) : QStringLiteral("-");
}

}  // namespace

EvaluationPanel::EvaluationPanel(QWidget* parent) : QWidget(parent) {
  a_ = new QComboBox(this);
  a_->setObjectName("evaluationModelA");
  b_ = new QComboBox(this);
  b_->setObjectName("evaluationModelB");
  run_ = new QPushButton(tr("Evaluate"), this);
  run_->setObjectName("evaluate");
  run_->setToolTip(tr("Predict every frame with ground truth that has no painted labels with both models and compare"));
  note_ = new QLabel(tr("Choose two models of the project and evaluate them on its ground truth."), this);
  note_->setWordWrap(true);
  figures_ = new QTableWidget(0, 3, this);
  figures_->setObjectName("evaluationFigures");
  figures_->setHorizontalHeaderLabels({tr("Model A"), tr("Model B"), tr("B - A")});
  figures_->horizontalHeaderItem(2)->setToolTip(tr("Model B's figure minus model A's, in percentage points"));
  // As wide as the figures and their headers (German's are longer), the last column taking what
  // is left: a narrow panel scrolls rather than cutting a header.
  figures_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  figures_->horizontalHeader()->setStretchLastSection(true);
  figures_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  confusionA_ = new QTableWidget(this);
  confusionB_ = new QTableWidget(this);
  for (QTableWidget* t : {confusionA_, confusionB_}) {
    t->setEditTriggers(QAbstractItemView::NoEditTriggers);
    t->setToolTip(tr("Confusion matrix: rows are the true class, columns the predicted one, in % of the row"));
    t->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  }
  auto* choose = new QHBoxLayout;
  choose->addWidget(new QLabel(tr("A"), this));
  choose->addWidget(a_, 1);
  choose->addWidget(new QLabel(tr("B"), this));
  choose->addWidget(b_, 1);
  choose->addWidget(run_);
  auto* matrices = new QGridLayout;
  matrices->addWidget(new QLabel(tr("Confusion of A (true rows, predicted columns)"), this), 0, 0);
  matrices->addWidget(new QLabel(tr("Confusion of B"), this), 0, 1);
  matrices->addWidget(confusionA_, 1, 0);
  matrices->addWidget(confusionB_, 1, 1);
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(choose);
  layout->addWidget(note_);
  auto* body = new QHBoxLayout;
  body->addWidget(figures_, 2);
  body->addLayout(matrices, 3);
  layout->addLayout(body, 1);
  connect(run_, &QPushButton::clicked, this, [this] { Q_EMIT evaluateRequested(modelA(), modelB()); });
}

EvaluationPanel::~EvaluationPanel() = default;

void EvaluationPanel::setModels(const QStringList& names, int a, int b) {
  for (QComboBox* c : {a_, b_}) {
    c->clear();
    c->addItems(names);
  }
  a_->setCurrentIndex(a);
  b_->setCurrentIndex(b);
  run_->setEnabled(!names.isEmpty());
  if (names.isEmpty()) note_->setText(tr("Train a forest first: the project keeps every model it trains."));
}

int EvaluationPanel::modelA() const { return a_->currentIndex(); }
int EvaluationPanel::modelB() const { return b_->currentIndex(); }

void EvaluationPanel::showMessage(const QString& text) { note_->setText(text); }

void EvaluationPanel::fillConfusion(QTableWidget* t, const evaluation::ConfusionMatrix& m) {
  const int n = m.size();
  t->clear();
  t->setRowCount(n);
  t->setColumnCount(n);
  QStringList names;
  for (const auto& c : m.classes().classes()) names << QString::fromStdString(c.name);
  t->setHorizontalHeaderLabels(names);
  t->setVerticalHeaderLabels(names);
  for (int r = 0; r < n; ++r) {
    long row = 0;
    for (int c = 0; c < n; ++c) row += m.at(r, c);
    for (int c = 0; c < n; ++c) {
      const double f = row ? static_cast<double>(m.at(r, c)) / static_cast<double>(row) : NAN;
      auto* item = new QTableWidgetItem(std::isfinite(f) ? QString::number(100 * f, 'f', 1) : QStringLiteral("-"));
      item->setToolTip(tr("%1 pixels").arg(m.at(r, c)));
      if (std::isfinite(f)) item->setBackground(QColor::fromHsvF(r == c ? 0.33 : 0.0, std::min(1.0, f), 1.0));
      t->setItem(r, c, item);
    }
  }
}

void EvaluationPanel::showResults(const evaluation::ConfusionMatrix& a, const evaluation::ConfusionMatrix* b, const QString& note) {
  const evaluation::Metrics ma = evaluation::computeMetrics(a);
  const evaluation::Metrics mb = b ? evaluation::computeMetrics(*b) : evaluation::Metrics{};
  struct Row {
    QString name;
    double a, b;
  };
  std::vector<Row> rows = {
      {tr("Global accuracy"), ma.globalAccuracy, mb.globalAccuracy},
      {tr("Class-average accuracy"), ma.averageAccuracy, mb.averageAccuracy},
      {tr("Global accuracy without background"), ma.globalAccuracyNoBackground, mb.globalAccuracyNoBackground},
      {tr("Class-average accuracy without background"), ma.averageAccuracyNoBackground, mb.averageAccuracyNoBackground},
      {tr("Mean IoU"), ma.meanIou, mb.meanIou},
  };
  const auto& classes = a.classes().classes();
  for (size_t c = 0; c < classes.size(); ++c) {
    const double bAcc = b && c < mb.classAccuracy.size() ? mb.classAccuracy[c] : NAN;
    const double bIou = b && c < mb.iou.size() ? mb.iou[c] : NAN;
    rows.push_back({tr("%1: accuracy").arg(QString::fromStdString(classes[c].name)), ma.classAccuracy[c], bAcc});
    rows.push_back({tr("%1: IoU").arg(QString::fromStdString(classes[c].name)), ma.iou[c], bIou});
  }
  figures_->setRowCount(static_cast<int>(rows.size()));
  QStringList names;
  for (size_t r = 0; r < rows.size(); ++r) {
    names << rows[r].name;
    figures_->setItem(static_cast<int>(r), 0, new QTableWidgetItem(percent(rows[r].a)));
    figures_->setItem(static_cast<int>(r), 1, new QTableWidgetItem(b ? percent(rows[r].b) : QString()));
    figures_->setItem(static_cast<int>(r), 2, new QTableWidgetItem(b ? points(rows[r].a, rows[r].b) : QString()));
  }
  figures_->setVerticalHeaderLabels(names);
  fillConfusion(confusionA_, a);
  if (b)
    fillConfusion(confusionB_, *b);
  else
    confusionB_->clear();
  note_->setText(note);
}

}  // namespace tof::widgets
