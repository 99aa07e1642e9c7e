// The workbench under Xvfb, driven through its real widgets with real mouse and key events:
// the demo opens, the 2D view shows the frame, the 3D view draws the cloud, the cursor is
// linked, and bad paths leave everything as it was. Screenshots land in the build tree.
#include <QApplication>
#include <QCheckBox>
#include <QDockWidget>
#include <QRegularExpression>
#include <QComboBox>
#include <QSlider>
#include <QFile>
#include <QDir>
#include <QLabel>
#include <QMouseEvent>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTranslator>
#include <QtTest/QtTest>
#include <cmath>

#include "app/workbench/main_window.h"
#include "app/workbench/startup.h"
#include "widgets/browser/frame_browser.h"
#include "widgets/calibration/calibration_panel.h"
#include "core/calib/calibration.h"
#include "core/calib/depth_check.h"
#include <QChartView>
#include <QTableWidget>
#include "widgets/views/frame_image_view.h"
#include "widgets/views/point_cloud_view.h"

using tof::workbench::MainWindow;
using tof::workbench::Stream;

namespace {

/// Pixels of a rendered 3D view that differ clearly from the background gradient (whose colour
/// depends only on the row, so the leftmost pixel of each row is the reference).
double drawnFraction(const QImage& img) {
  long drawn = 0;
  for (int y = 0; y < img.height(); ++y) {
    const QColor ref = img.pixelColor(1, y);
    for (int x = 0; x < img.width(); ++x) {
      const QColor c = img.pixelColor(x, y);
      if (std::abs(c.red() - ref.red()) + std::abs(c.green() - ref.green()) + std::abs(c.blue() - ref.blue()) > 45) ++drawn;
    }
  }
  return static_cast<double>(drawn) / (img.width() * img.height());
}

QString screenshotPath(const QString& name) {
  QDir().mkpath(TOF_SCREENSHOT_DIR);
  return QString(TOF_SCREENSHOT_DIR) + "/" + name;
}

}  // namespace

class WorkbenchGuiTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void initTestCase();
  void demoShowsTheFrameIn2DAnd3D();
  void hoverLinksThe2DAnd3DCursor();
  void streamsSwitchBetweenToFAndColour();
  void keysStepThroughFrames();
  void dragging3DViewRotatesIt();
  void badPathLeavesTheCurrentRecordingOpen();
  void recordingChooserShowsTheCalibrationRecording();
  void brokenFrameKeepsTheLastGoodFrameAndSaysWhichFile();
  void registrationCheckDrawsDepthEdgesAndBlends();
  void calibrationWorkspaceCalibratesAndReactsToABarClick();
  void preprocessingStepsSwitchOnAndOffAndShowWhatTheyRemove();
  void germanTranslationIsCompiledIn();
  void cleanupTestCase();

 private:
  QTemporaryDir demoDir_;
  MainWindow* window_ = nullptr;
};

void WorkbenchGuiTest::initTestCase() {
  QVERIFY(demoDir_.isValid());
  qputenv("TOFWORKBENCH_DEMO_DIR", demoDir_.filePath("demo").toUtf8());
  qApp->setProperty("tof_no_dialogs", true);
  window_ = new MainWindow;
  window_->resize(1400, 860);
  window_->show();
  QVERIFY(QTest::qWaitForWindowExposed(window_));
  QSignalSpy shown(window_, &MainWindow::frameShown);
  window_->openDemo();
  QVERIFY2(shown.wait(180000), "the demo project did not open");
  QTest::qWait(300);
}

void WorkbenchGuiTest::demoShowsTheFrameIn2DAnd3D() {
  window_->setStream(Stream::Depth);
  auto* view = window_->imageView();
  QCOMPARE(view->image().size(), QSize(176, 144));
  // What the widget drew at a pixel's place is that pixel of the depth picture.
  const QImage drawn = view->grab().toImage();
  for (const QPoint& px : {QPoint(88, 72), QPoint(20, 120), QPoint(150, 30)}) {
    const QPointF at = view->imageToWidget(QPointF(px));
    const QColor want = view->image().pixelColor(px), got = drawn.pixelColor(at.toPoint() * drawn.devicePixelRatio());
    QVERIFY2(std::abs(want.red() - got.red()) + std::abs(want.green() - got.green()) + std::abs(want.blue() - got.blue()) < 12,
             qPrintable(QString("pixel %1,%2").arg(px.x()).arg(px.y())));
  }
  auto* cloud = window_->cloudView();
  QVERIFY2(cloud->pointCount() > 176 * 144 * 8 / 10, qPrintable(QString::number(cloud->pointCount())));
  const QImage rendered = cloud->grabFramebuffer();
  const double fraction = drawnFraction(rendered);
  QVERIFY2(fraction > 0.03, qPrintable(QString("only %1 of the 3D view differs from the background").arg(fraction)));
  QVERIFY(rendered.save(screenshotPath("cloud_view.png")));
  QVERIFY(window_->saveScreenshot(screenshotPath("main_window_demo.png")));
}

void WorkbenchGuiTest::hoverLinksThe2DAnd3DCursor() {
  window_->setStream(Stream::Depth);
  auto* view = window_->imageView();
  const QImage before = window_->cloudView()->grabFramebuffer();
  QTest::mouseMove(view, view->imageToWidget(QPointF(88, 72)).toPoint());
  QTest::qWait(100);
  auto* hover = window_->findChild<QLabel*>("hoverLabel");
  QVERIFY(hover);
  QVERIFY2(hover->text().contains("pixel (88, 72)"), qPrintable(hover->text()));
  QVERIFY2(hover->text().contains(" m "), qPrintable(hover->text()));  // depth and 3D point in metres
  // The marker appears in the 3D view.
  const QImage after = window_->cloudView()->grabFramebuffer();
  QVERIFY(before != after);
  QVERIFY(window_->saveScreenshot(screenshotPath("main_window_hover.png")));
}

void WorkbenchGuiTest::streamsSwitchBetweenToFAndColour() {
  window_->setStream(Stream::ColourLeft);
  QCOMPARE(window_->imageView()->image().size(), QSize(640, 480));
  window_->setStream(Stream::ColourRight);
  QCOMPARE(window_->imageView()->image().size(), QSize(640, 480));
  window_->setStream(Stream::GroundTruth);
  QCOMPARE(window_->imageView()->image().size(), QSize(176, 144));
  window_->setStream(Stream::RegisteredColour);
  QCOMPARE(window_->imageView()->image().size(), QSize(176, 144));
  QVERIFY(window_->saveScreenshot(screenshotPath("main_window_registered.png")));
  window_->setStream(Stream::Depth);
}

void WorkbenchGuiTest::keysStepThroughFrames() {
  // Xvfb has no window manager to activate the window; do what one would.
  QApplication::setActiveWindow(window_);
  QTest::qWait(50);
  window_->frameBrowser()->setCurrentFrame(0);
  // Keys go where a user's would: to the 2D view after a click on it.
  auto* view = window_->imageView();
  QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, view->rect().center());
  QVERIFY(view->hasFocus());
  QSignalSpy shown(window_, &MainWindow::frameShown);
  QTest::keyClick(view, Qt::Key_PageDown);
  QCOMPARE(window_->currentFrame(), 1);
  QTest::keyClick(view, Qt::Key_End);
  QCOMPARE(window_->currentFrame(), window_->frameCount() - 1);
  QTest::keyClick(view, Qt::Key_Home);
  QCOMPARE(window_->currentFrame(), 0);
  QCOMPARE(shown.count(), 3);
}

void WorkbenchGuiTest::dragging3DViewRotatesIt() {
  auto* cloud = window_->cloudView();
  const QImage before = cloud->grabFramebuffer();
  const QPoint c(cloud->width() / 2, cloud->height() / 2);
  auto send = [&](QEvent::Type t, QPoint p, Qt::MouseButtons held) {
    QMouseEvent e(t, QPointF(p), cloud->mapToGlobal(QPointF(p)), Qt::LeftButton, held, Qt::NoModifier);
    QApplication::sendEvent(cloud, &e);
  };
  send(QEvent::MouseButtonPress, c, Qt::LeftButton);
  for (int i = 1; i <= 10; ++i) send(QEvent::MouseMove, c + QPoint(8 * i, 3 * i), Qt::LeftButton);
  send(QEvent::MouseButtonRelease, c + QPoint(80, 30), Qt::NoButton);
  QTest::qWait(100);
  const QImage after = cloud->grabFramebuffer();
  QVERIFY(before != after);
  QVERIFY(drawnFraction(after) > 0.01);
  cloud->resetCamera();
}

void WorkbenchGuiTest::badPathLeavesTheCurrentRecordingOpen() {
  window_->frameBrowser()->setCurrentFrame(2);
  const int frames = window_->frameCount();
  const QImage shown = window_->imageView()->image();
  QSignalSpy failed(window_, &MainWindow::openFailed);
  QVERIFY(!window_->openPath("/nonexistent/recording"));
  QCOMPARE(failed.count(), 1);
  QVERIFY2(window_->lastError().contains("/nonexistent/recording"), qPrintable(window_->lastError()));
  QCOMPARE(window_->frameCount(), frames);
  QCOMPARE(window_->currentFrame(), 2);
  QCOMPARE(window_->imageView()->image(), shown);
}

void WorkbenchGuiTest::recordingChooserShowsTheCalibrationRecording() {
  auto* chooser = window_->findChild<QComboBox*>("recordingChooser");
  QVERIFY(chooser);
  QCOMPARE(chooser->count(), 2);
  QCOMPARE(chooser->itemText(1), QString("calibration"));
  QVERIFY(window_->selectRecording(1));
  QCOMPARE(window_->frameCount(), 12);
  QCOMPARE(chooser->currentIndex(), 1);
  window_->setStream(Stream::ColourLeft);
  QVERIFY(window_->saveScreenshot(screenshotPath("main_window_checkerboard.png")));
  QVERIFY(window_->selectRecording(0));
  QCOMPARE(window_->frameCount(), 20);
  window_->setStream(Stream::Depth);
}

void WorkbenchGuiTest::brokenFrameKeepsTheLastGoodFrameAndSaysWhichFile() {
  // A copy of the demo's table-top recording whose frame 1 depth image is cut short.
  QTemporaryDir dir;
  const QString copy = dir.filePath("rec");
  const QString source = demoDir_.filePath("demo/recordings/tabletop");
  QDir().mkpath(copy);
  for (const QString& sub : QDir(source).entryList(QDir::Dirs | QDir::NoDotAndDotDot)) {
    QDir().mkpath(copy + "/" + sub);
    for (const QString& f : QDir(source + "/" + sub).entryList(QDir::Files)) QFile::copy(source + "/" + sub + "/" + f, copy + "/" + sub + "/" + f);
  }
  for (const QString& f : QDir(source).entryList(QDir::Files)) QFile::copy(source + "/" + f, copy + "/" + f);
  QFile depth(copy + "/depth/000001.tiff");
  QVERIFY(depth.open(QIODevice::ReadWrite));
  QVERIFY(depth.resize(depth.size() / 4));
  depth.close();

  QVERIFY(window_->openPath(copy));
  const QImage frame0 = window_->imageView()->image();
  QSignalSpy failed(window_, &MainWindow::openFailed);
  window_->frameBrowser()->setCurrentFrame(1);
  QCOMPARE(failed.count(), 1);
  QVERIFY2(window_->lastError().contains("depth/000001.tiff"), qPrintable(window_->lastError()));
  QCOMPARE(window_->imageView()->image(), frame0);
  // Reopen the demo for whatever runs next.
  QVERIFY(window_->openPath(demoDir_.filePath("demo")));
}

void WorkbenchGuiTest::registrationCheckDrawsDepthEdgesAndBlends() {
  window_->setStream(Stream::ColourLeft);
  auto* edges = window_->findChild<QCheckBox*>("depthEdges");
  QVERIFY(edges);
  QTest::qWait(50);  // the toolbar lays out the controls of the new stream
  QVERIFY(edges->isVisible());
  auto magenta = [](const QImage& img) {
    int n = 0;
    for (int y = 0; y < img.height(); ++y)
      for (int x = 0; x < img.width(); ++x) n += img.pixel(x, y) == qRgb(255, 0, 255);
    return n;
  };
  const int before = magenta(window_->imageView()->image());
  QTest::mouseClick(edges, Qt::LeftButton, Qt::NoModifier, QPoint(8, edges->height() / 2));
  QVERIFY(edges->isChecked());
  const int after = magenta(window_->imageView()->image());
  QVERIFY2(after > before + 200, qPrintable(QString("%1 edge pixels").arg(after - before)));
  QVERIFY(window_->saveScreenshot(screenshotPath("registration_check_edges.png")));
  edges->setChecked(false);

  window_->setStream(Stream::RegisteredColour);
  QTest::qWait(50);
  auto* blend = window_->findChild<QSlider*>("colourDepthBlend");
  QVERIFY(blend && blend->isVisible());
  const QImage colourOnly = window_->imageView()->image();
  blend->setValue(40);
  QVERIFY(window_->imageView()->image() != colourOnly);
  blend->setValue(100);
  QCOMPARE(window_->imageView()->image(), colourOnly);
  window_->setStream(Stream::Depth);
}

void WorkbenchGuiTest::calibrationWorkspaceCalibratesAndReactsToABarClick() {
  QVERIFY(window_->selectRecording(1));  // the demo's checkerboard recording
  window_->openCalibration();
  auto* panel = window_->calibrationPanel();
  QVERIFY(panel);
  QSignalSpy done(panel, &tof::widgets::CalibrationPanel::calibrated);
  panel->run();
  QVERIFY2(done.wait(240000), "calibration did not finish");
  QVERIFY2(done.takeFirst().at(0).toBool(), "calibration failed");
  // The ToF camera's focal length, recovered from the demo's 12 views (truth: fx 221).
  const double fx = panel->parameterTable()->item(0, 1)->text().toDouble();
  QVERIFY2(std::abs(fx - 221.0) < 0.01 * 221.0, qPrintable(QString::number(fx)));
  QCOMPARE(panel->viewImage()->image().size(), QSize(176, 144));
  QTest::qWait(200);
  // The 3D rig view draws the frusta and boards.
  QVERIFY(drawnFraction(panel->rigView()->grabFramebuffer()) > 0.005);
  QVERIFY(window_->saveScreenshot(screenshotPath("calibration_workspace.png")));
  // Click the bar of view 3: that view is rejected and the rig calibrated again without it.
  const QPoint bar = panel->barPosition(3);
  QTest::mouseClick(panel->errorChart()->viewport(), Qt::LeftButton, Qt::NoModifier, bar);
  QVERIFY2(done.wait(240000), "recalibration did not finish");
  QVERIFY(done.takeFirst().at(0).toBool());
  QVERIFY(panel->result()->excluded[0][3]);
  QVERIFY(!panel->result()->tof.views[3].used);
  // The depth check runs on the calibrated rig and its correction goes into the saved rig.
  panel->checkDepth();
  QVERIFY2(done.wait(240000), "depth check did not finish");
  QVERIFY(done.takeFirst().at(0).toBool());
  QVERIFY(panel->depthCheck());
  QVERIFY2(std::abs(panel->depthCheck()->meanBefore) < 0.003,  // the demo's ToF has no distance error
           qPrintable(QString::number(panel->depthCheck()->meanBefore)));
  QVERIFY(window_->saveScreenshot(screenshotPath("calibration_depth_check.png")));
  QTemporaryDir dir;
  QVERIFY(panel->saveRig(dir.filePath("rig.json")));
  QFile saved(dir.filePath("rig.json"));
  QVERIFY(saved.open(QIODevice::ReadOnly));
  QVERIFY(saved.readAll().contains("tof_depth_correction"));
  QVERIFY(panel->exportYaml(dir.path()));
  QVERIFY(QFile::exists(dir.filePath("tof_opencv.yml")));
  QVERIFY(QFile::exists(dir.filePath("right_camera_info.yaml")));
  QVERIFY(window_->selectRecording(0));
}

void WorkbenchGuiTest::preprocessingStepsSwitchOnAndOffAndShowWhatTheyRemove() {
  window_->selectRecording(0);  // the tabletop recording: objects in front of a table and a wall
  QSignalSpy shown(window_, &MainWindow::frameShown);
  window_->setStream(Stream::PreprocessedDepth);
  QTest::qWait(50);
  auto* dock = window_->findChild<QDockWidget*>("preprocessDock");
  QVERIFY(dock && dock->isVisible());
  auto* jumps = window_->findChild<QCheckBox*>("jumpEdgeFilter");
  auto* summary = window_->findChild<QLabel*>("preprocessSummary");
  QVERIFY(jumps && summary && jumps->isChecked());
  const QRgb yellow = qRgb(255, 215, 0);
  auto count = [](const QImage& img, QRgb c) {
    int n = 0;
    for (int y = 0; y < img.height(); ++y)
      for (int x = 0; x < img.width(); ++x) n += img.pixel(x, y) == c;
    return n;
  };
  // Object outlines against the table and the wall give jump edges; they are drawn yellow.
  const int withJumps = count(window_->imageView()->image(), yellow);
  QVERIFY2(withJumps > 30, qPrintable(QString("%1 jump-edge pixels; %2").arg(withJumps).arg(summary->text())));
  QVERIFY2(summary->text().contains(QString("%1 jump edges").arg(withJumps)), qPrintable(summary->text()));
  QVERIFY(window_->saveScreenshot(screenshotPath("preprocessing.png")));
  // Switched off with a real click, the step removes nothing and the picture says so.
  QTest::mouseClick(jumps, Qt::LeftButton, Qt::NoModifier, QPoint(8, jumps->height() / 2));
  QVERIFY(!jumps->isChecked());
  QCOMPARE(count(window_->imageView()->image(), yellow), 0);
  QVERIFY2(summary->text().contains(" 0 jump edges"), qPrintable(summary->text()));
  // In 3D the preprocessed cloud loses exactly the removed points.
  auto* in3d = window_->findChild<QCheckBox*>("preprocessIn3D");
  QVERIFY(in3d);
  const int all = window_->cloudView()->pointCount();
  jumps->setChecked(true);
  in3d->setChecked(true);
  const int lowAmplitude = QRegularExpression("(\\d+) below").match(summary->text()).captured(1).toInt();
  QCOMPARE(window_->cloudView()->pointCount(), all - withJumps - lowAmplitude);
  in3d->setChecked(false);
  QCOMPARE(window_->cloudView()->pointCount(), all);
  window_->setStream(Stream::Depth);
}

void WorkbenchGuiTest::germanTranslationIsCompiledIn() {
  QTranslator de;
  QVERIFY(de.load(":/i18n/tofworkbench_de.qm"));
  QCOMPARE(de.translate("tof::workbench::MainWindow", "&File"), QString("&Datei"));
  QCOMPARE(de.translate("tof::workbench::MainWindow", "Depth"), QString("Tiefe"));
}

void WorkbenchGuiTest::cleanupTestCase() { delete window_; }

int main(int argc, char** argv) {
  tof::widgets::setDefaultSurfaceFormatForVtk();
  QApplication app(argc, argv);
  WorkbenchGuiTest t;
  return QTest::qExec(&t, argc, argv);
}

#include "workbench_gui_test.moc"
