// ClassifierComparison (widgets/objects/classifier_comparison): on a synthetic object-views
// recording made here (28 frames: 7 categories x 4 instances; no data file), a click on Run
// computes the table in the background (progress shown, the GUI thread never waits); every cell's
// accuracy and class average equal core's crossValidateViews for the same views and settings; a
// click on a cell shows its confusion matrix (row totals = the class's test views, diagonal = its
// correct views) and the k-NN's kept / dropped descriptors; Stop cancels and keeps the previous
// table; a missing source is named. The UW sample (../shared/data/washington_rgbd_samples/
// rgbd-uncropped-dataset, skipped when absent) with every default set. Screenshots under
// TOF_SCREENSHOT_DIR.
#include <QBarSet>
#include <QChart>
#include <QChartView>
#include <QComboBox>
#include <QFileInfo>
#include <QDir>
#include <QLineEdit>
#include <QPushButton>
#include <QSignalSpy>
#include <QStackedBarSeries>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QtTest/QtTest>

#include "core/io/recording.h"
#include "core/objects/feature_reliability.h"
#include "core/objects/labelled_views.h"
#include "core/objects/object_model_file.h"
#include "core/objects/object_crossval.h"
#include "core/synth/generator.h"
#include "widgets/objects/classifier_comparison.h"
#include "widgets/common/task_runner.h"
#include "tests/support/timeouts.h"

using tof::widgets::ClassifierComparison;
namespace ob = tof::objects;

namespace {

QString screenshotDir() {
#ifdef TOF_SCREENSHOT_DIR
  return QStringLiteral(TOF_SCREENSHOT_DIR);
#else
  return QDir::temp().filePath("screenshots");
#endif
}

void saveShot(QWidget* w, const QString& name) {
  // The chart's scene and the labels' layout settle in the event loop (posted events, no time):
  // the screenshot is for a person, nothing is checked on it.
  QCoreApplication::processEvents();
  QCoreApplication::processEvents();
  QDir().mkpath(screenshotDir());
  w->grab().save(QDir(screenshotDir()).filePath(name));
}

/// Clicks the centre of cell (row, column) of a table, as a user does.
void clickCell(QTableWidget* t, int row, int column) {
  const QRect r = t->visualItemRect(t->item(row, column));
  QTest::mouseClick(t->viewport(), Qt::LeftButton, {}, r.center());
}

/// The chart's kept / dropped bars, null when it shows none.
QStackedBarSeries* reliabilitySeries(const ClassifierComparison& w) {
  for (QAbstractSeries* s : w.reliabilityChart()->chart()->series())
    if (s->objectName() == "reliabilitySeries") return qobject_cast<QStackedBarSeries*>(s);
  return nullptr;
}

}  // namespace

class ClassifierComparisonTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    views_ = dir_.filePath("views");
    tof::synth::SynthSettings s;
    s.kind = tof::synth::SceneKind::ObjectViews;
    s.frames = 28;
    s.seed = 4;
    tof::synth::writeSyntheticRecording(s, views_.toStdString());
  }

  void runShowsCoresTableAndACellsConfusion() {
    ClassifierComparison w;
    w.resize(1280, 760);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.findChild<QLineEdit*>("comparisonSource")->setText(views_);
    w.setFolds(4);
    w.setCheckedSets({"HOD", "3D", "SH", "SCESH"});
    QSignalSpy finished(&w, &ClassifierComparison::finished);
    auto* run = w.findChild<QPushButton*>("comparisonRun");
    QTest::mouseClick(run, Qt::LeftButton);
    QVERIFY(w.isRunning());
    QCOMPARE(run->text(), QString("Stop"));
    QVERIFY(finished.wait(tof::test::scaledMs(120000)));
    QVERIFY2(finished.last().at(0).toBool(), qPrintable(finished.last().at(1).toString()));
    QCOMPARE(run->text(), QString("Run"));
    saveShot(&w, "classifier_comparison.png");

    // Core's numbers for the same views and settings.
    const auto views = ob::loadLabelledViews(views_.toStdString(), w.viewsOptions());
    QCOMPARE(views.size(), size_t(28));
    const ob::CrossvalSettings settings = w.crossvalSettings();
    QCOMPARE(settings.sets.size(), size_t(4));
    QCOMPARE(settings.classifiers.size(), size_t(2));
    const ob::CrossvalResult core = ob::crossValidateViews(views, {}, settings);
    QTableWidget* t = w.resultsTable();
    QCOMPARE(t->rowCount(), 4);
    QCOMPARE(t->columnCount(), 2);
    QCOMPARE(t->verticalHeaderItem(0)->text(), QString("HOD"));
    QCOMPARE(t->horizontalHeaderItem(0)->text(), QString("k-NN"));
    for (int s = 0; s < 4; ++s)
      for (int c = 0; c < 2; ++c) {
        const ob::CrossvalCell& cell = core.cell(static_cast<size_t>(s), static_cast<size_t>(c));
        QCOMPARE(t->item(s, c)->data(ClassifierComparison::kAccuracyRole).toDouble(), cell.accuracy);
        QCOMPARE(t->item(s, c)->data(ClassifierComparison::kClassAverageRole).toDouble(), cell.classAverage);
        QVERIFY(t->item(s, c)->text().startsWith(QString::number(100 * cell.accuracy, 'f', 1)));
      }

    // A click on the SH / k-NN cell: its confusion matrix and its descriptors.
    clickCell(t, 2, 0);
    QCOMPARE(w.shownSet(), 2);
    QCOMPARE(w.shownClassifier(), 0);
    const ob::CrossvalCell& sh = core.cell(2, 0);
    QTableWidget* m = w.confusionTable();
    QCOMPARE(m->rowCount(), 7);
    QCOMPARE(m->columnCount(), 7);
    int total = 0, diagonal = 0;
    for (int r = 0; r < 7; ++r) {
      int row = 0;
      for (int p = 0; p < 7; ++p) row += m->item(r, p)->data(Qt::UserRole).toInt();
      QCOMPARE(row + 0, sh.perClassTotal[static_cast<size_t>(r)]);  // no view undecided here
      diagonal += m->item(r, r)->data(Qt::UserRole).toInt();
      total += row;
    }
    QCOMPARE(total, 28);
    QCOMPARE(diagonal, sh.correct);
    auto* series = reliabilitySeries(w);
    QVERIFY(series);
    QCOMPARE(series->barSets().size(), 2);
    QCOMPARE(series->barSets()[0]->count(), 2);  // hu, shape
    for (int k = 0; k < 2; ++k) {
      QCOMPARE(static_cast<int>(series->barSets()[0]->at(k)), sh.keptOfKind(static_cast<size_t>(k)));
      QCOMPARE(static_cast<int>(series->barSets()[1]->at(k)), sh.droppedPerKind[static_cast<size_t>(k)]);
    }
    saveShot(&w, "classifier_comparison_cell.png");

    // The forest's cell: the matrix follows, the chart says the forest drops nothing.
    clickCell(t, 3, 1);
    QCOMPARE(w.shownSet(), 3);
    QVERIFY(!reliabilitySeries(w));
    int forestDiagonal = 0;
    for (int r = 0; r < 7; ++r) forestDiagonal += w.confusionTable()->item(r, r)->data(Qt::UserRole).toInt();
    QCOMPARE(forestDiagonal, core.cell(3, 1).correct);
  }

  void reliabilityOverARecordingCountsEveryObject() {
    // A k-NN model file trained on the views' truth masks, then its own recording classified.
    const auto labelled = ob::loadLabelledViews(views_.toStdString(), {});
    ob::ObjectModel m{ob::ObjectClassifier::trainKnn(
                          ob::describeObjects(labelled, {ob::DescriptorKind::HistogramOfDepth, ob::DescriptorKind::HuMoments}, {}, nullptr, 1), {}),
                      {}};
    const QString model = dir_.filePath("knn.json");
    ob::writeObjectModel(m, model.toStdString());
    ClassifierComparison w;
    w.resize(1280, 760);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.setReliabilityInputs(model, views_);
    QSignalSpy finished(&w, &ClassifierComparison::reliabilityFinished);
    QTest::mouseClick(w.findChild<QPushButton*>("comparisonReliabilityRun"), Qt::LeftButton);
    QVERIFY(finished.wait(tof::test::scaledMs(60000)));
    QVERIFY2(finished.last().at(0).toBool(), qPrintable(finished.last().at(1).toString()));
    const ob::FeatureReliability core = ob::featureReliability(m.classifier, tof::io::RecordingReader(views_.toStdString()), {});
    QVERIFY(w.reliability());
    QCOMPARE(w.reliability()->predictions, core.predictions);
    QVERIFY(core.predictions >= 28);
    auto* series = reliabilitySeries(w);
    QVERIFY(series);
    QCOMPARE(series->barSets()[0]->count(), 2);
    for (int k = 0; k < 2; ++k) {
      QCOMPARE(static_cast<int>(series->barSets()[0]->at(k)), core.kept[static_cast<size_t>(k)]);
      QCOMPARE(static_cast<int>(series->barSets()[1]->at(k)), core.dropped[static_cast<size_t>(k)]);
    }
    saveShot(&w, "classifier_comparison_reliability.png");
    // A model file that is not there: named.
    w.setReliabilityInputs(dir_.filePath("none.json"), views_);
    QVERIFY(w.runReliability());
    QVERIFY(finished.wait(tof::test::scaledMs(30000)));
    QCOMPARE(finished.last().at(0).toBool(), false);
    QVERIFY2(w.statusText().contains("none.json"), qPrintable(w.statusText()));
  }

  void reliabilityWithoutAModelFileLearnsAKnnFromTheViews() {
    // No model file: a k-NN learnt from every view of the source on the set of the cell clicked
    // (SH: Hu moments and shape measures), the same counts as core's with that k-NN.
    ClassifierComparison w;
    w.resize(1280, 760);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.setSource(views_);
    w.setFolds(2);
    w.setCheckedSets({"HOD", "SH"});
    w.setClassifiers(true, false);
    w.setReliabilityInputs(QString(), views_);
    QSignalSpy ran(&w, &ClassifierComparison::finished);
    QVERIFY(w.run());
    QVERIFY(ran.wait(tof::test::scaledMs(120000)));
    QVERIFY(ran.last().at(0).toBool());
    QTest::mouseClick(w.resultsTable()->viewport(), Qt::LeftButton, {},
                      w.resultsTable()->visualItemRect(w.resultsTable()->item(1, 0)).center());
    QCOMPARE(w.shownSet(), 1);
    QSignalSpy finished(&w, &ClassifierComparison::reliabilityFinished);
    QTest::mouseClick(w.findChild<QPushButton*>("comparisonReliabilityRun"), Qt::LeftButton);
    QVERIFY(finished.wait(tof::test::scaledMs(60000)));
    QVERIFY2(finished.last().at(0).toBool(), qPrintable(finished.last().at(1).toString()));
    const auto labelled = ob::loadLabelledViews(views_.toStdString(), w.viewsOptions());
    const auto kinds = ob::parseDescriptorSets("SH=hu,shape").front().kinds;
    const ob::ObjectClassifier knn =
        ob::ObjectClassifier::trainKnn(ob::describeObjects(labelled, kinds, {}, nullptr, w.crossvalSettings().seed), w.crossvalSettings().knn);
    const ob::FeatureReliability core = ob::featureReliability(knn, tof::io::RecordingReader(views_.toStdString()), {});
    QVERIFY(w.reliability());
    QCOMPARE(w.reliability()->kinds, kinds);
    QCOMPARE(w.reliability()->predictions, core.predictions);
    QCOMPARE(w.reliability()->kept, core.kept);
    QCOMPARE(w.reliability()->dropped, core.dropped);
    QVERIFY2(w.statusText().contains(QString("k-NN on SH learnt from %1 view(s)").arg(labelled.size())), qPrintable(w.statusText()));
    // No views to learn from either: said, nothing started.
    w.setSource(QString());
    QVERIFY(!w.runReliability());
    QVERIFY2(w.statusText().contains("k-NN object model"), qPrintable(w.statusText()));
  }

  void uwSampleTableWithDefaultSets() {
    // ../shared/data/washington_rgbd_samples/rgbd-uncropped-dataset (UW RGB-D Object frames, one
    // instance per class: folds by view), every default set and both classifiers.
    const QString uw = QStringLiteral(TOF_SOURCE_DIR "/../shared/data/washington_rgbd_samples/rgbd-uncropped-dataset");
    if (!QFileInfo::exists(uw)) QSKIP("needs ../shared/data/washington_rgbd_samples/rgbd-uncropped-dataset (absent here)");
    ClassifierComparison w;
    w.resize(1280, 760);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.setSource(uw);
    auto* grouping = w.findChild<QComboBox*>("comparisonGrouping");
    grouping->setCurrentIndex(grouping->findData("view"));
    QSignalSpy finished(&w, &ClassifierComparison::finished);
    QVERIFY(w.run());
    QVERIFY(finished.wait(tof::test::scaledMs(300000)));
    QVERIFY2(finished.last().at(0).toBool(), qPrintable(finished.last().at(1).toString()));
    const ob::CrossvalSettings settings = w.crossvalSettings();
    QCOMPARE(settings.sets.size(), ob::defaultDescriptorSets().size());
    const ob::CrossvalResult core = ob::crossValidateViews(ob::loadLabelledViews(uw.toStdString(), w.viewsOptions()), {}, settings);
    for (size_t s = 0; s < core.sets.size(); ++s)
      for (size_t c = 0; c < core.classifiers.size(); ++c)
        QCOMPARE(w.resultsTable()->item(static_cast<int>(s), static_cast<int>(c))->data(ClassifierComparison::kAccuracyRole).toDouble(),
                 core.cell(s, c).accuracy);
    saveShot(&w, "classifier_comparison_uw.png");
  }

  void stopKeepsThePreviousTable() {
    ClassifierComparison w;
    w.show();
    w.setSource(views_);
    w.setFolds(3);
    w.setCheckedSets({"HOD"});
    w.setClassifiers(true, false);
    QSignalSpy finished(&w, &ClassifierComparison::finished);
    QVERIFY(w.run());
    QVERIFY(finished.wait(tof::test::scaledMs(60000)));
    QVERIFY(finished.last().at(0).toBool());
    const double before = w.resultsTable()->item(0, 0)->data(ClassifierComparison::kAccuracyRole).toDouble();
    w.setCheckedSets({"HOD", "SD", "3D", "2D", "ALL001"});
    QVERIFY(w.run());
    QVERIFY2(!w.run(), "one run at a time");
    QTest::mouseClick(w.findChild<QPushButton*>("comparisonRun"), Qt::LeftButton);  // Stop
    QVERIFY(finished.wait(tof::test::scaledMs(60000)));
    QCOMPARE(finished.last().at(0).toBool(), false);
    QVERIFY(w.statusText().startsWith("Stopped"));
    QCOMPARE(w.resultsTable()->rowCount(), 1);
    QCOMPARE(w.resultsTable()->item(0, 0)->data(ClassifierComparison::kAccuracyRole).toDouble(), before);
  }

  void badSourcesAreNamed() {
    ClassifierComparison w;
    QVERIFY(!w.run());
    QVERIFY(w.statusText().contains("labelled views"));
    const QString missing = dir_.filePath("no-such-views");
    w.setSource(missing);
    QSignalSpy finished(&w, &ClassifierComparison::finished);
    QVERIFY(w.run());
    QVERIFY(finished.wait(tof::test::scaledMs(30000)));
    QCOMPARE(finished.last().at(0).toBool(), false);
    QVERIFY2(w.statusText().contains(missing), qPrintable(w.statusText()));
    w.setSource(views_);
    w.setCheckedSets({});
    QVERIFY(!w.run());
    QVERIFY(w.statusText().contains("descriptor set"));
  }

 private:
  QTemporaryDir dir_;
  QString views_;
};

QTEST_MAIN(ClassifierComparisonTest)
#include "classifier_comparison_test.moc"
