// Tuning forests visually (issue 26 items 1, 2 and 4). Parameter sweeps, driven through the Sweep tab's
// buttons on the demo project (core/synth/demo_project, made here) with three of its tabletop
// frames painted with their ground truth: a sweep over two values of maximum depth trains two
// models, draws two points, keeps both in the project's history, and the better one wins on the
// held-out frames by the figures core computes on its own; a click on a point selects it, its
// setting goes into the Labels panel and its model into Evaluate Models. Also: two parameters draw
// a heat map whose cells select; a bad value is refused naming the parameter with nothing
// trained; a stopped sweep keeps its finished points and writes no half model; a recording
// without a project offers to hold out every n-th frame. And the decision path: hovering over a
// pixel shows each tree's node functions and leaf, ending in the class the prediction shows there.
// Screenshots land in the build tree.
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QLabel>
#include <QLineEdit>
#include <QLineSeries>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QRegularExpression>
#include <QScrollArea>
#include <QSignalSpy>
#include <QSpinBox>
#include <QStandardPaths>
#include <QTabWidget>
#include <QTableWidget>
#include <QChartView>
#include <QTemporaryDir>
#include <QtTest/QtTest>
#include <cmath>

#include "app/workbench/controllers/sweep_controller.h"
#include "app/workbench/main_window.h"
#include "core/evaluation/metrics.h"
#include "core/features/frame_features.h"
#include "core/forest/model_file.h"
#include "core/forest/pixel_forest.h"
#include "core/forest/sweep.h"
#include "core/io/recording.h"
#include "core/project/project.h"
#include "core/synth/demo_project.h"
#include "tests/app/gui_test_support.h"
#include "widgets/evaluation/evaluation_panel.h"
#include "widgets/forest/sweep_heat_map.h"
#include "widgets/forest/sweep_panel.h"
#include "widgets/labelling/label_panel.h"
#include "tests/support/timeouts.h"

using tof::test::screenshotPath;
using tof::workbench::MainWindow;
using tof::workbench::SweepController;

namespace {

constexpr int kPainted[] = {0, 7, 14};  // tabletop frames painted with their ground truth

int modelFiles(const QString& project) { return static_cast<int>(QDir(project + "/models").entryList({"*.tofforest"}, QDir::Files).size()); }

}  // namespace

class TuningTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void initTestCase();
  void twoDepthsTrainTwoModelsAndTheBetterWinsOnHeldOutFrames();
  void clickingAPointSelectsItsSettingAndShowsItsModel();
  void twoParametersDrawAHeatMapWhoseCellsSelect();
  void aBadValueIsRefusedNamingTheParameter();
  void aStoppedSweepKeepsItsFinishedPoints();
  void hoveringAPixelShowsItsDecisionPath();
  void aRecordingAloneIsOfferedAHoldOut();
  void cleanupTestCase();

 private:
  /// Runs the panel's Run button and waits for the sweep to end; its `ok`.
  bool runAndWait(int timeoutMs = 240000) {
    QSignalSpy done(window_->sweep(), &SweepController::finished);
    QTest::mouseClick(window_->findChild<QPushButton*>("sweepRun"), Qt::LeftButton);
    if (done.isEmpty() && !done.wait(timeoutMs)) return false;
    return done.takeFirst().at(0).toBool();
  }
  void setSpin(const char* name, int v) {
    auto* s = window_->labelPanel()->findChild<QSpinBox*>(name);
    QVERIFY2(s, name);
    s->setValue(v);
  }
  void ensureSwept();
  QTemporaryDir dir_;
  QString project_;
  MainWindow* window_ = nullptr;
  int best_ = -1;
};

void TuningTest::initTestCase() {
  QStandardPaths::setTestModeEnabled(true);
  tof::test::usePrivateSettings();  // every function a process of its own, two at a time
  qApp->setProperty("tof_no_dialogs", true);
  QVERIFY(dir_.isValid());
  project_ = dir_.filePath("demo");
  tof::test::copyTestDemo(project_);  // the run's demo (CTest fixture workbench_gui_demo), if there is one
  tof::synth::ensureDemoProject(project_.toStdString());
  // "Painted": three frames of the tabletop recording labelled with their ground truth; its other
  // 17 and the calibration recording's 12 are the frames nobody painted that the sweep evaluates on.
  const tof::project::Project p = tof::project::loadProject(project_.toStdString());
  const tof::io::RecordingReader reader(p.recordingPath(p.recordings[0]));
  for (int f : kPainted) tof::project::saveLabels(p, p.recordings[0].id, f, reader.readFrame(f).groundTruth);

  window_ = new MainWindow();
  window_->resize(1400, 900);
  window_->show();
  QVERIFY(QTest::qWaitForWindowExposed(window_));
  QSignalSpy shown(window_, &MainWindow::frameShown);
  QVERIFY2(window_->openPath(project_), qPrintable(window_->lastError()));
  if (shown.isEmpty()) QVERIFY(shown.wait(tof::test::scaledMs(60000)));
  // A small, quick forest: the sweep's points differ by the swept parameter only.
  window_->openLabelling();
  setSpin("forestTrees", 3);
  setSpin("forestCandidates", 60);
  setSpin("forestPool", 200);
  window_->openSweep();
  QVERIFY(window_->sweepPanel() && window_->sweepPanel()->isVisible());
}

void TuningTest::twoDepthsTrainTwoModelsAndTheBetterWinsOnHeldOutFrames() {
  auto* panel = window_->sweepPanel();
  panel->setAxis(0, "max-depth", "1,10");
  panel->setAxis(1, {}, {});
  panel->setHoldOutEvery(0);
  const int historyBefore = window_->modelHistorySize();
  QVERIFY2(runAndWait(), qPrintable(window_->findChild<QLabel*>("sweepMessage")->text()));
  QCOMPARE(panel->pointCount(), 2);
  // Two points drawn on each accuracy line, in order of depth.
  const auto lines = panel->accuracyChart()->chart()->series();
  QVERIFY(lines.size() >= 3);
  auto* classAverage = qobject_cast<QLineSeries*>(lines.front());
  QVERIFY(classAverage);
  QCOMPARE(classAverage->count(), 2);
  QCOMPARE(classAverage->at(0).x(), 1.0);
  QCOMPARE(classAverage->at(1).x(), 10.0);
  QCOMPARE(panel->table()->rowCount(), 2);
  // One parameter axis and one accuracy axis (redrawn as points arrive, never stacked up).
  QCOMPARE(panel->accuracyChart()->chart()->axes().size(), 2);
  QCOMPARE(panel->timeChart()->chart()->axes().size(), 3);
  // Both models kept in the project's history (and on disk, whole).
  QCOMPARE(window_->modelHistorySize(), historyBefore + 2);
  QTRY_COMPARE_WITH_TIMEOUT(modelFiles(project_), window_->modelHistorySize(), tof::test::scaledMs(10000));
  // The better one: depth 10 over depth 1 (a one-split tree cannot tell five classes apart).
  const tof::forest::SweepPoint* shallow = panel->point(0);
  const tof::forest::SweepPoint* deep = panel->point(1);
  QVERIFY(shallow && deep);
  QCOMPARE(panel->bestPoint(), 1);
  QVERIFY2(deep->metrics.averageAccuracy > shallow->metrics.averageAccuracy + 0.05,
           qPrintable(QString("depth 10: %1, depth 1: %2").arg(deep->metrics.averageAccuracy).arg(shallow->metrics.averageAccuracy)));
  // The figures are the held-out frames' by core's own evaluation of the kept model file: every
  // ground-truth frame of the project nobody painted (17 of the tabletop recording, the 12 of the
  // calibration recording, whose background counts), none of the painted ones.
  const tof::project::Project p = tof::project::loadProject(project_.toStdString());
  const tof::forest::PixelModel model = tof::forest::readPixelModel(deep->modelFile);
  QCOMPARE(model.forest.trees().size(), size_t(3));
  tof::evaluation::ConfusionMatrix cm(model.classes);
  int heldOut = 0;
  for (const auto& r : p.recordings) {
    const tof::io::RecordingReader reader(p.recordingPath(r));
    for (int i = 0; i < reader.frameCount(); ++i) {
      if (tof::project::hasLabels(p, r.id, i)) continue;
      const tof::io::Frame f = reader.readFrame(i);
      cm.add(f.groundTruth, tof::forest::predictFrame(model, tof::features::prepareFrame(f, reader.rig(), tof::forest::predictionSpec(model), model.preprocess)).label);
      ++heldOut;
    }
  }
  QCOMPARE(heldOut, 29);
  const auto m = tof::evaluation::computeMetrics(cm);
  QVERIFY2(std::abs(m.averageAccuracy - deep->metrics.averageAccuracy) < 1e-9,
           qPrintable(QString("core %1, sweep %2").arg(m.averageAccuracy).arg(deep->metrics.averageAccuracy)));
  QVERIFY2(std::abs(m.meanIou - deep->metrics.meanIou) < 1e-9, qPrintable(QString("core %1, sweep %2").arg(m.meanIou).arg(deep->metrics.meanIou)));
  QVERIFY(window_->findChild<QLabel*>("sweepProgress")->text().contains("best class average"));
  QVERIFY2(window_->findChild<QLabel*>("sweepProgress")->text().contains("evaluated on 29 held-out frame"),
           qPrintable(window_->findChild<QLabel*>("sweepProgress")->text()));
  best_ = 1;
  window_->workspaces()->switchTo(tof::workbench::Workspace::EvaluateAndTune);
  window_->openSweep();
  QVERIFY(window_->saveScreenshot(screenshotPath("sweep_one_parameter.png")));
}

void TuningTest::ensureSwept() {
  // Each function runs as a process of its own: one that needs a sweep's points and models first
  // runs the first function's sweep in this process, the same two depths on the same frames. Not
  // its checks: those are that function's own entry (tuning_gui_twoDepths...), and re-evaluating
  // the 29 held-out frames with core was a sixth of each of these three entries' time.
  if (best_ >= 0) return;
  auto* panel = window_->sweepPanel();
  panel->setAxis(0, "max-depth", "1,10");
  panel->setAxis(1, {}, {});
  panel->setHoldOutEvery(0);
  QVERIFY2(runAndWait(), qPrintable(window_->findChild<QLabel*>("sweepMessage")->text()));
  QCOMPARE(panel->pointCount(), 2);
  QCOMPARE(panel->bestPoint(), 1);  // depth 10 over depth 1, as the first function asserts
  best_ = 1;
  window_->workspaces()->switchTo(tof::workbench::Workspace::EvaluateAndTune);
  window_->openSweep();
}

void TuningTest::clickingAPointSelectsItsSettingAndShowsItsModel() {
  ensureSwept();
  if (QTest::currentTestFailed()) return;
  QVERIFY2(best_ >= 0, "needs the first sweep");
  auto* panel = window_->sweepPanel();
  QSignalSpy selected(panel, &tof::widgets::SweepPanel::pointSelected);
  setSpin("forestDepth", 4);  // the click below puts the point's 10 there
  // A click on the drawn point (not on the table): where the chart draws depth 10's class average.
  const QPoint at = panel->pointPosition(best_);
  QVERIFY(at.x() >= 0);
  QTest::mouseClick(panel->accuracyChart()->viewport(), Qt::LeftButton, {}, at);
  QCOMPARE(selected.count(), 1);
  QCOMPARE(panel->selectedPoint(), best_);
  QVERIFY(window_->findChild<QLabel*>("sweepSelected")->text().startsWith("max-depth=10"));
  // Its setting went into the Labels panel, and its model into Evaluate Models' model A.
  QCOMPARE(window_->labelPanel()->forestSettings().maxDepth, 10);
  QCOMPARE(window_->labelPanel()->forestSettings().trees, 3);
  const int deepEntry = window_->modelHistorySize() - 1;  // the newest: depth 10 finished last
  QCOMPARE(window_->evaluationPanel()->modelA(), deepEntry);
  // A click on the other point: depth 1 for training now.
  QTest::mouseClick(panel->accuracyChart()->viewport(), Qt::LeftButton, {}, panel->pointPosition(0));
  QCOMPARE(panel->selectedPoint(), 0);
  QCOMPARE(window_->labelPanel()->forestSettings().maxDepth, 1);
  QCOMPARE(window_->evaluationPanel()->modelA(), deepEntry - 1);
  QTest::mouseClick(panel->accuracyChart()->viewport(), Qt::LeftButton, {}, at);
  QCOMPARE(window_->labelPanel()->forestSettings().maxDepth, 10);
  // Its model in Evaluate Models, beside the other.
  QSignalSpy evaluated(window_, &MainWindow::evaluated);
  QTest::mouseClick(window_->findChild<QPushButton*>("sweepShowModel"), Qt::LeftButton);
  QVERIFY(evaluated.count() > 0 || evaluated.wait(tof::test::scaledMs(120000)));
  QVERIFY(evaluated.takeFirst().at(0).toBool());
  auto* tabs = window_->findChild<QTabWidget*>("evaluationTabs");
  QCOMPARE(tabs->currentWidget(), static_cast<QWidget*>(window_->evaluationPanel()));
  const std::string deepFile = panel->point(best_)->modelFile;
  QCOMPARE(window_->evaluationPanel()->modelA(), deepEntry);
  QVERIFY(QString::fromStdString(deepFile).endsWith(".tofforest"));
  QVERIFY(window_->saveScreenshot(screenshotPath("sweep_show_model.png")));
  tabs->setCurrentWidget(window_->sweepPanel());
}

void TuningTest::twoParametersDrawAHeatMapWhoseCellsSelect() {
  auto* panel = window_->sweepPanel();
  panel->setAxis(0, "max-depth", "2,8");
  panel->setAxis(1, "trees", "1,2");
  QVERIFY2(runAndWait(), qPrintable(window_->findChild<QLabel*>("sweepMessage")->text()));
  QCOMPARE(panel->pointCount(), 4);
  QVERIFY(panel->heatMap()->isVisible());
  QVERIFY(!panel->accuracyChart()->isVisible());
  // Spec order: depth outer; the cell of (depth 8, trees 2) is index 3, at the bottom right.
  const QRect last = panel->heatMap()->cellRect(3), first = panel->heatMap()->cellRect(0);
  QVERIFY(last.left() > first.left() && last.top() > first.top());
  QTest::mouseClick(panel->heatMap(), Qt::LeftButton, {}, last.center());
  QCOMPARE(panel->selectedPoint(), 3);
  QCOMPARE(panel->point(3)->values, (std::vector<std::string>{"8", "2"}));
  // The cell is painted in the heat map's colours (not the grey of a setting not finished).
  const QImage img = panel->heatMap()->grab().toImage();
  const QColor c = img.pixelColor(last.left() + 4, last.top() + 4);
  QVERIFY2(!(c.red() == c.green() && c.green() == c.blue()), qPrintable(c.name()));
  QVERIFY(window_->saveScreenshot(screenshotPath("sweep_heat_map.png")));
  panel->setAxis(1, {}, {});
}

void TuningTest::aBadValueIsRefusedNamingTheParameter() {
  ensureSwept();  // points on the panel, which a refused sweep leaves there
  if (QTest::currentTestFailed()) return;
  auto* panel = window_->sweepPanel();
  const int before = window_->modelHistorySize(), points = panel->pointCount();
  QVERIFY(points > 0);
  panel->setAxis(0, "max-depth", "0,5");
  QVERIFY(!runAndWait());
  const QString why = window_->findChild<QLabel*>("sweepMessage")->text();
  QVERIFY2(why.contains("max-depth"), qPrintable(why));
  panel->setAxis(0, "trees", "ten");
  QVERIFY(!runAndWait());
  QVERIFY2(window_->findChild<QLabel*>("sweepMessage")->text().contains("trees"), qPrintable(window_->findChild<QLabel*>("sweepMessage")->text()));
  QCOMPARE(window_->modelHistorySize(), before);
  QCOMPARE(panel->pointCount(), points);  // the last sweep's points stay until another starts
}

void TuningTest::aStoppedSweepKeepsItsFinishedPoints() {
  auto* panel = window_->sweepPanel();
  panel->setAxis(0, "trees", "1,2,3,4,5,6");
  const int before = window_->modelHistorySize();
  QSignalSpy done(window_->sweep(), &SweepController::finished);
  QTest::mouseClick(window_->findChild<QPushButton*>("sweepRun"), Qt::LeftButton);
  QTRY_VERIFY_WITH_TIMEOUT(panel->pointCount() >= 1, tof::test::scaledMs(120000));
  QTest::mouseClick(window_->findChild<QPushButton*>("sweepCancel"), Qt::LeftButton);
  QVERIFY(done.count() > 0 || done.wait(tof::test::scaledMs(120000)));
  QVERIFY(!done.takeFirst().at(0).toBool());
  const int finished = panel->pointCount();
  QVERIFY2(finished >= 1 && finished < 6, qPrintable(QString::number(finished)));
  QVERIFY(window_->findChild<QLabel*>("sweepProgress")->text().startsWith("Stopped"));
  // Every finished point's model joined the history; no file of a setting cut short.
  QCOMPARE(window_->modelHistorySize(), before + finished);
  QTRY_COMPARE_WITH_TIMEOUT(modelFiles(project_), window_->modelHistorySize(), tof::test::scaledMs(10000));
  QVERIFY(QDir(project_ + "/models").entryList({"*.tmp*", ".*tmp*"}, QDir::Files | QDir::Hidden).isEmpty());
}

void TuningTest::hoveringAPixelShowsItsDecisionPath() {
  ensureSwept();
  if (QTest::currentTestFailed()) return;
  // The newest model of the sweeps, restored: its prediction on the frame shown.
  const int index = window_->modelHistorySize() - 1;
  QVERIFY(index >= 0);
  window_->openLabelling();
  QVERIFY(window_->restoreModel(index));
  QTRY_VERIFY_WITH_TIMEOUT(!window_->prediction().empty(), tof::test::scaledMs(60000));
  const cv::Mat predicted = window_->prediction();
  const tof::forest::PixelModel* model = window_->currentModel();
  QVERIFY(model);
  // A pixel of the tabletop's largest object (the forest's path there is the interesting one).
  const tof::project::Project p = tof::project::loadProject(project_.toStdString());
  const tof::io::RecordingReader reader(p.recordingPath(p.recordings[0]));
  const cv::Mat truth = reader.readFrame(window_->currentFrame()).groundTruth;
  const int object = tof::test::largestObjectClass(truth);
  QVERIFY(object > 0);
  const cv::Point at = tof::test::deepestPixelOf(truth, object);
  auto* view = window_->imageView();
  auto* text = window_->labelPanel()->decisionPathView();
  QVERIFY(text && text->isVisible());
  QTest::mouseMove(view, view->imageToWidget(QPointF(at.x, at.y)).toPoint());
  const QString lastTree = QString("tree %1 ->").arg(model->forest.trees().size());
  QTRY_VERIFY_WITH_TIMEOUT(text->toPlainText().contains(lastTree), tof::test::scaledMs(30000));
  const QStringList lines = text->toPlainText().split('\n');
  // One block per tree, each with at least its root's function, value and threshold.
  const int trees = static_cast<int>(model->forest.trees().size());
  QCOMPARE(lines.filter(QRegularExpression("^tree \\d+ -> ")).size(), trees);
  QVERIFY2(lines.filter(QRegularExpression("^ +1 .+ = .+ (<|>=) ")).size() == trees, qPrintable(text->toPlainText()));
  // The first line names the class the prediction shows at that pixel (the mean of the leaves).
  const std::uint16_t shown = predicted.at<std::uint16_t>(at.y - at.y % model->spec.subsampling, at.x - at.x % model->spec.subsampling);
  const tof::labels::ClassInfo* c = model->classes.find(shown);
  QVERIFY(c);
  QVERIFY2(lines.front().contains(": " + QString::fromStdString(c->name) + " "), qPrintable(lines.front() + " vs " + QString::fromStdString(c->name)));
  // Unticked: nothing is shown.
  window_->labelPanel()->findChild<QCheckBox*>("explainPixel")->setChecked(false);
  QVERIFY(!text->isVisible());
  QVERIFY(text->toPlainText().isEmpty());
  window_->labelPanel()->findChild<QCheckBox*>("explainPixel")->setChecked(true);
  QTest::mouseMove(view, view->imageToWidget(QPointF(at.x, at.y)).toPoint() + QPoint(1, 0));
  QTRY_VERIFY_WITH_TIMEOUT(text->toPlainText().contains("tree 1 ->"), tof::test::scaledMs(30000));
  for (QWidget* w = text->parentWidget(); w; w = w->parentWidget())  // the Labels panel scrolled to it
    if (auto* area = qobject_cast<QScrollArea*>(w)) area->ensureWidgetVisible(text);
  QVERIFY(window_->saveScreenshot(screenshotPath("decision_path.png")));
}

void TuningTest::aRecordingAloneIsOfferedAHoldOut() {
  QSignalSpy shown(window_, &MainWindow::frameShown);
  QVERIFY(window_->openPath(project_ + "/recordings/tabletop"));
  if (shown.isEmpty()) QVERIFY(shown.wait(tof::test::scaledMs(60000)));
  window_->openSweep();
  auto* panel = window_->sweepPanel();
  panel->setAxis(0, "max-depth", "2,6");
  panel->setHoldOutEvery(0);
  QVERIFY(!runAndWait());
  auto* offer = window_->findChild<QPushButton*>("sweepOfferHoldOut");
  QVERIFY(offer->isVisible());
  QTest::mouseClick(offer, Qt::LeftButton);
  QCOMPARE(panel->holdOutEvery(), 3);
  QVERIFY2(runAndWait(), qPrintable(window_->findChild<QLabel*>("sweepMessage")->text()));
  QCOMPARE(panel->pointCount(), 2);
  QVERIFY(panel->point(0)->modelFile.empty());  // nothing kept without a project
  QVERIFY(window_->findChild<QLabel*>("sweepPlan")->text().contains("every 3rd"));
  panel->selectPoint(1);
  QVERIFY(!window_->findChild<QPushButton*>("sweepShowModel")->isEnabled());
  QCOMPARE(window_->labelPanel()->forestSettings().maxDepth, 6);  // the setting is taken even where no model was kept
}

void TuningTest::cleanupTestCase() {
  delete window_;
  window_ = nullptr;
}

QTEST_MAIN(TuningTest)
#include "tuning_test.moc"
