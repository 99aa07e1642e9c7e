// EvaluationPanel: showResults() fills the figures (the four accuracies, mean IoU, then each
// class's accuracy and IoU) for one model or two with the difference in points, and each
// model's confusion matrix in % of the true row; Evaluate asks for the two chosen models.
#include <QComboBox>
#include <QHeaderView>
#include <QPushButton>
#include <QSignalSpy>
#include <QTableWidget>
#include <QtTest/QtTest>

#include "widgets/evaluation/evaluation_panel.h"

using tof::evaluation::ConfusionMatrix;
using tof::widgets::EvaluationPanel;

namespace {

tof::labels::ClassTable classes() {
  tof::labels::ClassTable t;
  t.add("background", {40, 40, 40});
  t.add("cup", {230, 160, 30});
  return t;
}

/// Background: 90 right, 10 taken for cup; cup: 30 right, 10 taken for background.
ConfusionMatrix modelA() {
  ConfusionMatrix m(classes());
  m.add(0, 0, 90);
  m.add(0, 1, 10);
  m.add(1, 1, 30);
  m.add(1, 0, 10);
  return m;
}

/// Everything right.
ConfusionMatrix modelB() {
  ConfusionMatrix m(classes());
  m.add(0, 0, 100);
  m.add(1, 1, 40);
  return m;
}

QString cell(const QTableWidget* t, int row, int column) { return t->item(row, column) ? t->item(row, column)->text() : QString(); }

}  // namespace

class EvaluationPanelTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void oneModelFillsItsColumnAndMatrix() {
    EvaluationPanel p;
    p.showResults(modelA(), nullptr, "3 frames, 140 pixels");
    const QTableWidget* f = p.figures();
    QCOMPARE(f->rowCount(), 5 + 2 * 2);
    QCOMPARE(f->verticalHeaderItem(0)->text(), QString("Global accuracy"));
    QCOMPARE(cell(f, 0, 0), QString("85.7 %"));  // 120 of 140
    QCOMPARE(cell(f, 1, 0), QString("82.5 %"));  // (90 % + 75 %) / 2
    QCOMPARE(cell(f, 2, 0), QString("75.0 %"));  // cup alone
    QCOMPARE(f->verticalHeaderItem(7)->text(), QString("cup: accuracy"));
    QCOMPARE(cell(f, 7, 0), QString("75.0 %"));
    QCOMPARE(f->verticalHeaderItem(8)->text(), QString("cup: IoU"));
    QCOMPARE(cell(f, 8, 0), QString("60.0 %"));  // 30 / (30 + 10 + 10)
    QCOMPARE(cell(f, 0, 1), QString());  // no model B
    QCOMPARE(cell(f, 0, 2), QString());
    const QTableWidget* a = p.confusion(0);
    QCOMPARE(a->rowCount(), 2);
    QCOMPARE(a->columnCount(), 2);
    QCOMPARE(a->horizontalHeaderItem(1)->text(), QString("cup"));
    QCOMPARE(cell(a, 0, 0), QString("90.0"));
    QCOMPARE(cell(a, 0, 1), QString("10.0"));
    QCOMPARE(cell(a, 1, 0), QString("25.0"));
    QCOMPARE(a->item(1, 0)->toolTip(), QString("10 pixels"));
    QCOMPARE(p.confusion(1)->rowCount(), 0);
  }

  void twoModelsShowTheDifferenceInPoints() {
    EvaluationPanel p;
    const ConfusionMatrix b = modelB();
    p.showResults(modelA(), &b, "both");
    const QTableWidget* f = p.figures();
    QCOMPARE(cell(f, 0, 1), QString("100.0 %"));
    QCOMPARE(cell(f, 0, 2), QString("+14.3"));
    QCOMPARE(cell(f, 8, 2), QString("+40.0"));
    QCOMPARE(cell(p.confusion(1), 1, 1), QString("100.0"));
    QCOMPARE(cell(p.confusion(1), 1, 0), QString("0.0"));
    // B then A: the difference is negative.
    const ConfusionMatrix a = modelA();
    p.showResults(modelB(), &a, "swapped");
    QCOMPARE(cell(p.figures(), 0, 2), QString("-14.3"));
  }

  void aClassWithoutTruthShowsADash() {
    tof::labels::ClassTable t = classes();
    t.add("apple", {40, 200, 60});
    ConfusionMatrix m(t);
    m.add(0, 0, 10);
    m.add(1, 1, 10);
    EvaluationPanel p;
    p.showResults(m, nullptr, {});
    QCOMPARE(p.figures()->rowCount(), 5 + 2 * 3);
    QCOMPARE(cell(p.figures(), 9, 0), QString("-"));  // apple: accuracy
    QCOMPARE(cell(p.confusion(0), 2, 0), QString("-"));
  }

  void evaluateAsksForTheChosenModels() {
    EvaluationPanel p;
    auto* run = p.findChild<QPushButton*>("evaluate");
    QVERIFY(run);
    p.setModels({}, -1, -1);
    QVERIFY(!run->isEnabled());  // nothing to evaluate before a model is trained
    p.setModels({"model 1", "model 2", "model 3"}, 0, 2);
    QVERIFY(run->isEnabled());
    QSignalSpy requested(&p, &EvaluationPanel::evaluateRequested);
    p.findChild<QComboBox*>("evaluationModelA")->setCurrentIndex(1);
    run->click();
    QCOMPARE(requested.count(), 1);
    QCOMPARE(requested[0][0].toInt(), 1);
    QCOMPARE(requested[0][1].toInt(), 2);
  }
};

QTEST_MAIN(EvaluationPanelTest)
#include "evaluation_panel_test.moc"
