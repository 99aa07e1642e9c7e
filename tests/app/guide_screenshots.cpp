// The user guide's screenshots (docs/guide/images/), made by the workbench itself under Xvfb and
// driven through its real widgets as a user would: the four chapters' scenes in order, on the
// demo project and on real recordings from ../shared/data. Not a test: scripts/guide-screenshots.sh
// builds and runs it (target tof_guide_screenshots, not built by default) and nothing here is in
// CTest. Output folder: $TOF_GUIDE_IMAGES. What each picture shows is printed, for the text.
#include <QApplication>
#include <QCheckBox>
#include <QChartView>
#include <QComboBox>
#include <QDirIterator>
#include <QDockWidget>
#include <QFile>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPushButton>
#include <QScrollArea>
#include <QSignalSpy>
#include <QSpinBox>
#include <QStatusBar>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QtTest/QtTest>
#include <map>
#include <opencv2/imgproc.hpp>

#include "app/workbench/main_window.h"
#include "tests/app/gui_test_support.h"
#include "app/workbench/startup.h"
#include "core/io/recording.h"
#include "core/project/project.h"
#include "widgets/browser/frame_browser.h"
#include "widgets/calibration/calibration_panel.h"
#include "widgets/evaluation/evaluation_panel.h"
#include "widgets/importing/import_dialog.h"
#include "widgets/labelling/label_panel.h"
#include "widgets/views/frame_image_view.h"
#include "tests/support/timeouts.h"

using tof::workbench::MainWindow;
using tof::workbench::Stream;

using tof::test::deepestPixelOf;
using tof::test::dragThrough;
using tof::test::largestObjectClass;

namespace {

const QString kData = QDir::cleanPath(QStringLiteral(TOF_SOURCE_DIR "/../shared/data"));

QString imagePath(const QString& name) {
  const QString dir = qEnvironmentVariable("TOF_GUIDE_IMAGES", QDir::currentPath());
  QDir().mkpath(dir);
  return dir + "/" + name;
}

/// Scrolls the dock that holds `w` so that it is in view (the Labels panel is taller than the window).
void scrollTo(QWidget* w) {
  for (QWidget* p = w->parentWidget(); p; p = p->parentWidget())
    if (auto* area = qobject_cast<QScrollArea*>(p)) {
      area->ensureWidgetVisible(w, 10, 10);
      QTest::qWait(100);
      return;
    }
}

/// Closes every dock of `w` but those named (a workspace as the chapter shows it), and gives the
/// window its screenshot size back (docks opening can grow it).
void onlyDocks(QMainWindow* w, const QStringList& keep) {
  for (auto* dock : w->findChildren<QDockWidget*>())
    if (dock->parentWidget() == w) dock->setVisible(keep.contains(dock->objectName()));
  w->resize(1400, 860);
  QTest::qWait(300);
}

/// The calibration panel's status lines (the summary under its buttons).
void printStatus(QWidget* panel, const char* what) {
  for (auto* label : panel->findChildren<QLabel*>())
    if (label->text().contains("RMS")) qInfo().noquote() << what << label->text();
}

}  // namespace

class GuideScreenshots : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void initTestCase() {
    QVERIFY(demoDir_.isValid());
    qputenv("TOFWORKBENCH_DEMO_DIR", demoDir_.filePath("demo").toUtf8());
    qApp->setProperty("tof_no_dialogs", true);
    // In the language TOFWORKBENCH_LANG names (the script makes English pictures; =de, German).
    tof::workbench::installTranslations(*qobject_cast<QApplication*>(qApp));
    window_ = new MainWindow;
    window_->resize(1400, 860);
    window_->show();
    QVERIFY(QTest::qWaitForWindowExposed(window_));
    QSignalSpy shown(window_, &MainWindow::frameShown);
    window_->openDemo();
    QVERIFY2(shown.wait(tof::test::scaledMs(180000)), "the demo project did not open");
    QTest::qWait(300);
    QVERIFY(window_->saveScreenshot(imagePath("start-demo.png")));
  }

  // Chapter 1: the import dialog on a real Azure Kinect recording, then painting, training,
  // label next and exporting on the demo's table-top recording (it has ground truth to paint by).
  void labelImportAzure() {
    const QString mkv = kData + "/azure_kinect_pyk4a/recording.mkv";
    if (!QFileInfo::exists(mkv)) QSKIP("needs ../shared/data/azure_kinect_pyk4a");
    window_->openImport(mkv);
    auto* dialog = window_->findChild<tof::widgets::ImportDialog*>("importDialog");
    QVERIFY(dialog);
    QTRY_VERIFY_WITH_TIMEOUT(dialog->hasPlan(), tof::test::scaledMs(20000));
    QTest::qWait(200);
    qInfo().noquote() << "import plan:\n" << dialog->planText();
    QVERIFY(dialog->grab().save(imagePath("label-import-azure.png")));
    dialog->close();
  }

  void labelPaintAndTrain() {
    QVERIFY(window_->selectRecording(0));
    window_->frameBrowser()->setCurrentFrame(0);
    window_->setStream(Stream::Depth);
    window_->openLabelling();
    onlyDocks(window_, {"framesDock", "labelDock", "timelineDock"});
    const tof::project::Project project = tof::project::loadProject(demoDir_.filePath("demo").toStdString());
    const tof::io::RecordingReader reader(project.recordingPath(project.recordings[0]));
    const cv::Mat truth = reader.readFrame(0).groundTruth;
    QVERIFY(!truth.empty());
    const int object = largestObjectClass(truth);
    double radius = 0;
    const cv::Point c = deepestPixelOf(truth, object, &radius);
    auto rowOf = [&](int id) {
      for (size_t i = 0; i < project.classes.size(); ++i)
        if (project.classes.classes()[i].id == id) return static_cast<int>(i);
      return -1;
    };
    auto* panel = window_->labelPanel();
    auto* view = window_->imageView();
    panel->chooseClassRow(rowOf(1));
    dragThrough(view, {QPoint(20, 134), QPoint(60, 136), QPoint(100, 134), QPoint(150, 136)});
    dragThrough(view, {QPoint(10, 20), QPoint(40, 22), QPoint(70, 20)});
    panel->chooseClassRow(rowOf(object));
    const int arm = std::max(2, static_cast<int>(0.6 * radius));
    dragThrough(view, {QPoint(c.x - arm, c.y), QPoint(c.x + arm, c.y)});
    dragThrough(view, {QPoint(c.x, c.y - arm), QPoint(c.x, c.y + arm)});
    QTest::qWait(200);
    QVERIFY(window_->saveScreenshot(imagePath("label-painted.png")));
    // Live: every stroke from now on retrains in the background.
    panel->findChild<QCheckBox*>("liveTraining")->setChecked(true);
    QSignalSpy trained(window_, &MainWindow::trainingFinished);
    QTest::mouseClick(panel->findChild<QPushButton*>("trainButton"), Qt::LeftButton);
    QVERIFY2(trained.wait(tof::test::scaledMs(180000)), "training did not finish");
    QVERIFY(trained.front().front().toBool());
    QTRY_VERIFY_WITH_TIMEOUT(!window_->isTraining(), tof::test::scaledMs(60000));
    QTest::qWait(300);
    qInfo().noquote() << "train status:" << panel->findChild<QLabel*>("trainStatus")->text();
    firstModel_ = window_->findChild<QComboBox*>("modelHistory")->count() - 1;
    scrollTo(panel->findChild<QLabel*>("trainStatus"));
    QVERIFY(window_->saveScreenshot(imagePath("label-trained.png")));
  }

  void labelNext() {
    auto* list = window_->findChild<QListWidget*>("labelNext");
    QVERIFY(list);
    if (list->count() == 0) {
      QSignalSpy ranked(window_, &MainWindow::framesRanked);
      QVERIFY2(ranked.wait(tof::test::scaledMs(90000)), "ranking did not finish");
    }
    QTest::qWait(200);
    for (int i = 0; i < std::min(5, list->count()); ++i) qInfo().noquote() << "label next:" << list->item(i)->text();
    scrollTo(list);
    QVERIFY(window_->saveScreenshot(imagePath("label-next.png")));
    // The first frame of the list, one more stroke on it (live training follows).
    list->setCurrentRow(0);
    const int target = list->item(0)->data(Qt::UserRole).toInt();
    Q_EMIT list->itemActivated(list->item(0));
    QTRY_COMPARE(window_->currentFrame(), target);
    QTRY_VERIFY_WITH_TIMEOUT(!window_->isTraining(), tof::test::scaledMs(60000));
    QTest::qWait(300);
    qInfo().noquote() << "label next went to frame" << target;
    QVERIFY(window_->saveScreenshot(imagePath("label-next-frame.png")));
  }

  void labelExport() {
    QSignalSpy exported(window_, &MainWindow::exportFinished);
    window_->exportLabels(out_.filePath("labels"));
    QTRY_VERIFY_WITH_TIMEOUT(exported.count() > 0, tof::test::scaledMs(60000));
    QVERIFY2(exported.takeFirst().at(0).toBool(), qPrintable(window_->lastError()));
    QDirIterator it(out_.filePath("labels"), QDir::Files, QDirIterator::Subdirectories);
    QStringList files;
    while (it.hasNext()) files << QDir(out_.path()).relativeFilePath(it.next());
    files.sort();
    qInfo().noquote() << "exported labels:" << files.join(", ");
    window_->findChild<QCheckBox*>("liveTraining")->setChecked(false);
  }

  // Chapter 2: the demo's checkerboard recording calibrated, a view rejected from the error
  // chart, the depth check, YAML export; then OpenCV's real stereo chessboard images.
  void calibrateDemo() {
    QVERIFY(window_->selectRecording(1));
    window_->openCalibration();
    onlyDocks(window_, {"framesDock", "calibrationDock"});
    auto* panel = window_->calibrationPanel();
    QSignalSpy done(panel, &tof::widgets::CalibrationPanel::calibrated);
    panel->run();
    QVERIFY2(done.wait(tof::test::scaledMs(240000)), "calibration did not finish");
    QVERIFY(done.takeFirst().at(0).toBool());
    QTest::qWait(300);
    printStatus(panel, "calibration status:");
    for (int i = 0; i < panel->parameterTable()->rowCount(); ++i)
      qInfo().noquote() << "parameter:" << panel->parameterTable()->item(i, 0)->text() << panel->parameterTable()->item(i, 1)->text();
    QVERIFY(window_->saveScreenshot(imagePath("calibrate-dashboard.png")));
    const QPoint bar = panel->barPosition(3);
    QTest::mouseClick(panel->errorChart()->viewport(), Qt::LeftButton, Qt::NoModifier, bar);
    QVERIFY2(done.wait(tof::test::scaledMs(240000)), "recalibration did not finish");
    QVERIFY(done.takeFirst().at(0).toBool());
    QTest::qWait(300);
    printStatus(panel, "after rejecting view 3:");
    QVERIFY(window_->saveScreenshot(imagePath("calibrate-rejected-view.png")));
    panel->checkDepth();
    QVERIFY2(done.wait(tof::test::scaledMs(240000)), "depth check did not finish");
    QVERIFY(done.takeFirst().at(0).toBool());
    QTest::qWait(300);
    printStatus(panel, "depth check:");
    QVERIFY(window_->saveScreenshot(imagePath("calibrate-depth-check.png")));
    QVERIFY(panel->exportYaml(out_.filePath("yaml")));
    qInfo().noquote() << "yaml files:" << QDir(out_.filePath("yaml")).entryList(QDir::Files).join(", ");
  }

  void calibrateStereoImages() {
    const QDir data(kData + "/opencv_stereo_chessboard_9x6");
    if (!data.exists("left01.jpg")) QSKIP("needs ../shared/data/opencv_stereo_chessboard_9x6");
    QStringList files;
    for (const QString& f : data.entryList({"left*.jpg", "right*.jpg"}, QDir::Files)) files << data.filePath(f);
    const auto cameras = tof::widgets::CalibrationPanel::splitByCamera(files);
    auto* panel = window_->calibrationPanel();
    panel->findChild<QSpinBox*>("boardColumns")->setValue(9);
    panel->findChild<QSpinBox*>("boardRows")->setValue(6);
    panel->findChild<QDoubleSpinBox*>("squareSize")->setValue(25);
    panel->setImages(cameras[0], cameras[1]);
    QSignalSpy done(panel, &tof::widgets::CalibrationPanel::calibrated);
    panel->run();
    QVERIFY2(done.wait(tof::test::scaledMs(240000)), "calibration did not finish");
    QVERIFY(done.takeFirst().at(0).toBool());
    panel->showCamera(0);
    QTest::qWait(300);
    printStatus(panel, "stereo status:");
    for (int i = 0; i < panel->parameterTable()->rowCount(); ++i)
      qInfo().noquote() << "stereo parameter:" << panel->parameterTable()->item(i, 0)->text() << panel->parameterTable()->item(i, 1)->text();
    QVERIFY(window_->saveScreenshot(imagePath("calibrate-stereo-images.png")));
    panel->setRecording(QString());
  }

  // Chapter 3: a second model with another preset and more trees, then both evaluated.
  void tuneAndEvaluate() {
    QVERIFY(window_->selectRecording(0));
    window_->frameBrowser()->setCurrentFrame(0);
    window_->openLabelling();
    onlyDocks(window_, {"framesDock", "labelDock"});
    auto* panel = window_->labelPanel();
    panel->findChild<QComboBox*>("featurePreset")->setCurrentText("depth-0.07");
    panel->findChild<QSpinBox*>("forestTrees")->setValue(10);
    QTest::qWait(200);
    qInfo().noquote() << "presets:" << [&] {
      QStringList n;
      auto* box = panel->findChild<QComboBox*>("featurePreset");
      for (int i = 0; i < box->count(); ++i) n << box->itemText(i);
      return n.join(", ");
    }();
    QSignalSpy trained(window_, &MainWindow::trainingFinished);
    QTest::mouseClick(panel->findChild<QPushButton*>("trainButton"), Qt::LeftButton);
    QVERIFY2(trained.wait(tof::test::scaledMs(180000)), "training did not finish");
    QTRY_VERIFY_WITH_TIMEOUT(!window_->isTraining(), tof::test::scaledMs(60000));
    QTest::qWait(300);
    qInfo().noquote() << "second model:" << panel->findChild<QLabel*>("trainStatus")->text();
    scrollTo(panel->findChild<QSpinBox*>("forestTrees"));
    QVERIFY(window_->saveScreenshot(imagePath("tune-parameters.png")));
    window_->openEvaluation();
    onlyDocks(window_, {"framesDock", "evaluationDock"});
    auto* evaluation = window_->evaluationPanel();
    QSignalSpy done(window_, &MainWindow::evaluated);
    const int newest = window_->findChild<QComboBox*>("modelHistory")->count() - 1;
    QVERIFY(newest > firstModel_ && firstModel_ >= 0);
    window_->evaluateModels(firstModel_, newest);
    QTRY_VERIFY_WITH_TIMEOUT(done.count() > 0, tof::test::scaledMs(180000));
    QVERIFY(done.takeFirst().at(0).toBool());
    QTest::qWait(300);
    auto* figures = evaluation->figures();
    for (int r = 0; r < figures->rowCount(); ++r) {
      QStringList row;
      for (int c = 0; c < figures->columnCount(); ++c) row << (figures->item(r, c) ? figures->item(r, c)->text() : "");
      qInfo().noquote() << "figure:" << (figures->verticalHeaderItem(r) ? figures->verticalHeaderItem(r)->text() : "") << row.join(" | ");
    }
    QVERIFY(window_->saveScreenshot(imagePath("tune-evaluate.png")));
  }

  // Chapter 4: the model exported with its card.
  void exportModel() {
    window_->openLabelling();
    const QString file = out_.filePath("table.tofforest");
    QVERIFY2(window_->exportModel(file), qPrintable(window_->lastError()));
    QFile card(file + ".md");
    QVERIFY(card.open(QIODevice::ReadOnly));
    qInfo().noquote() << "model card:\n" << card.readAll();
    if (!qEnvironmentVariableIsEmpty("TOF_GUIDE_MODEL")) QVERIFY(QFile::copy(file, qEnvironmentVariable("TOF_GUIDE_MODEL")));
  }

  // The guide's index: one picture per workspace (View > Workspace, Ctrl+1..5) on the demo.
  void workspaces() {
    QSignalSpy recognised(window_, &MainWindow::objectsRecognised);
    for (int i = 0; i < tof::workbench::kWorkspaces; ++i) {
      const auto w = static_cast<tof::workbench::Workspace>(i);
      window_->workspaces()->switchTo(w);
      window_->resize(1400, 860);
      if (w == tof::workbench::Workspace::Objects && recognised.isEmpty()) QVERIFY(recognised.wait(tof::test::scaledMs(30000)));
      QTest::qWait(400);
      QVERIFY(window_->saveScreenshot(imagePath(QString("workspace-%1.png").arg(i + 1))));
      qInfo().noquote() << "workspace" << i + 1 << tof::workbench::Workspaces::name(w);
    }
    window_->workspaces()->switchTo(tof::workbench::Workspace::Browse);
  }

  void cleanupTestCase() { delete window_; }

 private:
  QTemporaryDir demoDir_;
  QTemporaryDir out_;
  MainWindow* window_ = nullptr;
  int firstModel_ = -1;  // the model history's entry of the first training
};

QTEST_MAIN(GuideScreenshots)
#include "guide_screenshots.moc"
