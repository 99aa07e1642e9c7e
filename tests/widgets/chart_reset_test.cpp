// clearChart (widgets/common/chart_reset.h): a chart emptied before it is redrawn deletes its
// series and its axes. QChart::removeAxis only hands an axis back, so the panels that redraw a
// chart (calibration errors, classifier comparison, sweeps, model info) leaked an axis pair per
// redraw until LeakSanitizer found it in the GUI tests (docs/reliability.md).
#include <QBarCategoryAxis>
#include <QBarSeries>
#include <QBarSet>
#include <QChart>
#include <QPointer>
#include <QValueAxis>
#include <QtTest/QtTest>

#include "widgets/common/chart_reset.h"

class ChartResetTest : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void seriesAndAxesAreDeletedAndTheChartCanBeFilledAgain() {
    QChart chart;
    for (int redraw = 0; redraw < 3; ++redraw) {
      auto* series = new QBarSeries(&chart);
      auto* set = new QBarSet(QStringLiteral("used"));
      *set << 1.0 << 2.0;
      series->append(set);
      chart.addSeries(series);
      auto* x = new QBarCategoryAxis(&chart);
      x->append({QStringLiteral("0"), QStringLiteral("1")});
      auto* y = new QValueAxis(&chart);
      chart.addAxis(x, Qt::AlignBottom);
      chart.addAxis(y, Qt::AlignLeft);
      series->attachAxis(x);
      series->attachAxis(y);
      QCOMPARE(chart.axes().size(), 2);
      const QPointer<QAbstractAxis> px(x), py(y);
      const QPointer<QAbstractSeries> ps(series);
      tof::widgets::clearChart(&chart);
      QVERIFY(chart.series().isEmpty());
      QVERIFY(chart.axes().isEmpty());
      QVERIFY2(px.isNull() && py.isNull(), "the removed axes must be deleted, not only handed back");
      QVERIFY(ps.isNull());
    }
  }
};

QTEST_MAIN(ChartResetTest)
#include "chart_reset_test.moc"
