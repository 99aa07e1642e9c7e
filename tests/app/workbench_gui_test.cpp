// The workbench under Xvfb, driven through its real widgets with real mouse and key events:
// the demo opens, the 2D view shows the frame, the 3D view draws the cloud, the cursor is
// linked, and bad paths leave everything as it was. Screenshots land in the build tree.
#include <QApplication>
#include <QElapsedTimer>
#include <map>
#include <set>
#include <QCheckBox>
#include <QDockWidget>
#include <QLayout>
#include <QRegularExpression>
#include <QComboBox>
#include <QStandardItemModel>
#include <QMenuBar>
#include <QSlider>
#include <QFile>
#include <QDir>
#include <QLabel>
#include <QMouseEvent>
#include <QPushButton>
#include <QSpinBox>
#include <QStatusBar>
#include <QDoubleSpinBox>
#include <QSignalSpy>
#include <QUndoStack>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <QTemporaryDir>
#include <QTranslator>
#include <QtTest/QtTest>
#include <QWindow>
#include <cmath>

#include "core/imaging/overlay.h"
#include "app/workbench/main_window.h"
#include "tests/app/gui_test_support.h"
#include "tests/widgets/widget_test_support.h"
#include "app/workbench/startup.h"
#include "widgets/browser/frame_browser.h"
#include "widgets/browser/timeline_strip.h"
#include "widgets/evaluation/evaluation_panel.h"
#include "core/evaluation/metrics.h"
#include "core/geometry/point_cloud.h"
#include "core/labels/label_edit.h"
#include "core/registration/registration.h"
#include "core/synth/generator.h"
#include "core/synth/renderer.h"
#include "core/synth/objects.h"
#include "core/synth/synthetic_rig.h"
#include "core/features/frame_features.h"
#include "core/forest/forest.h"
#include "core/forest/pixel_forest.h"
#include "widgets/importing/import_dialog.h"
#include "widgets/project/new_project_dialog.h"
#include "core/project/project_setup.h"
#include <QMenu>
#include <QDialogButtonBox>
#include <QStandardPaths>
#include "widgets/labelling/posterior_bars.h"
#include <QLineEdit>
#include <QListWidget>
#include <QPlainTextEdit>
#include <opencv2/imgcodecs.hpp>
#include "widgets/calibration/calibration_panel.h"
#include "core/calib/calibration.h"
#include "core/calib/depth_check.h"
#include <QChartView>
#include <QScrollBar>
#include <QScrollArea>
#include <QTableWidget>
#include "core/forest/model_file.h"
#include "core/camera/rig.h"
#include "core/io/recording.h"
#include "core/project/project.h"
#include "widgets/labelling/label_panel.h"
#include "widgets/views/frame_image_view.h"
#include "widgets/views/point_cloud_view.h"
#include "tests/support/timeouts.h"

using tof::test::screenshotPath;
using tof::workbench::MainWindow;
using tof::workbench::Stream;

using tof::test::deepestPixelOf;
using tof::test::dragThrough;
using tof::test::largestObjectClass;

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

/// Pixels of the 2D view that differ from the overlay composed here, independently of the
/// workbench's code: over the picture without it (every class hidden for a moment), each painted
/// pixel blends its class colour at the label opacity times the class's, each unpainted pixel the
/// predicted class at half that. -1 if hiding and showing the classes does not give the picture
/// back. The first wrong pixel goes to `first`.
int overlayMismatches(MainWindow* w, const tof::labels::ClassTable& classes, QString* first) {
  auto* panel = w->labelPanel();
  auto* view = w->imageView();
  const QImage shown = view->image().convertToFormat(QImage::Format_RGB888);
  const std::set<std::uint16_t> hidden = panel->hiddenClasses();
  for (const auto& c : classes.classes()) panel->setClassVisible(c.id, false);
  const QImage base = view->image().convertToFormat(QImage::Format_RGB888);
  for (const auto& c : classes.classes()) panel->setClassVisible(c.id, !hidden.count(c.id));
  if (view->image().convertToFormat(QImage::Format_RGB888) != shown) {
    if (first) *first = "hiding and showing the classes changed the picture";
    return -1;
  }
  const cv::Mat labels = w->labels();
  const cv::Mat predicted = panel->showPrediction() ? w->prediction() : cv::Mat();
  if (labels.size() != cv::Size(shown.width(), shown.height())) return -1;
  const double a = panel->labelOpacity();
  int bad = 0;
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x) {
      const std::uint16_t p = labels.at<std::uint16_t>(y, x);
      const std::uint16_t id = p ? p : predicted.empty() ? std::uint16_t{0} : predicted.at<std::uint16_t>(y, x);
      const QColor under = base.pixelColor(x, y);
      int want[3] = {under.red(), under.green(), under.blue()};
      if (id && !hidden.count(id)) {
        const tof::labels::ClassInfo* c = classes.find(id);
        const int colour[3] = {c ? c->colour.r : 0, c ? c->colour.g : 0, c ? c->colour.b : 0};
        const double weight = a * panel->classOpacity(id) * (p ? 1.0 : 0.5);
        for (int k = 0; k < 3; ++k) want[k] = static_cast<int>((1 - weight) * want[k] + weight * colour[k] + 0.5);
      }
      const QColor got = shown.pixelColor(x, y);
      if (got.red() != want[0] || got.green() != want[1] || got.blue() != want[2]) {
        if (!bad++ && first)
          *first = QString("(%1, %2): drawn %3, expected %4, %5, %6 (label %7, prediction id %8)")
                       .arg(x).arg(y).arg(got.name()).arg(want[0]).arg(want[1]).arg(want[2]).arg(p).arg(id);
      }
    }
  return bad;
}

/// The first `frames` frames of `demo` as an RGB-D tool writes them: depth/NNNNN.png (16-bit mm,
/// 0 where invalid) and color/NNNNN.png; their ground truth into `truth` if given.
bool writeAsImageFolder(const tof::io::RecordingReader& demo, int frames, const std::string& folder, std::vector<cv::Mat>* truth = nullptr) {
  if (!QDir().mkpath(QString::fromStdString(folder + "/depth")) || !QDir().mkpath(QString::fromStdString(folder + "/color")))
    return false;
  for (int i = 0; i < frames; ++i) {
    const tof::io::Frame f = demo.readFrame(i);
    cv::Mat mm;
    f.depth.convertTo(mm, CV_16U, 1000.0);
    mm.setTo(0, f.depth != f.depth);
    char name[32];
    std::snprintf(name, sizeof name, "%05d.png", i);
    if (!cv::imwrite(folder + "/depth/" + name, mm) || !cv::imwrite(folder + "/color/" + name, f.colour[0])) return false;
    if (truth) truth->push_back(f.groundTruth);
  }
  return true;
}

/// Of the painted pixels, how many the forest predicts as painted (and how many there are).
std::pair<int, int> paintedPredictedAsPainted(const cv::Mat& painted, const cv::Mat& predicted) {
  int right = 0, total = 0;
  for (int y = 0; y < painted.rows; ++y)
    for (int x = 0; x < painted.cols; ++x)
      if (const auto l = painted.at<std::uint16_t>(y, x)) {
        ++total;
        right += predicted.at<std::uint16_t>(y, x) == l;
      }
  return {right, total};
}

/// A synthetic recording of `s` at `folder` whose one colour camera is 3840x2160: the synthetic
/// 640x480 camera's image cropped to 16:9 and enlarged 6x (rendering 4K frames would take a
/// minute each), with the camera's intrinsics to match.
void write4kColourRecording(const std::string& folder, const tof::synth::SynthSettings& s) {
  tof::io::RecordingInfo info = tof::synth::synthRecordingInfo(s);
  info.rig.colour.resize(1);
  const tof::Rig rendered = info.rig;
  const tof::CameraModel& c = rendered.colour[0].camera;
  const tof::Intrinsics& k = c.intrinsics();
  info.rig.colour[0].camera = tof::CameraModel(c.name(), 3840, 2160, {6 * k.fx, 6 * k.fy, (k.cx + 0.5) * 6 - 0.5, (k.cy - 60 + 0.5) * 6 - 0.5},
                                               c.distortion());
  const tof::synth::Renderer renderer(rendered, s.tof);
  tof::io::RecordingWriter writer(folder, info);
  for (int i = 0; i < s.frames; ++i) {
    tof::io::Frame f = tof::synth::renderFrame(renderer, s, i);
    cv::resize(f.colour[0](cv::Rect(0, 60, 640, 360)), f.colour[0], cv::Size(3840, 2160), 0, 0, cv::INTER_LINEAR);
    writer.addFrame(f);
  }
  writer.commit();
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
  void sixteenBitDepthThatIsEightBitIsWarnedAbout();
  void timelineShowsThumbnailsAndScrubs();
  void registrationCheckDrawsDepthEdgesAndBlends();
  void viewBarsWrapBesideBothDocksAndHideNoControl();
  void calibrationWorkspaceCalibratesAndReactsToABarClick();
  void calibrationFromImageFilesOfAStereoPair();
  void preprocessingStepsSwitchOnAndOffAndShowWhatTheyRemove();
  void paintTwoClassesTrainAndUndo();
  void labelNextRanksTheFramesAndGoesToOne();
  void evaluationComparesModelsOnFramesNobodyPainted();
  void labelsThatCannotBeSavedAreKeptAndSavedLater();
  void classesAreAddedMergedDeletedAndUndone();
  void polygonFillAndBrushInCentimetres();
  void paintingOnTheColourImageLabelsTheToFPixelsItShows();
  void paintingInThe3DViewLabelsThePickedPoints();
  void largeCloudsAreDrawnSparserAndPickedAtEveryPixel();
  void streamsARecordingLacksAreGreyedOut();
  void importDialogPreviewsThenImportsIntoTheProject();
  void importDialogReadsAnAzureKinectMkv();
  void bigFramesRegisterTheirColourInTheBackground();
  void scrubbingA4KRecordingShowsEveryFrameWithoutWaitingForItsDecoding();
  void labelsOverA4KColourImageFollowItsRegistrationWithoutStallingTheFrame();
  void wheelOverAScrollingPanelScrollsItAndChangesNoValue();
  void brushStartsSizedForTheSensor();
  void forestPanelOffersTheHistogramThresholdSearch();
  void newProjectsAreMadeFilledAndCopied();
  void ownRecordingImportedThenProjectPaintedAndTrained();
  void projectWithAMovedRecordingOpensAndLocatesIt();
  void classMergeReachesTheLabelsOfRemovedAndMovedRecordings();
  void germanTranslationIsCompiledIn();
  void labelOverlayBlendsKnownPixels();
  void memoryLimitHasAFloorTheWorkbenchCanKeep();
  void cleanupTestCase();

 private:
  void ensureTrained();
  QTemporaryDir demoDir_;
  MainWindow* window_ = nullptr;
};

void WorkbenchGuiTest::initTestCase() {
  QVERIFY(demoDir_.isValid());
  // Every test function is a process of its own (one CTest entry each) with a fresh demo project:
  // a copy of the one the fixture workbench_gui_demo made, or (run by hand) made by openDemo.
  tof::test::copyTestDemo(demoDir_.filePath("demo"));
  qputenv("TOFWORKBENCH_DEMO_DIR", demoDir_.filePath("demo").toUtf8());
  qApp->setProperty("tof_no_dialogs", true);
  window_ = new MainWindow;
  window_->resize(1400, 860);
  window_->show();
  QVERIFY(QTest::qWaitForWindowExposed(window_));
  QSignalSpy shown(window_, &MainWindow::frameShown);
  window_->openDemo();
  QVERIFY2(shown.wait(tof::test::scaledMs(180000)), "the demo project did not open");
  QVERIFY2(tof::test::waitForIdle(window_, tof::test::scaledMs(60000)), "the jobs opening the demo started did not end");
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
  auto* hover = window_->findChild<QLabel*>("hoverLabel");
  QVERIFY(hover);
  QTRY_VERIFY2(hover->text().contains("pixel (88, 72)"), qPrintable(hover->text()));
  QVERIFY2(hover->text().contains(" m "), qPrintable(hover->text()));  // depth and 3D point in metres
  // The marker appears in the 3D view.
  QTRY_VERIFY(window_->cloudView()->grabFramebuffer() != before);
  QVERIFY(window_->saveScreenshot(screenshotPath("main_window_hover.png")));
}

void WorkbenchGuiTest::streamsSwitchBetweenToFAndColour() {
  window_->setStream(Stream::Colour, 0);
  QCOMPARE(window_->imageView()->image().size(), QSize(640, 480));
  window_->setStream(Stream::Colour, 1);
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
  QTRY_COMPARE(QApplication::activeWindow(), window_);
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
  // Into the view's native window, where a user's drag lands.
  QWindow* surface = cloud->renderWindow();
  auto send = [&](QEvent::Type t, QPoint p, Qt::MouseButtons held) {
    QMouseEvent e(t, QPointF(p), cloud->mapToGlobal(QPointF(p)), Qt::LeftButton, held, Qt::NoModifier);
    QApplication::sendEvent(surface, &e);
  };
  send(QEvent::MouseButtonPress, c, Qt::LeftButton);
  for (int i = 1; i <= 10; ++i) send(QEvent::MouseMove, c + QPoint(8 * i, 3 * i), Qt::LeftButton);
  send(QEvent::MouseButtonRelease, c + QPoint(80, 30), Qt::NoButton);
  QTRY_VERIFY(cloud->grabFramebuffer() != before);
  QVERIFY(drawnFraction(cloud->grabFramebuffer()) > 0.01);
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
  window_->setStream(Stream::Colour, 0);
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

void WorkbenchGuiTest::sixteenBitDepthThatIsEightBitIsWarnedAbout() {
  // A synthetic recording with 16-bit millimetre depth whose frames' depth is rewritten as
  // 0..200 (8-bit values in a 16-bit PNG, as a lost scale leaves them): it opens, and the status
  // bar and the window say what looks wrong, naming the file (the warning tofcli info prints).
  QTemporaryDir dir;
  tof::synth::SynthSettings s;
  s.frames = 3;
  s.depthEncoding = tof::io::DepthEncoding::Uint16PngMm;
  const QString rec = dir.filePath("shallow");
  tof::synth::writeSyntheticRecording(s, rec.toStdString());
  for (int i = 0; i < 3; ++i) {
    const QString f = QString("%1/depth/%2.png").arg(rec).arg(i, 6, 10, QChar('0'));
    cv::Mat mm = cv::imread(f.toStdString(), cv::IMREAD_UNCHANGED);
    QVERIFY(!mm.empty());
    cv::Mat shallow = mm / 10;  // 0.9-2 m become 90-200 "mm"
    QVERIFY(cv::imwrite(f.toStdString(), shallow));
  }
  QSignalSpy checked(window_, &MainWindow::recordingChecked);
  QVERIFY(window_->openPath(rec));
  QVERIFY(checked.wait(tof::test::scaledMs(20000)));
  QCOMPARE(checked.last().at(0).toString(), window_->recordingWarning());
  QVERIFY2(window_->recordingWarning().contains("depth/000000.png") && window_->recordingWarning().contains("255"),
           qPrintable(window_->recordingWarning()));
  QVERIFY(window_->statusBar()->currentMessage().contains("Check the depth"));
  // The demo's float depth: checked, nothing to say.
  QVERIFY(window_->openPath(demoDir_.filePath("demo")));
  QVERIFY(checked.wait(tof::test::scaledMs(20000)));
  QCOMPARE(checked.last().at(0).toString(), QString());
  QVERIFY(window_->recordingWarning().isEmpty());
}

void WorkbenchGuiTest::memoryLimitHasAFloorTheWorkbenchCanKeep() {
  // Issue 21 item 5: with a project open the workbench holds about 290 MiB, and below 512 MiB it
  // went over the limit while scrubbing (docs/reliability.md); a lower setting is raised to 512,
  // kept, and a higher one is taken as it is.
  window_->setMemoryLimitMiB(300);
  QCOMPARE(window_->memoryLimitMiB(), 512);
  QCOMPARE(QSettings("ToFWorkbench", "tofworkbench").value("frames/memoryLimitMiB").toInt(), 512);
  window_->setMemoryLimitMiB(1536);
  QCOMPARE(window_->memoryLimitMiB(), 1536);
}

void WorkbenchGuiTest::timelineShowsThumbnailsAndScrubs() {
  auto* timeline = window_->timeline();
  QVERIFY(timeline->isVisible());
  const int n = window_->frameCount();
  QVERIFY(n > 5);
  // Every slot the strip has room for gets its thumbnail, loaded in the background.
  QTRY_VERIFY_WITH_TIMEOUT(timeline->loadedThumbnails() >= timeline->thumbnailFrames().size(), tof::test::scaledMs(10000));
  QVERIFY(timeline->thumbnailFrames().size() >= 3);
  QCOMPARE(timeline->thumbnailFrames().front(), 0);
  QCOMPARE(timeline->thumbnailFrames().back(), n - 1);
  const QImage strip = timeline->grab().toImage();
  int coloured = 0;  // thumbnail pixels that are not the grey placeholder
  for (int x = 0; x < strip.width(); x += 3)
    for (int y = 4; y < strip.height() - 20; y += 3) coloured += strip.pixelColor(x, y) != QColor(60, 60, 60);
  QVERIFY2(coloured > strip.width() * (strip.height() - 24) / 9 / 2, qPrintable(QString::number(coloured)));

  // Press at three quarters, drag to the middle, release: the frame under the cursor is shown.
  auto send = [&](QEvent::Type type, int x, Qt::MouseButtons buttons) {
    const QPointF at(x, timeline->height() / 2.0);
    QMouseEvent e(type, at, timeline->mapToGlobal(at), Qt::LeftButton, buttons, Qt::NoModifier);
    QApplication::sendEvent(timeline, &e);
  };
  auto frameAt = [&](int x) { return static_cast<int>(std::lround((x - 4.0) / (timeline->width() - 8.0) * (n - 1))); };
  QSignalSpy shown(window_, &MainWindow::frameShown);
  const int x0 = timeline->width() * 3 / 4, x1 = timeline->width() / 2;
  send(QEvent::MouseButtonPress, x0, Qt::LeftButton);
  QVERIFY(timeline->isScrubbing());
  for (int x = x0; x >= x1; x -= 20) {
    send(QEvent::MouseMove, x, Qt::LeftButton);
    QCoreApplication::processEvents();  // each move handled before the next, as a user's are
  }
  send(QEvent::MouseButtonRelease, x1, Qt::NoButton);
  QVERIFY(!timeline->isScrubbing());
  QTRY_COMPARE(window_->currentFrame(), frameAt(x1));
  QVERIFY(shown.count() >= 1);
  QCOMPARE(window_->frameBrowser()->currentFrame(), frameAt(x1));
  auto* details = window_->frameBrowser()->findChild<QLabel*>("frameDetails");
  QVERIFY(details && details->text().contains("ms from ToF"));
  QVERIFY(window_->saveScreenshot(screenshotPath("timeline.png")));
  // The shown frame's cloud, exported: an organized PCD of the ToF grid, a PLY of its valid points.
  QTemporaryDir out;
  QVERIFY(window_->exportFrameCloud(out.filePath("frame.pcd")));
  QVERIFY(window_->exportFrameCloud(out.filePath("frame.ply")));
  QFile pcd(out.filePath("frame.pcd"));
  QVERIFY(pcd.open(QIODevice::ReadOnly));
  const QByteArray head = pcd.read(400);
  QVERIFY2(head.contains("WIDTH 176\nHEIGHT 144") && head.contains("FIELDS x y z rgb label"), head.constData());
  QVERIFY(!window_->exportFrameCloud(out.filePath("frame.xyz")));  // refused, says why
  QVERIFY(window_->lastError().contains(".ply or .pcd"));
  window_->frameBrowser()->setCurrentFrame(0);
}

void WorkbenchGuiTest::registrationCheckDrawsDepthEdgesAndBlends() {
  window_->setStream(Stream::Colour, 0);
  auto* edges = window_->findChild<QCheckBox*>("depthEdges");
  QVERIFY(edges);
  QTRY_VERIFY(edges->isVisible());  // the toolbar lays out the controls of the new stream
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
  auto* blend = window_->findChild<QSlider*>("colourDepthBlend");
  QVERIFY(blend);
  QTRY_VERIFY(blend->isVisible());
  const QImage colourOnly = window_->imageView()->image();
  blend->setValue(40);
  QVERIFY(window_->imageView()->image() != colourOnly);
  blend->setValue(100);
  QCOMPARE(window_->imageView()->image(), colourOnly);
  window_->setStream(Stream::Depth);
}

void WorkbenchGuiTest::viewBarsWrapBesideBothDocksAndHideNoControl() {
  // With the Frames and the Labels docks open the two views are narrow: their bars wrap onto a
  // second row (they used to hide the depth window's controls behind a ">>" button).
  window_->setStream(Stream::Depth);
  window_->openLabelling();
  QTRY_VERIFY(window_->labelPanel()->isVisible());
  for (const char* name : {"imageViewBar", "cloudViewBar"}) {  // (the bars' layouts run in the event loop)
    auto* bar = window_->findChild<QWidget*>(name);
    QVERIFY(bar);
    auto inside = [bar] {
      for (QWidget* w : bar->findChildren<QWidget*>(QString(), Qt::FindDirectChildrenOnly))
        if (!w->isHidden() && !bar->rect().contains(w->geometry())) return false;
      return true;
    };
    QTRY_VERIFY(inside());
  }
  for (const char* name : {"imageViewBar", "cloudViewBar"}) {
    auto* bar = window_->findChild<QWidget*>(name);
    QVERIFY(bar);
    int shown = 0;
    for (QWidget* w : bar->findChildren<QWidget*>(QString(), Qt::FindDirectChildrenOnly)) {
      if (w->isHidden()) continue;
      ++shown;
      QVERIFY2(bar->rect().contains(w->geometry()),
               qPrintable(QString("%1: a %2 at %3,%4 %5x%6 is outside the bar (%7x%8)")
                              .arg(name, w->metaObject()->className())
                              .arg(w->x()).arg(w->y()).arg(w->width()).arg(w->height())
                              .arg(bar->width()).arg(bar->height())));
    }
    QVERIFY(shown >= 3);
  }
  auto* bar = window_->findChild<QWidget*>("imageViewBar");
  auto* autoWindow = window_->findChild<QCheckBox*>("autoWindow");
  QVERIFY(autoWindow && autoWindow->isVisible());
  QVERIFY2(bar->width() < bar->sizeHint().width(), "the views are wide enough for one row: the test proves nothing");
  QVERIFY2(bar->height() > bar->sizeHint().height() * 3 / 2, qPrintable(QString("bar %1 px high").arg(bar->height())));
  // The image starts below the wrapped bar, not under it.
  const QPoint imageTop = window_->imageView()->mapTo(window_, QPoint(0, 0));
  QVERIFY(imageTop.y() >= bar->mapTo(window_, QPoint(0, bar->height())).y());
  QVERIFY(window_->saveScreenshot(screenshotPath("view_bars_wrapped.png")));
  window_->findChild<QDockWidget*>("labelDock")->close();
}

void WorkbenchGuiTest::calibrationWorkspaceCalibratesAndReactsToABarClick() {
  QVERIFY(window_->selectRecording(1));  // the demo's checkerboard recording
  window_->openCalibration();
  auto* panel = window_->calibrationPanel();
  QVERIFY(panel);
  QSignalSpy done(panel, &tof::widgets::CalibrationPanel::calibrated);
  panel->run();
  QVERIFY2(done.wait(tof::test::scaledMs(240000)), "calibration did not finish");
  QVERIFY2(done.takeFirst().at(0).toBool(), "calibration failed");
  // The ToF camera's focal length, recovered from the demo's 12 views (truth: fx 221).
  const double fx = panel->parameterTable()->item(0, 1)->text().toDouble();
  QVERIFY2(std::abs(fx - 221.0) < 0.01 * 221.0, qPrintable(QString::number(fx)));
  QCOMPARE(panel->viewImage()->image().size(), QSize(176, 144));
  // The 3D rig view draws the frusta and boards.
  QTRY_VERIFY(drawnFraction(panel->rigView()->grabFramebuffer()) > 0.005);
  // The screenshot shows the error chart laid out: its RMS scale left of the bars and the legend
  // under them (both are placed on a layout pass after the chart is filled; a screenshot taken
  // before it showed bars over the whole chart, with neither).
  const QRectF plotBefore = panel->errorChart()->chart()->plotArea();
  QVERIFY(window_->saveScreenshot(screenshotPath("calibration_workspace.png")));
  const QRectF plot = panel->errorChart()->chart()->plotArea(), whole = panel->errorChart()->chart()->rect();
  qInfo("error chart: plot area %.0f..%.0f x %.0f..%.0f of %.0fx%.0f (before the screenshot: x from %.0f)", plot.left(),
        plot.right(), plot.top(), plot.bottom(), whole.width(), whole.height(), plotBefore.left());
  QVERIFY2(plot.left() - whole.left() > 30, "no room left of the bars for the RMS axis");
  QVERIFY2(whole.bottom() - plot.bottom() > 30, "no room under the bars for the view numbers and the legend");
  // The controls column at 1400x860: nothing in it squeezed under its minimum (the settings rows
  // overlapped when its scroll area had not yet learnt the grown summary), and the summary,
  // one line per camera and pose, in view without scrolling.
  auto* controls = panel->findChild<QScrollArea*>("calibrationControls");
  QVERIFY(controls);
  QWidget* column = controls->widget();
  auto* summary = column->findChild<QLabel*>("calibrationStatus");
  QVERIFY(summary && summary->text().contains("Joint refinement"));
  qInfo("controls column: %dx%d of a %dx%d view, needs %d; the summary ends at %d", column->width(), column->height(),
        controls->viewport()->width(), controls->viewport()->height(), column->minimumSizeHint().height(),
        summary->geometry().bottom());
  QVERIFY2(column->height() >= column->minimumSizeHint().height(),
           qPrintable(QString("the column is %1 px high, its contents need %2").arg(column->height()).arg(column->minimumSizeHint().height())));
  QCOMPARE(controls->verticalScrollBar()->maximum(), 0);
  QVERIFY(summary->geometry().bottom() < controls->viewport()->height());
  // Every parameter in view, each value whole (no scrolling, no elided numbers).
  QTableWidget* table = panel->parameterTable();
  QCOMPARE(table->rowCount(), 9);
  QCOMPARE(table->verticalScrollBar()->maximum(), 0);
  for (int i = 0; i < table->rowCount(); ++i)
    QVERIFY2(table->columnWidth(1) >= table->fontMetrics().horizontalAdvance(table->item(i, 1)->text()),
             qPrintable(table->item(i, 1)->text()));
  // Click the bar of view 3: that view is rejected and the rig calibrated again without it.
  const QPoint bar = panel->barPosition(3);
  QTest::mouseClick(panel->errorChart()->viewport(), Qt::LeftButton, Qt::NoModifier, bar);
  QVERIFY2(done.wait(tof::test::scaledMs(240000)), "recalibration did not finish");
  QVERIFY(done.takeFirst().at(0).toBool());
  QVERIFY(panel->result()->excluded[0][3]);
  QVERIFY(!panel->result()->tof.views[3].used);
  // The depth check runs on the calibrated rig and its correction goes into the saved rig.
  panel->checkDepth();
  QVERIFY2(done.wait(tof::test::scaledMs(240000)), "depth check did not finish");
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
  // The calibrated rig used for the project's recordings (both are of the demo's rig); each
  // keeps its previous calibration, which the test puts back for what runs next.
  QTest::mouseClick(panel->findChild<QPushButton*>("applyRig"), Qt::LeftButton);
  const tof::project::Project project = tof::project::loadProject(demoDir_.filePath("demo").toStdString());
  for (const auto& r : project.recordings) {
    const QString folder = QString::fromStdString(project.recordingPath(r));
    QVERIFY2(QFile::exists(folder + "/calibration.previous.json"), qPrintable(folder));
    const tof::Rig applied = tof::readRig((folder + "/calibration.json").toStdString());
    QVERIFY(std::abs(applied.tof.intrinsics().fx - panel->result()->rig.tof.intrinsics().fx) < 1e-6);
    QVERIFY(QFile::remove(folder + "/calibration.json"));
    QVERIFY(QFile::rename(folder + "/calibration.previous.json", folder + "/calibration.json"));
  }
  QVERIFY2(window_->statusBar()->currentMessage().contains("2 recording"), qPrintable(window_->statusBar()->currentMessage()));
  QVERIFY(window_->selectRecording(0));
}

void WorkbenchGuiTest::calibrationFromImageFilesOfAStereoPair() {
  // ../shared/data/opencv_stereo_chessboard_9x6: OpenCV's 13 left/right sample pairs, 9x6, 25 mm.
  const QDir data(QStringLiteral(QT_TESTCASE_SOURCEDIR "/../../shared/data/opencv_stereo_chessboard_9x6"));
  if (!data.exists("left01.jpg")) QSKIP("needs ../shared/data/opencv_stereo_chessboard_9x6 (absent here)");
  QStringList files;
  for (const QString& f : data.entryList({"left*.jpg", "right*.jpg"}, QDir::Files)) files << data.filePath(f);
  const auto cameras = tof::widgets::CalibrationPanel::splitByCamera(files);
  QCOMPARE(cameras.size(), size_t(2));
  QCOMPARE(cameras[0].size(), 13);
  QVERIFY(cameras[0][1].endsWith("left02.jpg") && cameras[1][1].endsWith("right02.jpg"));
  window_->openCalibration();
  auto* panel = window_->calibrationPanel();
  panel->findChild<QSpinBox*>("boardColumns")->setValue(9);
  panel->findChild<QSpinBox*>("boardRows")->setValue(6);
  panel->findChild<QDoubleSpinBox*>("squareSize")->setValue(25);
  panel->setImages(cameras[0], cameras[1]);
  QSignalSpy done(panel, &tof::widgets::CalibrationPanel::calibrated);
  panel->run();
  QVERIFY2(done.wait(tof::test::scaledMs(240000)), "calibration did not finish");
  QVERIFY2(done.takeFirst().at(0).toBool(), "calibration failed");
  // Within 1 % of OpenCV's own left_intrinsics.yml (fx 535.9); the pair's baseline 83.6 mm.
  const double fx = panel->parameterTable()->item(0, 1)->text().toDouble();
  QVERIFY2(std::abs(fx - 535.9) < 0.01 * 535.9, qPrintable(QString::number(fx)));
  const double tx = panel->result()->rig.colour[0].colourFromTof.translation().x();
  QVERIFY2(std::abs(1000 * tx + 83.6) < 3.0, qPrintable(QString::number(1000 * tx)));
  panel->showCamera(1);
  QCOMPARE(panel->viewImage()->image().size(), QSize(640, 480));
  QVERIFY(tof::test::waitForIdle(window_));
  QVERIFY(window_->saveScreenshot(screenshotPath("calibration_images.png")));
  panel->setRecording(QString());
  panel->showCamera(0);
}

void WorkbenchGuiTest::preprocessingStepsSwitchOnAndOffAndShowWhatTheyRemove() {
  window_->selectRecording(0);  // the tabletop recording: objects in front of a table and a wall
  QSignalSpy shown(window_, &MainWindow::frameShown);
  window_->setStream(Stream::PreprocessedDepth);
  auto* dock = window_->findChild<QDockWidget*>("preprocessDock");
  QVERIFY(dock);
  QTRY_VERIFY(dock->isVisible());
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

void WorkbenchGuiTest::paintTwoClassesTrainAndUndo() {
  // The demo's tabletop recording, frame 0; its ground truth says where background and the
  // object are, so the strokes land on the right surfaces.
  QVERIFY(window_->selectRecording(0));
  window_->frameBrowser()->setCurrentFrame(0);
  window_->setStream(Stream::Depth);
  window_->openLabelling();
  QTRY_VERIFY(window_->imageView()->paintMode());
  const tof::project::Project project = tof::project::loadProject(demoDir_.filePath("demo").toStdString());
  const tof::io::RecordingReader reader(project.recordingPath(project.recordings[0]));
  const cv::Mat truth = reader.readFrame(0).groundTruth;
  QVERIFY(!truth.empty());
  // The object class with most pixels, and a pixel deep inside it.
  const int object = largestObjectClass(truth);
  QVERIFY(object > 1);
  const cv::Point deepest = deepestPixelOf(truth, object);
  auto rowOf = [&](int id) {
    for (size_t i = 0; i < project.classes.size(); ++i)
      if (project.classes.classes()[i].id == id) return static_cast<int>(i);
    return -1;
  };
  auto* panel = window_->labelPanel();
  auto* view = window_->imageView();
  QVERIFY(view->paintMode());
  auto drag = [&](std::vector<QPoint> pixels) { dragThrough(view, pixels); };
  // Background: a stroke along the table near the bottom of the frame (key 1 picks the first class).
  panel->chooseClassRow(rowOf(1));
  drag({QPoint(20, 134), QPoint(60, 136), QPoint(100, 134), QPoint(150, 136)});
  // The object: a short stroke at its centre (the digit key of its row, typed over the view).
  QApplication::setActiveWindow(window_);
  QTRY_COMPARE(QApplication::activeWindow(), window_);
  QTest::keyClick(view, static_cast<Qt::Key>(Qt::Key_1 + rowOf(object)));
  QCOMPARE(static_cast<int>(panel->currentClass()), object);
  const cv::Mat beforeObject = window_->labels().clone();
  drag({QPoint(deepest.x - 1, deepest.y), QPoint(deepest.x + 1, deepest.y)});
  const cv::Mat painted = window_->labels().clone();
  QVERIFY(cv::countNonZero(painted == 1) > 100);
  QVERIFY(cv::countNonZero(painted == object) > 5);
  QCOMPARE(window_->undoStack()->count(), 2);
  // Unticking the object class hides its strokes in the overlay; ticking shows them again.
  const QPoint at(deepest.x, deepest.y);
  const QColor withStroke = view->image().pixelColor(at);
  panel->setClassVisible(static_cast<std::uint16_t>(object), false);
  QVERIFY(panel->hiddenClasses().count(static_cast<std::uint16_t>(object)));
  const QColor hiddenStroke = view->image().pixelColor(at);
  QVERIFY(hiddenStroke != withStroke);
  panel->setClassVisible(static_cast<std::uint16_t>(object), true);
  QCOMPARE(view->image().pixelColor(at), withStroke);
  // Saved as they were painted (by the label writer thread, so within moments).
  QTRY_COMPARE(cv::countNonZero(tof::project::loadLabels(project, project.recordings[0].id, 0, truth.cols, truth.rows) != painted), 0);

  // Train with a real click; the forest predicts the frame and the overlay shows it.
  const QImage beforeTraining = view->image();
  QSignalSpy trained(window_, &MainWindow::trainingFinished);
  QTest::mouseClick(panel->findChild<QPushButton*>("trainButton"), Qt::LeftButton);
  QVERIFY2(trained.wait(tof::test::scaledMs(120000)), "training did not finish");
  QVERIFY2(trained.front().front().toBool(), qPrintable(panel->findChild<QLabel*>("trainStatus")->text()));
  const cv::Mat predicted = window_->prediction();
  QVERIFY(!predicted.empty());
  QVERIFY(view->image() != beforeTraining);
  // Every pixel of the overlay as it should be (labels painted and predicted over the depth).
  QString wrong;
  QCOMPARE(overlayMismatches(window_, project.classes, &wrong), 0);
  // A stroke redraws only where it painted, erasing too; the whole picture stays right.
  const int edits = window_->undoStack()->count();
  panel->chooseClassRow(rowOf(1));
  drag({QPoint(30, 100), QPoint(45, 102)});
  QVERIFY2(overlayMismatches(window_, project.classes, &wrong) == 0, qPrintable(wrong));
  window_->undoStack()->undo();
  QCOMPARE(window_->undoStack()->count(), edits + 1);
  QCOMPARE(cv::countNonZero(window_->labels() != painted), 0);
  QVERIFY2(overlayMismatches(window_, project.classes, &wrong) == 0, qPrintable(wrong));
  const auto [right, total] = paintedPredictedAsPainted(painted, predicted);
  QVERIFY2(right >= 0.9 * total, qPrintable(QString("%1 of %2 painted pixels predicted as painted").arg(right).arg(total)));
  QVERIFY(window_->saveScreenshot(screenshotPath("labels_and_prediction.png")));
  // With the Labels dock open (and the preprocessing dock an earlier case opened) the window
  // still fits a laptop screen, and the training summary is shown whole and clear of the row
  // below (the panels scroll instead of squeezing); the calibration dock is closed for this.
  auto* status = panel->findChild<QLabel*>("trainStatus");
  auto* history = panel->findChild<QComboBox*>("modelHistory");
  QVERIFY(status->text().contains("Out-of-bag"));
  const QSize windowSize = window_->size();
  auto* calibrationDock = window_->findChild<QDockWidget*>("calibrationDock");
  const bool calibrationOpen = calibrationDock && calibrationDock->isVisible();
  if (calibrationOpen) calibrationDock->hide();
  window_->layout()->activate();  // the window's minimum without the dock, before resizing
  window_->resize(windowSize.width(), 620);  // a laptop screen: the dock far shorter than the panel
  QTRY_VERIFY2(window_->height() < 700, qPrintable(QString("the window stays %1 px tall").arg(window_->height())));
  QTRY_VERIFY2(status->height() >= status->heightForWidth(status->width()) &&
                   status->geometry().bottom() < history->parentWidget()->geometry().top(),
               qPrintable(QString("the summary has %1 px of the %2 it needs").arg(status->height()).arg(status->heightForWidth(status->width()))));
  QVERIFY(window_->saveScreenshot(screenshotPath("labels_dock_short_window.png")));
  // With the calibration dock open as well (opened here if no earlier case did), the window still fits
  // a 1080-pixel screen less a task bar and a title bar: the calibration controls scroll, the
  // chart and the views shrink, and the rig view (a GL widget) stays inside its dock.
  window_->openCalibration();
  calibrationDock = window_->findChild<QDockWidget*>("calibrationDock");
  QVERIFY(calibrationDock && calibrationDock->isVisible());
  window_->layout()->activate();
  window_->resize(windowSize.width(), 930);
  QTRY_VERIFY2(window_->height() <= 940, qPrintable(QString("the window stays %1 px tall").arg(window_->height())));
  auto* controls = calibrationDock->findChild<QScrollArea*>("calibrationControls");
  QVERIFY(controls);
  auto* rig = window_->calibrationPanel()->rigView();
  const QRect rigInDock(rig->mapTo(calibrationDock, QPoint(0, 0)), rig->size());
  QVERIFY2(calibrationDock->rect().contains(rigInDock), "the rig view reaches outside the calibration dock");
  auto* calibrate = controls->findChild<QPushButton*>("findBoardsButton");
  QVERIFY(calibrate);
  controls->ensureWidgetVisible(calibrate);
  QVERIFY(calibrate->visibleRegion().boundingRect().height() == calibrate->height());
  QVERIFY(window_->saveScreenshot(screenshotPath("calibration_short_window.png")));
  if (!calibrationOpen) calibrationDock->hide();
  window_->resize(windowSize);
  // The 3D view coloured by the prediction differs from the plain colour cloud.
  const QImage colourCloud = window_->cloudView()->grabFramebuffer();
  window_->setCloudColouring(tof::workbench::CloudColouring::Prediction);
  QVERIFY(window_->cloudView()->grabFramebuffer() != colourCloud);
  QVERIFY(window_->cloudView()->grabFramebuffer().save(screenshotPath("cloud_prediction.png")));
  // Hiding the object class greys its predicted points in 3D as well.
  const QImage predictionCloud = window_->cloudView()->grabFramebuffer();
  panel->setClassVisible(static_cast<std::uint16_t>(object), false);
  QVERIFY(window_->cloudView()->grabFramebuffer() != predictionCloud);
  panel->setClassVisible(static_cast<std::uint16_t>(object), true);
  window_->setCloudColouring(tof::workbench::CloudColouring::RegisteredColour);
  // Where the forest is unsure: the entropy map, and the posterior of the pixel under the cursor.
  window_->setStream(Stream::Uncertainty);
  QCOMPARE(view->image().size(), QSize(176, 144));
  QTest::mouseMove(view, view->imageToWidget(QPointF(deepest.x, deepest.y)).toPoint());
  auto* hover = window_->findChild<QLabel*>("hoverLabel");
  QVERIFY2(hover->text().contains("forest: "), qPrintable(hover->text()));
  // Training reports the out-of-bag accuracy of the painted pixels.
  QVERIFY(std::isfinite(window_->currentModel()->provenance.oobAccuracy));
  QVERIFY(window_->currentModel()->provenance.oobAccuracy > 0.5);
  QVERIFY2(panel->findChild<QLabel*>("trainStatus")->text().contains("Out-of-bag accuracy") ||
               panel->findChild<QLabel*>("trainStatus")->text().contains("Restored"),
           qPrintable(panel->findChild<QLabel*>("trainStatus")->text()));
  // The bar chart holds the pixel's whole posterior: one bar per class, summing to one.
  auto* bars = window_->findChild<tof::widgets::PosteriorBars*>("posteriorBars");
  QVERIFY(bars && bars->isVisible());
  QCOMPARE(static_cast<int>(bars->probabilities().size()), window_->currentModel()->classCount());
  double sum = 0;
  for (float v : bars->probabilities()) sum += v;
  QVERIFY2(std::abs(sum - 1.0) < 1e-3, qPrintable(QString::number(sum)));
  QVERIFY(bars->grab().save(screenshotPath("posterior_bars.png")));
  QVERIFY(window_->saveScreenshot(screenshotPath("forest_uncertainty.png")));
  // The probability of the chosen class is high where it was painted, and the margin map shows.
  panel->chooseClassRow(rowOf(object));
  panel->findChild<QSlider*>("labelOpacity")->setValue(0);  // the map alone, no painted strokes over it
  window_->setStream(Stream::ClassProbability);
  const QImage probability = view->image();
  QCOMPARE(probability.size(), QSize(176, 144));
  // Turbo colours: red near 1 (the object's centre), blue near 0 (the painted table).
  const QColor hot = probability.pixelColor(deepest.x, deepest.y), cold = probability.pixelColor(60, 135);
  QVERIFY2(hot.red() > hot.blue() && cold.blue() > cold.red(),
           qPrintable(QString("object %1, table %2").arg(hot.name(), cold.name())));
  window_->setStream(Stream::Margin);
  QVERIFY(view->image() != probability);
  panel->findChild<QSlider*>("labelOpacity")->setValue(70);
  window_->setStream(Stream::Depth);
  // The model leaves the workbench as a file tofcli reads, with a model card.
  const QString modelPath = demoDir_.filePath("painted.tofforest");
  QVERIFY(window_->exportModel(modelPath));
  const tof::forest::PixelModel exported = tof::forest::readPixelModel(modelPath.toStdString());
  QCOMPARE(static_cast<int>(exported.classes.size()), 2);
  QFile card(modelPath + ".md");
  QVERIFY(card.open(QIODevice::ReadOnly));
  QVERIFY(card.readAll().contains("## Classes"));
  // Retraining with other settings keeps the earlier model; it can be brought back.
  const int kept = window_->modelHistorySize();
  QVERIFY(kept >= 1);
  panel->findChild<QSpinBox*>("forestTrees")->setValue(2);
  QTest::mouseClick(panel->findChild<QPushButton*>("trainButton"), Qt::LeftButton);
  QVERIFY(trained.wait(tof::test::scaledMs(120000)));
  QCOMPARE(window_->modelHistorySize(), kept + 1);
  QCOMPARE(window_->currentModel()->forestSettings.trees, 2);
  QVERIFY(window_->restoreModel(kept - 1));
  QCOMPARE(window_->currentModel()->forestSettings.trees, 5);
  QTRY_COMPARE(QDir(demoDir_.filePath("demo/models")).entryList({"*.tofforest"}).size(), kept + 1);
  panel->findChild<QSpinBox*>("forestTrees")->setValue(5);

  // Undo takes the object stroke back exactly, redo brings it again, on screen and on disk.
  QTest::keyClick(view, Qt::Key_Z, Qt::ControlModifier);
  QCOMPARE(cv::countNonZero(window_->labels() != beforeObject), 0);
  QTRY_COMPARE(cv::countNonZero(tof::project::loadLabels(project, project.recordings[0].id, 0, truth.cols, truth.rows) != beforeObject), 0);
  // (The restored model's prediction of the frame may still be on its way.)
  QTRY_VERIFY2(overlayMismatches(window_, project.classes, &wrong) == 0, qPrintable(wrong));
  QTest::keyClick(view, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
  QCOMPARE(cv::countNonZero(window_->labels() != painted), 0);
  QTRY_VERIFY2(overlayMismatches(window_, project.classes, &wrong) == 0, qPrintable(wrong));
  window_->findChild<QDockWidget*>("labelDock")->hide();
}

void WorkbenchGuiTest::ensureTrained() {
  // Each function runs as a process of its own: one that needs models trained first paints and
  // trains as paintTwoClassesTrainAndUndo does (its checks included), in this process.
  if (!window_->currentModel()) paintTwoClassesTrainAndUndo();
}

void WorkbenchGuiTest::labelNextRanksTheFramesAndGoesToOne() {
  // After the training of the painting test: the recording's frames ranked in the background.
  ensureTrained();
  if (QTest::currentTestFailed()) return;
  QVERIFY(window_->currentModel());
  auto* list = window_->findChild<QListWidget*>("labelNext");
  QVERIFY(list);
  if (list->count() == 0) {
    QSignalSpy ranked(window_, &MainWindow::framesRanked);
    QVERIFY2(ranked.wait(tof::test::scaledMs(60000)), "ranking did not finish");
  }
  QCOMPARE(list->count(), window_->frameCount());
  // Most uncertain first: the bits column never grows down the list.
  const QRegularExpression bits(R"(([0-9.]+) bits)");
  double previous = 1e9;
  for (int i = 0; i < list->count(); ++i) {
    const auto m = bits.match(list->item(i)->text());
    QVERIFY2(m.hasMatch(), qPrintable(list->item(i)->text()));
    QVERIFY(m.captured(1).toDouble() <= previous + 1e-9);
    previous = m.captured(1).toDouble();
  }
  const int target = list->item(0)->data(Qt::UserRole).toInt();
  window_->openLabelling();
  QTRY_VERIFY(list->isVisible());
  QVERIFY(window_->saveScreenshot(screenshotPath("label_next.png")));
  list->setCurrentRow(0);
  Q_EMIT list->itemActivated(list->item(0));
  QTRY_COMPARE(window_->currentFrame(), target);
  window_->frameBrowser()->setCurrentFrame(0);

  // The forest's predictions for the whole recording, and the painted labels, exported.
  QTemporaryDir out;
  QSignalSpy exported(window_, &MainWindow::exportFinished);
  QTRY_VERIFY_WITH_TIMEOUT(!window_->isTraining(), tof::test::scaledMs(30000));  // the new frame's prediction first
  window_->exportPredictions(out.filePath("predictions"));
  QTRY_VERIFY_WITH_TIMEOUT(exported.count() > 0, tof::test::scaledMs(120000));
  QVERIFY2(exported.takeFirst().at(0).toBool(), qPrintable(window_->lastError()));
  QCOMPARE(QDir(out.filePath("predictions/labels")).entryList(QDir::Files).size(), window_->frameCount());
  QCOMPARE(QDir(out.filePath("predictions/posteriors")).entryList(QDir::Files).size(), window_->frameCount());
  QVERIFY(QFile::exists(out.filePath("predictions/classes.json")));
  window_->exportLabels(out.filePath("labels"));
  QTRY_VERIFY_WITH_TIMEOUT(exported.count() > 0, tof::test::scaledMs(30000));
  QVERIFY2(exported.takeFirst().at(0).toBool(), qPrintable(window_->lastError()));
  QVERIFY(QFile::exists(out.filePath("labels/labels/000000.png")));  // painted in the test before
  QVERIFY(QFile::exists(out.filePath("labels/classes.json")));
  window_->exportLabels(out.filePath("labels"));  // exists: refused, named, nothing changed
  QTRY_VERIFY_WITH_TIMEOUT(exported.count() > 0, tof::test::scaledMs(30000));
  QVERIFY(!exported.takeFirst().at(0).toBool());
  QVERIFY(window_->lastError().contains("exists"));
}

void WorkbenchGuiTest::evaluationComparesModelsOnFramesNobodyPainted() {
  ensureTrained();
  if (QTest::currentTestFailed()) return;
  QVERIFY(window_->currentModel());
  window_->openEvaluation();
  auto* panel = window_->evaluationPanel();
  QVERIFY(panel && panel->isVisible());
  QTRY_VERIFY_WITH_TIMEOUT(!window_->isTraining(), tof::test::scaledMs(30000));
  QSignalSpy done(window_, &MainWindow::evaluated);
  QVERIFY(panel->modelA() >= 0 && panel->modelB() >= panel->modelA());  // preselected: the two newest
  // The model shown (the history's current entry) alone, to check its figures against core's.
  const int shownModel = window_->findChild<QComboBox*>("modelHistory")->currentIndex();
  const int a = shownModel, b = shownModel;
  window_->evaluateModels(a, b);
  QTRY_VERIFY_WITH_TIMEOUT(done.count() > 0, tof::test::scaledMs(120000));
  QVERIFY(done.takeFirst().at(0).toBool());
  // The panel's global accuracy of B is the core's on the same frames (ground truth, unpainted).
  const tof::project::Project project = tof::project::loadProject(demoDir_.filePath("demo").toStdString());
  const tof::io::RecordingReader reader(project.recordingPath(project.recordings[0]));
  tof::evaluation::ConfusionMatrix cm(window_->currentModel()->classes);
  for (int i = 0; i < reader.frameCount(); ++i) {
    if (tof::project::hasLabels(project, project.recordings[0].id, i)) continue;
    const tof::io::Frame f = reader.readFrame(i);
    cm.add(f.groundTruth, tof::forest::predictFrame(*window_->currentModel(),
                                                    tof::features::prepareFrame(f, reader.rig(), window_->currentModel()->spec,
                                                                                window_->currentModel()->preprocess)).label);
  }
  const double expected = 100 * tof::evaluation::computeMetrics(cm).globalAccuracy;
  const QString shown = panel->figures()->item(0, a == b ? 0 : 1)->text();
  QVERIFY2(std::abs(shown.section(' ', 0, 0).toDouble() - expected) < 0.06, qPrintable(shown + " vs " + QString::number(expected)));
  QCOMPARE(panel->confusion(0)->rowCount(), window_->currentModel()->classCount());
  // The two newest models side by side, with B - A in points.
  const int newest = window_->findChild<QComboBox*>("modelHistory")->count() - 1;
  QVERIFY2(newest >= 1, "the painting test trains more than one model");
  window_->evaluateModels(newest - 1, newest);
  QTRY_VERIFY_WITH_TIMEOUT(done.count() > 0, tof::test::scaledMs(120000));
  QVERIFY(done.takeFirst().at(0).toBool());
  QVERIFY(panel->figures()->item(0, 1)->text().endsWith("%"));
  QVERIFY(!panel->figures()->item(0, 2)->text().isEmpty());
  QCOMPARE(panel->confusion(1)->rowCount(), panel->confusion(0)->rowCount());
  QVERIFY(window_->saveScreenshot(screenshotPath("evaluation.png")));
}

void WorkbenchGuiTest::labelsThatCannotBeSavedAreKeptAndSavedLater() {
  QVERIFY(window_->selectRecording(0));
  window_->frameBrowser()->setCurrentFrame(1);
  window_->setStream(Stream::Depth);
  window_->openLabelling();
  QTRY_VERIFY(window_->imageView()->paintMode());
  const tof::project::Project project = tof::project::loadProject(demoDir_.filePath("demo").toStdString());
  const std::string id = project.recordings[0].id;
  QTRY_VERIFY(!window_->isWriting());  // what earlier tests painted is on disk before the folder moves
  // The recording's label folder replaced by a file: nothing can be written there (as a
  // read-only disk would do, also for root, who ignores permissions).
  const QString folder = demoDir_.filePath("demo/labels/" + QString::fromStdString(id));
  QVERIFY(QDir().mkpath(demoDir_.filePath("demo/labels")));  // (none yet when nothing was painted before)
  QVERIFY(QDir(folder).exists() ? QDir().rename(folder, folder + ".aside") : true);
  QFile blocker(folder);
  QVERIFY(blocker.open(QIODevice::WriteOnly));
  blocker.close();
  auto* view = window_->imageView();
  auto stroke = [&](QPoint a, QPoint b) { dragThrough(view, {a, b}); };
  window_->labelPanel()->chooseClassRow(0);
  stroke(QPoint(20, 130), QPoint(60, 130));
  const int painted = cv::countNonZero(window_->labels());
  QVERIFY(painted > 40);
  QTRY_VERIFY(!window_->isWriting());  // the write has failed (not merely not yet run)
  QTRY_VERIFY2(window_->lastError().contains("labels"), qPrintable(window_->lastError()));  // says where it failed
  // The folder is back: the next edit saves everything painted, the earlier stroke included.
  QVERIFY(QFile::remove(folder));
  QVERIFY(QDir(folder + ".aside").exists() ? QDir().rename(folder + ".aside", folder) : true);
  stroke(QPoint(20, 138), QPoint(60, 138));
  QTRY_COMPARE(cv::countNonZero(tof::project::loadLabels(project, id, 1, 176, 144) != window_->labels()), 0);
  QVERIFY(cv::countNonZero(tof::project::loadLabels(project, id, 1, 176, 144)) > painted);
  window_->undoStack()->undo();
  window_->undoStack()->undo();
  QCOMPARE(cv::countNonZero(window_->labels()), 0);
  window_->findChild<QDockWidget*>("labelDock")->hide();
}

void WorkbenchGuiTest::classesAreAddedMergedDeletedAndUndone() {
  ensureTrained();  // a forest shown, which deleting one of its classes drops
  if (QTest::currentTestFailed()) return;
  QVERIFY(window_->selectRecording(0));
  window_->frameBrowser()->setCurrentFrame(2);
  window_->setStream(Stream::Depth);
  window_->openLabelling();
  QTRY_VERIFY(window_->imageView()->paintMode());
  const QString folder = demoDir_.filePath("demo");
  auto projectNow = [&] { return tof::project::loadProject(folder.toStdString()); };
  const tof::labels::ClassTable original = projectNow().classes;
  const int undoBase = window_->undoStack()->index();
  // A new class, saved in project.json, painted like any other.
  QVERIFY(window_->addClass("mug", QColor(200, 120, 40)));
  const auto mug = projectNow().classes.idOf("mug");
  QVERIFY(mug.has_value());
  auto* view = window_->imageView();
  auto stroke = [&](int row, QPoint a, QPoint b) {
    window_->labelPanel()->chooseClassRow(row);
    dragThrough(view, {a, b});
  };
  stroke(static_cast<int>(original.size()), QPoint(30, 120), QPoint(70, 120));  // mug, the last row
  stroke(1, QPoint(30, 132), QPoint(70, 132));                                   // cup (id 2)
  const cv::Mat painted = window_->labels().clone();
  const int mugPixels = cv::countNonZero(painted == *mug), cupPixels = cv::countNonZero(painted == 2);
  QVERIFY(mugPixels > 40 && cupPixels > 40);
  // Merged into cup: every mug pixel becomes cup, on screen and on disk; the class is gone.
  // The label files are rewritten in the background; painting is off until they are.
  QVERIFY(window_->mergeClass(*mug, 2));
  QVERIFY(window_->isEditingClasses());
  QVERIFY(!window_->imageView()->paintMode());
  QTRY_VERIFY(!window_->isEditingClasses());
  QVERIFY(window_->imageView()->paintMode());
  QCOMPARE(cv::countNonZero(window_->labels() == 2), mugPixels + cupPixels);
  QVERIFY(!projectNow().classes.idOf("mug"));
  const tof::project::Project p = projectNow();
  QTRY_COMPARE(cv::countNonZero(tof::project::loadLabels(p, p.recordings[0].id, 2, 176, 144) == 2), mugPixels + cupPixels);
  // Undo brings the class and its pixels back exactly.
  window_->undoStack()->undo();
  QTRY_VERIFY(!window_->isEditingClasses());
  QCOMPARE(cv::countNonZero(window_->labels() != painted), 0);
  QVERIFY(projectNow().classes.idOf("mug").has_value());
  // Deleting the class the shown forest predicts drops the forest and says why.
  const auto bin = projectNow().classes.idOf("bin");
  QVERIFY(bin.has_value());
  QVERIFY(window_->mergeClass(*bin, 0));
  QTRY_VERIFY(!window_->isEditingClasses());
  QVERIFY2(window_->labelPanel()->findChild<QLabel*>("trainStatus")->text().contains("train again"),
           qPrintable(window_->labelPanel()->findChild<QLabel*>("trainStatus")->text()));
  QVERIFY(window_->prediction().empty());
  QVERIFY(window_->renameClass(2, "teacup"));
  QVERIFY(!window_->renameClass(2, "background"));  // names stay unique
  // The arrow button moves the chosen class up the list; its id (and every label) stays.
  window_->labelPanel()->chooseClassRow(2);
  const std::uint16_t third = projectNow().classes.classes()[2].id;
  QTest::mouseClick(window_->labelPanel()->findChild<QPushButton*>("classUp"), Qt::LeftButton);
  QCOMPARE(projectNow().classes.classes()[1].id, third);
  QCOMPARE(window_->labelPanel()->currentClass(), third);
  // Undoing everything restores the project's classes and the frame's labels.
  window_->undoStack()->setIndex(undoBase);
  QTRY_VERIFY(!window_->isEditingClasses());
  QVERIFY(projectNow().classes == original);
  QCOMPARE(cv::countNonZero(window_->labels()), 0);
  window_->findChild<QDockWidget*>("labelDock")->hide();
}

void WorkbenchGuiTest::polygonFillAndBrushInCentimetres() {
  QVERIFY(window_->selectRecording(0));
  window_->frameBrowser()->setCurrentFrame(3);
  window_->setStream(Stream::Depth);
  window_->openLabelling();
  QTRY_VERIFY(window_->imageView()->paintMode());
  QCOMPARE(cv::countNonZero(window_->labels()), 0);
  auto* panel = window_->labelPanel();
  auto* view = window_->imageView();
  const int undoBase = window_->undoStack()->index();
  auto click = [&](QPoint px) { QTest::mouseClick(view, Qt::LeftButton, {}, view->imageToWidget(QPointF(px)).toPoint()); };
  // The polygon tool (key P over the view): four corner clicks, then the first corner again.
  QApplication::setActiveWindow(window_);
  QTRY_COMPARE(QApplication::activeWindow(), window_);
  QTest::keyClick(view, Qt::Key_P);
  QCOMPARE(panel->tool(), tof::widgets::LabelTool::Polygon);
  panel->chooseClassRow(0);
  for (const QPoint c : {QPoint(40, 40), QPoint(80, 40), QPoint(80, 70), QPoint(40, 70)}) click(c);
  QCOMPARE(cv::countNonZero(window_->labels()), 0);  // nothing before it is closed
  QTest::mouseMove(view, view->imageToWidget(QPointF(60, 80)).toPoint());
  QVERIFY(window_->saveScreenshot(screenshotPath("polygon_tool.png")));
  click(QPoint(41, 40));  // next to the first corner closes it
  const std::uint16_t first = panel->currentClass();
  QCOMPARE(cv::countNonZero(window_->labels() == first), 41 * 31);  // corners at pixel centres, outline included
  QCOMPARE(window_->undoStack()->index(), undoBase + 1);
  // The chosen class's opacity: 0 draws the picture alone (as hiding the class does), a half
  // lies between, 1 as before.
  const QPoint inPolygon(60, 55);
  const QColor full = view->image().pixelColor(inPolygon);
  panel->setClassOpacity(first, 0.0);
  const QColor none = view->image().pixelColor(inPolygon);
  panel->setClassOpacity(first, 1.0);
  panel->setClassVisible(first, false);
  QCOMPARE(view->image().pixelColor(inPolygon), none);
  panel->setClassVisible(first, true);
  QCOMPARE(view->image().pixelColor(inPolygon), full);
  panel->setClassOpacity(first, 0.5);
  const QColor half = view->image().pixelColor(inPolygon);
  auto between = [](int a, int m, int b) { return (a - m) * (m - b) > 0; };
  QVERIFY2(between(full.red(), half.red(), none.red()) || between(full.green(), half.green(), none.green()) ||
               between(full.blue(), half.blue(), none.blue()),
           qPrintable(QString("%1 %2 %3").arg(full.name(), half.name(), none.name())));
  QCOMPARE(panel->classOpacity(first), 0.5);
  panel->setClassOpacity(first, 1.0);
  QCOMPARE(view->image().pixelColor(inPolygon), full);
  // Esc drops a polygon being drawn; Enter closes one.
  click(QPoint(100, 20));
  click(QPoint(120, 20));
  QTest::keyClick(view, Qt::Key_Escape);
  click(QPoint(100, 100));
  click(QPoint(120, 100));
  click(QPoint(110, 120));
  QTest::keyClick(view, Qt::Key_Return);
  QCOMPARE(window_->undoStack()->index(), undoBase + 2);
  QCOMPARE(window_->labels().at<std::uint16_t>(20, 110), 0);  // the dropped one painted nothing
  QCOMPARE(window_->labels().at<std::uint16_t>(105, 110), first);
  window_->undoStack()->setIndex(undoBase);
  QCOMPARE(cv::countNonZero(window_->labels()), 0);

  // The brush in centimetres: a dab paints the pixels whose 3D points lie within 3 cm of the
  // point under it (all of those and no other), so fewer pixels far away than near.
  QTest::mouseClick(panel->findChild<QAbstractButton*>("brushTool"), Qt::LeftButton);
  auto* unit = panel->findChild<QComboBox*>("brushUnit");
  unit->setCurrentIndex(1);
  panel->setBrushRadius(3);
  QCOMPARE(panel->brushRadiusMetres(), 0.03);
  const tof::project::Project project = tof::project::loadProject(demoDir_.filePath("demo").toStdString());
  const tof::io::RecordingReader reader(project.recordingPath(project.recordings[0]));
  const cv::Mat points = tof::geometry::backProject(reader.readFrame(3).depth, reader.rig().tof);
  auto dab = [&](QPoint px) {
    const cv::Mat before = window_->labels().clone();
    dragThrough(view, {px});
    const cv::Mat changed = window_->labels() != before;
    const cv::Vec3f centre = points.at<cv::Vec3f>(px.y(), px.x());
    int inBall = 0, wrong = 0;
    for (int y = 0; y < points.rows; ++y)
      for (int x = 0; x < points.cols; ++x) {
        const cv::Vec3f d = points.at<cv::Vec3f>(y, x) - centre;
        const bool inside = d.dot(d) <= 0.03f * 0.03f;
        inBall += inside;
        wrong += inside != (changed.at<std::uint8_t>(y, x) != 0);
      }
    return std::pair{cv::countNonZero(changed), wrong + (inBall == 0)};
  };
  const auto [nearPixels, nearWrong] = dab(QPoint(30, 135));
  const auto [farPixels, farWrong] = dab(QPoint(30, 25));
  QCOMPARE(nearWrong, 0);
  QCOMPARE(farWrong, 0);
  QVERIFY2(nearPixels > 2 * farPixels && farPixels > 10, qPrintable(QString("near %1 px, far %2 px").arg(nearPixels).arg(farPixels)));
  unit->setCurrentIndex(0);
  window_->undoStack()->setIndex(undoBase);
  QCOMPARE(cv::countNonZero(window_->labels()), 0);
  window_->findChild<QDockWidget*>("labelDock")->hide();
}

void WorkbenchGuiTest::paintingOnTheColourImageLabelsTheToFPixelsItShows() {
  QVERIFY(window_->selectRecording(0));
  window_->frameBrowser()->setCurrentFrame(4);
  window_->setStream(Stream::Colour, 0);
  window_->openLabelling();
  QTRY_VERIFY(window_->imageView()->paintMode());
  auto* panel = window_->labelPanel();
  auto* view = window_->imageView();
  QVERIFY2(view->paintMode(), "the colour image of a calibrated rig can be painted on");
  QCOMPARE(view->image().width(), 640);
  QCOMPARE(cv::countNonZero(window_->labels()), 0);
  // Where the colour camera shows the frame's largest object, deep inside it.
  const tof::project::Project project = tof::project::loadProject(demoDir_.filePath("demo").toStdString());
  const tof::io::RecordingReader reader(project.recordingPath(project.recordings[0]));
  const tof::io::Frame f = reader.readFrame(4);
  const cv::Mat owners = tof::registration::tofPixelsOnColour(tof::geometry::backProject(f.depth, reader.rig().tof), reader.rig().tof, reader.rig().colour[0]);
  const int object = largestObjectClass(f.groundTruth);
  QVERIFY(object > 1);
  cv::Mat onColour(owners.size(), CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < owners.rows; ++v)
    for (int u = 0; u < owners.cols; ++u)
      if (const int o = owners.at<int>(v, u); o >= 0 && f.groundTruth.at<std::uint16_t>(o / f.depth.cols, o % f.depth.cols) == object)
        onColour.at<std::uint8_t>(v, u) = 255;
  cv::Mat dist;
  cv::distanceTransform(onColour, dist, cv::DIST_L2, 3);
  cv::Point deepest;
  double depthInside = 0;
  cv::minMaxLoc(dist, nullptr, &depthInside, nullptr, &deepest);
  QVERIFY2(depthInside > 12, "the object should be a dozen colour pixels across");
  // A short brush stroke there (2 ToF pixels, about 5 colour pixels of radius).
  QTest::mouseClick(panel->findChild<QAbstractButton*>("brushTool"), Qt::LeftButton);
  panel->setBrushRadius(2);
  panel->chooseClassRow(1);
  const std::uint16_t painted = panel->currentClass();
  const QColor before = view->image().pixelColor(deepest.x, deepest.y);
  const QPoint a(deepest.x - 3, deepest.y), b(deepest.x + 3, deepest.y);
  dragThrough(view, {a, b});
  const cv::Mat labels = window_->labels();
  const int labelled = cv::countNonZero(labels == painted);
  const int onObject = cv::countNonZero((labels == painted) & (f.groundTruth == object));
  QVERIFY2(labelled >= 5 && onObject == labelled,
           qPrintable(QString("%1 ToF pixels labelled, %2 on the object").arg(labelled).arg(onObject)));
  const int o = owners.at<int>(deepest.y, deepest.x);
  QCOMPARE(labels.at<std::uint16_t>(o / labels.cols, o % labels.cols), painted);
  QVERIFY(view->image().pixelColor(deepest.x, deepest.y) != before);  // the label is drawn on the colour image
  // The readout under the cursor names the ToF pixel the colour pixel shows, and its label.
  const QPoint cursor = view->imageToWidget(QPointF(deepest.x, deepest.y)).toPoint();
  const QPoint hovered = view->widgetToImage(QPointF(cursor));  // the colour pixel under it (rounding)
  QTest::mouseMove(view, cursor);
  const QString readout = window_->findChild<QLabel*>("hoverLabel")->text();
  const int shown = owners.at<int>(hovered.y(), hovered.x());
  QVERIFY(shown >= 0 && labels.at<std::uint16_t>(shown / labels.cols, shown % labels.cols) == painted);  // deep in the stroke
  const QString name = QString::fromStdString(project.classes.find(painted)->name);
  QVERIFY2(readout.contains(QString("colour pixel (%1, %2)").arg(hovered.x()).arg(hovered.y())) &&
               readout.contains(QString("shows ToF pixel (%1, %2)").arg(shown % labels.cols).arg(shown / labels.cols)) &&
               readout.contains("labelled " + name),
           qPrintable(readout));
  QVERIFY(window_->saveScreenshot(screenshotPath("paint_on_colour.png")));
  window_->undoStack()->undo();
  QCOMPARE(cv::countNonZero(window_->labels()), 0);
  QCOMPARE(view->image().pixelColor(deepest.x, deepest.y), before);
  window_->setStream(Stream::Depth);
  window_->findChild<QDockWidget*>("labelDock")->hide();
}

void WorkbenchGuiTest::streamsARecordingLacksAreGreyedOut() {
  // An RGB-D recording (one colour camera; no amplitude, confidence or ground truth, as a UW or
  // TUM import has it): those streams are greyed out in the stream list and the View menu, with
  // the reason as tooltip, and a stream shown before falls back to depth. The demo's own
  // recording has them all again.
  QTemporaryDir dir;
  const std::string folder = dir.filePath("rgbd").toStdString();
  tof::synth::SynthSettings s;
  s.kind = tof::synth::SceneKind::ObjectMix;
  s.frames = 2;
  tof::io::RecordingInfo info = tof::synth::synthRecordingInfo(s);
  info.hasAmplitude = info.hasConfidence = info.hasGroundTruth = false;
  info.rig.colour.resize(1);
  {
    const tof::synth::Renderer renderer(info.rig);
    tof::io::RecordingWriter writer(folder, info);
    for (int i = 0; i < s.frames; ++i) {
      tof::io::Frame f = tof::synth::renderFrame(renderer, s, i);
      f.amplitude.release(), f.confidence.release(), f.groundTruth.release();
      f.colour.resize(1);
      writer.addFrame(f);
    }
    writer.commit();
  }
  QVERIFY(window_->project());
  const QString demo = QString::fromStdString(window_->project()->folder);
  window_->setStream(Stream::Amplitude);
  QVERIFY(window_->openPath(QString::fromStdString(folder)));
  auto* box = window_->findChild<QComboBox*>("streamBox");
  QVERIFY(box);
  auto* items = qobject_cast<QStandardItemModel*>(box->model());
  QVERIFY(items);
  const auto enabled = [&](Stream st) { return items->item(box->findData(static_cast<int>(st)))->isEnabled(); };
  QVERIFY(!enabled(Stream::Amplitude));
  QVERIFY(!enabled(Stream::Confidence));
  QVERIFY(!enabled(Stream::GroundTruth));
  QVERIFY(enabled(Stream::Depth) && enabled(Stream::Colour) && enabled(Stream::RegisteredColour));
  // One colour stream per camera of the rig: this one has one camera, named plainly.
  QStringList colourStreams;
  for (int i = 0; i < box->count(); ++i)
    if (static_cast<Stream>(box->itemData(i).toInt()) == Stream::Colour) colourStreams << box->itemText(i);
  QCOMPARE(colourStreams, QStringList{"Colour"});
  QCOMPARE(box->itemData(box->findData(static_cast<int>(Stream::Amplitude)), Qt::ToolTipRole).toString(),
           QStringLiteral("This recording has no amplitude (IR) images"));
  QCOMPARE(static_cast<Stream>(box->currentData().toInt()), Stream::Depth);
  int disabledActions = 0;
  for (QAction* a : window_->menuBar()->findChildren<QAction*>())
    if (!a->isEnabled() && QRegularExpression("^Alt\\+[1-9]$").match(a->shortcut().toString()).hasMatch()) ++disabledActions;
  QCOMPARE(disabledActions, 3);  // amplitude, confidence, ground truth
  QVERIFY(window_->openPath(demo));
  QVERIFY(enabled(Stream::Amplitude) && enabled(Stream::GroundTruth));
  colourStreams.clear();
  for (int i = 0; i < box->count(); ++i)
    if (static_cast<Stream>(box->itemData(i).toInt()) == Stream::Colour) colourStreams << box->itemText(i);
  QCOMPARE(colourStreams, (QStringList{"Colour (camera 0)", "Colour (camera 1)"}));  // the demo rig's two, as colour0 and colour1
}

void WorkbenchGuiTest::largeCloudsAreDrawnSparserAndPickedAtEveryPixel() {
  // A 640x480 cloud (a tilted plane a metre away, f = 525 px) draws every 2nd row and column
  // (software OpenGL redraws 307k points in 80-120 ms on the GUI thread), but a point picked for
  // 3D painting is still any pixel's, drawn or not.
  QCOMPARE(tof::widgets::PointCloudView::drawStride(176 * 144), 1);
  QCOMPARE(tof::widgets::PointCloudView::drawStride(640 * 480), 2);
  QCOMPARE(tof::widgets::PointCloudView::drawStride(1280 * 720), 3);
  tof::widgets::PointCloudView view;
  view.resize(800, 600);
  view.show();
  QVERIFY(QTest::qWaitForWindowExposed(&view));
  cv::Mat points(480, 640, CV_32FC3), colours(480, 640, CV_8UC3, cv::Scalar(40, 160, 220));
  for (int y = 0; y < 480; ++y)
    for (int x = 0; x < 640; ++x) {
      const float z = 1.0f + 0.3f * static_cast<float>(y) / 480.0f;
      points.at<cv::Vec3f>(y, x) = cv::Vec3f((x - 320.0f) / 525.0f * z, (y - 240.0f) / 525.0f * z, z);
    }
  points.at<cv::Vec3f>(0, 0) = cv::Vec3f(NAN, NAN, NAN);  // a drawn pixel without depth
  view.setCloud(points, colours);
  view.resetCamera();
  QTRY_COMPARE(view.pointCount(), 640 * 480 - 1);
  QCOMPARE(view.drawnPointCount(), 320 * 240 - 1);
  for (const QPoint t : {QPoint(301, 201), QPoint(300, 200), QPoint(451, 333)}) {
    const QPointF w = view.widgetPositionOf(t);
    QVERIFY2(std::isfinite(w.x()) && view.rect().contains(w.toPoint()), qPrintable(QString("%1 %2").arg(w.x()).arg(w.y())));
    QCOMPARE(view.pixelAt(w), t);
  }
  // What is drawn: the plane's colour fills the middle of the view.
  const QImage shown = view.grabFramebuffer();
  QVERIFY(!shown.isNull());
  QVERIFY(shown.save(screenshotPath("large_cloud_3d.png")));
  const QColor middle = shown.pixelColor(shown.width() / 2, shown.height() / 2);
  QVERIFY2(middle.blue() < 120 && middle.red() > 150, qPrintable(middle.name()));
}

void WorkbenchGuiTest::paintingInThe3DViewLabelsThePickedPoints() {
  QVERIFY(window_->selectRecording(0));
  window_->frameBrowser()->setCurrentFrame(5);
  window_->setStream(Stream::Depth);
  window_->openLabelling();
  QTRY_VERIFY(window_->imageView()->paintMode());
  auto* panel = window_->labelPanel();
  auto* cloud = window_->findChild<tof::widgets::PointCloudView*>();
  QVERIFY(cloud);
  auto* paint = window_->findChild<QAction*>("paint3D");
  QVERIFY(paint && paint->isEnabled());
  paint->setChecked(true);
  QVERIFY(cloud->paintMode());
  cloud->resetCamera();
  cloud->orbit(20, 10);  // from the side, as a user turns it to reach a flank
  auto picksTheTable = [cloud] {  // once the turned view is drawn (picking reads what was drawn)
    for (const QPoint t : {QPoint(80, 110), QPoint(90, 110), QPoint(100, 110)})
      if (cloud->pixelAt(cloud->widgetPositionOf(t)) != t) return false;
    return true;
  };
  QTRY_VERIFY(picksTheTable());
  QCOMPARE(cv::countNonZero(window_->labels()), 0);
  QTest::mouseClick(panel->findChild<QAbstractButton*>("brushTool"), Qt::LeftButton);
  panel->findChild<QComboBox*>("brushUnit")->setCurrentIndex(0);
  panel->setBrushRadius(1);
  panel->chooseClassRow(0);
  const std::uint16_t cls = panel->currentClass();
  // A drag across three points of the table in front of the objects, where they appear.
  std::vector<QPoint> targets = {QPoint(80, 110), QPoint(90, 110), QPoint(100, 110)};
  std::vector<QPoint> at;
  for (const QPoint& t : targets) {
    const QPointF w = cloud->widgetPositionOf(t);
    QVERIFY2(std::isfinite(w.x()) && cloud->rect().contains(w.toPoint()), qPrintable(QString("%1 %2").arg(w.x()).arg(w.y())));
    QCOMPARE(cloud->pixelAt(w), t);  // the visible point there is that pixel's
    at.push_back(w.toPoint());
  }
  const int undoBefore = window_->undoStack()->index();
  // Into the view's native window, where a user's clicks land.
  QWindow* surface = cloud->renderWindow();
  QVERIFY(surface && surface->isExposed());
  QTest::mousePress(surface, Qt::LeftButton, {}, at[0]);
  for (const QPoint& p : at) QTest::mouseMove(surface, p);
  QTest::mouseRelease(surface, Qt::LeftButton, {}, at.back());
  QCOMPARE(window_->undoStack()->index(), undoBefore + 1);  // one stroke, one undo step
  // The same as the 2D brush along the picked pixels.
  cv::Mat expected(window_->labels().size(), CV_16UC1, cv::Scalar(0));
  std::vector<cv::Point> path;
  for (const QPoint& p : at) {
    const QPoint px = cloud->pixelAt(QPointF(p));
    path.emplace_back(px.x(), px.y());
  }
  tof::labels::paintStroke(expected, path, 1, cls);
  QCOMPARE(cv::countNonZero(window_->labels() != expected), 0);
  for (const QPoint& t : targets) QCOMPARE(window_->labels().at<std::uint16_t>(t.y(), t.x()), cls);
  QVERIFY(window_->saveScreenshot(screenshotPath("paint_in_3d.png")));
  window_->undoStack()->undo();
  QCOMPARE(cv::countNonZero(window_->labels()), 0);
  paint->setChecked(false);
  QVERIFY(!cloud->paintMode());
  cloud->resetCamera();
  window_->findChild<QDockWidget*>("labelDock")->hide();
  QVERIFY(!paint->isEnabled());
}

void WorkbenchGuiTest::importDialogPreviewsThenImportsIntoTheProject() {
  // An image-sequence folder as RGB-D tools write it: depth/*.png in mm, color/*.png, made from
  // three frames of the demo's table-top recording.
  QTemporaryDir dir;
  const std::string src = dir.filePath("sequence").toStdString();
  QVERIFY(writeAsImageFolder(tof::io::RecordingReader(demoDir_.filePath("demo/recordings/tabletop").toStdString()), 3, src));
  const size_t recordingsBefore = tof::project::loadProject(demoDir_.filePath("demo").toStdString()).recordings.size();
  window_->openImport(QString::fromStdString(src));
  auto* dialog = window_->findChild<tof::widgets::ImportDialog*>("importDialog");
  QVERIFY(dialog);
  QTRY_VERIFY_WITH_TIMEOUT(dialog->hasPlan(), tof::test::scaledMs(10000));
  QVERIFY2(dialog->planText().contains("frames:      3"), qPrintable(dialog->planText()));
  QVERIFY2(dialog->planText().contains("assumed: PrimeSense"), qPrintable(dialog->planText()));
  QVERIFY(!dialog->findChild<QLabel*>("importDepthPreview")->pixmap().isNull());
  QVERIFY(!dialog->findChild<QLabel*>("importColourPreview")->pixmap().isNull());
  // The user gives the SR4000-like intrinsics of the demo: the plan says so before writing.
  auto* intrinsics = dialog->findChild<QLineEdit*>("importIntrinsics");
  intrinsics->setText("220,220,87.5,71.5");
  QSignalSpy inspected(dialog, &tof::widgets::ImportDialog::inspected);
  dialog->inspect();
  QVERIFY(inspected.wait(tof::test::scaledMs(10000)));
  QVERIFY2(dialog->planText().contains("fx 220.00") && dialog->planText().contains("given by the user"),
           qPrintable(dialog->planText()));
  QVERIFY(!QFileInfo::exists(dialog->target()));  // nothing written yet
  QVERIFY(dialog->grab().save(screenshotPath("import_dialog.png")));
  QSignalSpy finished(dialog, &tof::widgets::ImportDialog::importFinished);
  QTest::mouseClick(dialog->findChild<QPushButton*>("importButton"), Qt::LeftButton);
  QVERIFY2(finished.count() > 0 || finished.wait(tof::test::scaledMs(20000)),
           qPrintable(dialog->findChild<QPlainTextEdit*>("importReport")->toPlainText()));
  QCOMPARE(finished.first().first().toBool(), true);
  // Added to the project on disk and shown.
  const tof::project::Project after = tof::project::loadProject(demoDir_.filePath("demo").toStdString());
  QCOMPARE(after.recordings.size(), recordingsBefore + 1);
  QCOMPARE(window_->frameCount(), 3);
  QCOMPARE(window_->imageView()->image().size(), QSize(176, 144));
  QVERIFY(window_->saveScreenshot(screenshotPath("main_window_imported.png")));
  // Leave the demo as it was for what runs next.
  tof::project::Project restored = after;
  restored.recordings.pop_back();
  tof::project::saveProject(restored);
  QVERIFY(window_->openPath(demoDir_.filePath("demo")));
}

void WorkbenchGuiTest::importDialogReadsAnAzureKinectMkv() {
  // ../shared/data/azure_kinect_pyk4a/recording.mkv: k4arecorder's file, one capture.
  const QString mkv = QStringLiteral(QT_TESTCASE_SOURCEDIR "/../../shared/data/azure_kinect_pyk4a/recording.mkv");
  if (!QFileInfo::exists(mkv)) QSKIP("needs ../shared/data/azure_kinect_pyk4a/recording.mkv (absent here)");
  window_->openImport(mkv);
  auto* dialog = window_->findChild<tof::widgets::ImportDialog*>("importDialog");
  QVERIFY(dialog);
  QTRY_VERIFY_WITH_TIMEOUT(dialog->hasPlan(), tof::test::scaledMs(10000));
  QVERIFY2(dialog->planText().contains("azure-mkv") && dialog->planText().contains("frames:      1") &&
               dialog->planText().contains("calibration.json attachment"),
           qPrintable(dialog->planText()));
  QVERIFY(!dialog->findChild<QLabel*>("importDepthPreview")->pixmap().isNull());
  QVERIFY(!dialog->findChild<QLabel*>("importColourPreview")->pixmap().isNull());
  QVERIFY(dialog->grab().save(screenshotPath("import_dialog_azure_mkv.png")));
  dialog->close();
}

void WorkbenchGuiTest::bigFramesRegisterTheirColourInTheBackground() {
  // A recording of the synthetic rig scaled up to a 640x480 ToF camera and 1280x960 colour
  // cameras (an Azure Kinect's proportions): registering its colour takes tens of milliseconds,
  // so the frame is shown first and its colour follows from the background.
  // Rendered once per run by the fixture test_recordings (tests/app/test_recordings.h: 3 object-mix
  // frames, seed 12; rendering them was 40 % of this entry). The truth is computed from the frames
  // as read from the recording, which is what the workbench registers (depth and colour are
  // written losslessly).
  QTemporaryDir dir;
  const std::string folder = dir.filePath("big").toStdString();
  QVERIFY(tof::test::writeTestRecording("big-mix-3-seed12", QString::fromStdString(folder)));
  const tof::io::RecordingInfo info = tof::test::bigRigRecordingInfo(tof::test::findTestRecording("big-mix-3-seed12")->settings);
  std::vector<tof::io::Frame> frames;
  {
    const tof::io::RecordingReader reader(folder);
    QCOMPARE(reader.frameCount(), 3);
    QCOMPARE(reader.rig().tof.width(), 640);
    for (int i = 0; i < reader.frameCount(); ++i) frames.push_back(reader.readFrame(i));
  }
  auto truth = [&](int i) {
    return tof::registration::registerColour(tof::geometry::backProject(frames[static_cast<size_t>(i)].depth, info.rig.tof), info.rig, frames[static_cast<size_t>(i)].colour).colour;
  };
  // Whether the colour was there when the frame was shown (it must not be: the GUI did not wait).
  std::vector<bool> colourAtShow;
  QElapsedTimer clock;
  std::vector<double> showMs;
  auto connection = connect(window_, &MainWindow::frameShown, this, [&](int) {
    colourAtShow.push_back(!window_->registeredColour().empty());
    showMs.push_back(static_cast<double>(clock.nsecsElapsed()) / 1e6);
  });
  window_->setStream(Stream::RegisteredColour);
  window_->setCloudColouring(tof::workbench::CloudColouring::RegisteredColour);
  QSignalSpy registered(window_, &MainWindow::colourRegistered);
  clock.start();
  QVERIFY(window_->openPath(QString::fromStdString(folder)));
  QTRY_VERIFY_WITH_TIMEOUT(!registered.isEmpty(), tof::test::scaledMs(10000));
  QCOMPARE(registered.last().first().toInt(), 0);
  QCOMPARE(colourAtShow, std::vector<bool>{false});
  QCOMPARE(cv::norm(window_->registeredColour(), truth(0), cv::NORM_INF), 0.0);
  QCOMPARE(window_->imageView()->image().size(), QSize(640, 480));
  QCOMPARE(window_->cloudView()->pointCount(), cv::countNonZero(frames[0].depth == frames[0].depth));
  // Two frames stepped through at once: the first one's colour, if it finishes after the
  // second is shown, is dropped; the second one's arrives and is the right one.
  registered.clear();
  QApplication::setActiveWindow(window_);
  auto* view = window_->imageView();
  QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, view->rect().center());  // no project: nothing is painted
  QVERIFY(view->hasFocus());
  clock.restart();
  QTest::keyClick(view, Qt::Key_PageDown);
  QTest::keyClick(view, Qt::Key_PageDown);
  QTRY_VERIFY_WITH_TIMEOUT(!registered.isEmpty() && registered.last().first().toInt() == 2, tof::test::scaledMs(10000));
  QVERIFY(tof::test::waitForIdle(window_));  // frame 1's job, if it ran late, has ended and said nothing
  QCOMPARE(registered.last().first().toInt(), 2);
  QCOMPARE(window_->currentFrame(), 2);
  QCOMPARE(cv::norm(window_->registeredColour(), truth(2), cv::NORM_INF), 0.0);
  QCOMPARE(window_->cloudView()->pointCount(), cv::countNonZero(frames[2].depth == frames[2].depth));
  QCOMPARE(colourAtShow, (std::vector<bool>{false, false, false}));
  qInfo("640x480 frames onto 1280x960: frame shown %.1f ms after the key press, colour %d times registered",
        showMs.size() > 1 ? showMs[1] : -1.0, static_cast<int>(registered.size()));
  QVERIFY(window_->saveScreenshot(screenshotPath("registered_colour_big_frame.png")));
  // Exporting the cloud right after a frame is shown waits for nothing: the colour is made then.
  QTest::keyClick(view, Qt::Key_PageUp);
  QCOMPARE(window_->currentFrame(), 1);
  QVERIFY(window_->registeredColour().empty());
  const QString ply = dir.filePath("frame1.ply");
  registered.clear();
  QVERIFY(window_->exportFrameCloud(ply));
  QCOMPARE(cv::norm(window_->registeredColour(), truth(1), cv::NORM_INF), 0.0);
  QCOMPARE(registered.size(), 1);  // and the views were told (they show frame 1's colour now)
  QCOMPARE(registered.last().first().toInt(), 1);
  QVERIFY(tof::test::waitForIdle(window_));  // the background job started by the key press ends and is dropped
  QCOMPARE(registered.size(), 1);
  QVERIFY(QFileInfo(ply).size() > 100000);
  // On the left camera's 1280x960 image (its map to the ToF pixels is made with the colour in
  // the background) hovering names the ToF pixel each colour pixel shows.
  window_->setStream(Stream::Colour, 0);
  registered.clear();
  QTest::keyClick(view, Qt::Key_PageDown);
  QTRY_VERIFY_WITH_TIMEOUT(!registered.isEmpty(), tof::test::scaledMs(10000));
  QCOMPARE(window_->currentFrame(), 2);
  QCOMPARE(window_->imageView()->image().size(), QSize(1280, 960));
  const cv::Mat owners = tof::registration::tofPixelsOnColour(tof::geometry::backProject(frames[2].depth, info.rig.tof), info.rig.tof, info.rig.colour[0]);
  const QPoint cursor = view->imageToWidget(QPointF(640, 600)).toPoint();
  const QPoint hovered = view->widgetToImage(QPointF(cursor));
  QTest::mouseMove(view, cursor);
  const int shown = owners.at<int>(hovered.y(), hovered.x());
  QVERIFY(shown >= 0);
  auto* hover = window_->findChild<QLabel*>("hoverLabel");
  const QString expected = QString("shows ToF pixel (%1, %2)").arg(shown % 640).arg(shown / 640);
  QTRY_VERIFY2_WITH_TIMEOUT(hover->text().contains(expected), qPrintable(hover->text() + " / expected " + expected),
      tof::test::scaledMs(2000));
  disconnect(connection);
  window_->setStream(Stream::Depth);
  QVERIFY(window_->openPath(demoDir_.filePath("demo")));
}

namespace {

/// A wheel turn (one notch down) over `w`'s centre, delivered as Qt delivers the real one.
void wheelDown(QWidget* w) { tof::widgets::test::sendWheel(w, QPointF(w->width() / 2.0, w->height() / 2.0), -120); }

}  // namespace

void WorkbenchGuiTest::scrubbingA4KRecordingShowsEveryFrameWithoutWaitingForItsDecoding() {
  // An Azure Kinect-sized recording (1280x720 depth) with a 3840x2160 colour camera: 32 MB of
  // pixels a frame, whose 4K PNG alone takes 100-300 ms to decode. Stepping through it, the GUI
  // thread never waits for a frame to be decoded: the request returns with the frame before
  // still shown, the frame follows from the loading thread, and every frame asked for is shown
  // (its number, its colour picture, drawn from a pyramid level; its cloud, built in the
  // background). The colour is the synthetic 640x480 camera's image, cropped to 16:9 and
  // enlarged 6x (rendering 4K frames would take a minute each), with the camera to match.
  QTemporaryDir dir;
  const std::string folder = dir.filePath("4k").toStdString();
  tof::synth::SynthSettings s;
  s.kind = tof::synth::SceneKind::ObjectMix;
  s.frames = 8;
  s.seed = 5;
  s.tofWidth = 1280;
  s.tofHeight = 720;
  write4kColourRecording(folder, s);
  const tof::io::RecordingReader reader(folder);
  QCOMPARE(reader.rig().colour[0].camera.width(), 3840);
  window_->setStream(Stream::Colour, 0);
  window_->setCloudColouring(tof::workbench::CloudColouring::Depth);
  QVERIFY(window_->openPath(QString::fromStdString(folder)));
  QTRY_VERIFY_WITH_TIMEOUT(window_->currentFrame() == 0, tof::test::scaledMs(20000));
  auto* label = window_->findChild<QLabel*>("frameLabel");
  QVERIFY(label);
  // Frames the cache cannot have read ahead, however fast it reads, then steps one at a time. It
  // reads four ahead and one behind the last frame asked for: 1-4 after the open at 0, 6 after 7,
  // so 7 and 5 are in no window it was given; the others may be there or not (under TSan the GUI
  // thread is slowed more than the decoding, and 2 was read ahead from the open before 7 was asked for).
  const std::vector<int> order = {7, 5, 2, 6, 7, 0, 1};
  int waited = 0;
  for (const int i : order) {
    const int before = window_->currentFrame();
    QElapsedTimer t;
    t.start();
    window_->frameBrowser()->setCurrentFrame(i);
    const double requestMs = static_cast<double>(t.nsecsElapsed()) / 1e6;
    const bool shownAtOnce = window_->currentFrame() == i;
    if (!shownAtOnce) {
      ++waited;
      QCOMPARE(window_->currentFrame(), before);  // the frame before stays until this one is decoded
      QVERIFY2(label->text().contains("loading"), qPrintable(label->text()));
    }
    QTRY_VERIFY_WITH_TIMEOUT(window_->currentFrame() == i, tof::test::scaledMs(30000));
    QVERIFY2(label->text().startsWith(QString("Frame %1 / 8").arg(i)), qPrintable(label->text()));
    // The picture is this frame's colour image, pixel for pixel.
    const tof::io::Frame truth = reader.readFrame(i);
    const QImage& shown = window_->imageView()->image();
    QCOMPARE(shown.size(), QSize(3840, 2160));
    const QImage rgb = shown.convertToFormat(QImage::Format_RGB888);
    const cv::Mat pixels(rgb.height(), rgb.width(), CV_8UC3, const_cast<uchar*>(rgb.constBits()), static_cast<size_t>(rgb.bytesPerLine()));
    cv::Mat expected;
    cv::cvtColor(truth.colour[0], expected, cv::COLOR_BGR2RGB);
    QCOMPARE(cv::norm(pixels, expected, cv::NORM_INF), 0.0);
    // Fitted into the view it is drawn from a pyramid level, made in the background; the cloud
    // too is this frame's once built.
    QVERIFY(window_->imageView()->levelForZoom() >= 1);
    QTRY_VERIFY_WITH_TIMEOUT(!window_->imageView()->pyramidPending() && window_->imageView()->pyramidLevels() > 0,
        tof::test::scaledMs(20000));
    QTRY_VERIFY_WITH_TIMEOUT(!window_->cloudView()->cloudPending(), tof::test::scaledMs(20000));
    QCOMPARE(window_->cloudView()->pointCount(), cv::countNonZero(truth.depth == truth.depth));
    qInfo("frame %d: request returned after %.1f ms, %s", i, requestMs, shownAtOnce ? "read ahead" : "shown when decoded");
  }
  QVERIFY(waited >= 2);  // 7 and 5 cannot have been read ahead
  QVERIFY(window_->saveScreenshot(screenshotPath("scrub_4k_colour.png")));
}

void WorkbenchGuiTest::labelsOverA4KColourImageFollowItsRegistrationWithoutStallingTheFrame() {
  // The labels drawn over a 4K colour image need its map to the ToF pixels, a z-buffer over 8.3
  // million pixels: 0.7-2 s, which the GUI thread spent on every frame while scrubbing with the
  // Labels panel open (issue 19 item 5), and their composing another 150-240 ms. The frame is
  // shown with its picture as it is, and the labels follow with the map, made with the frame's
  // colour registration in the background, and are composed in the background; then they are
  // over the colour pixels of the labelled ToF pixels, and nowhere else.
  QTemporaryDir dir;
  const std::string folder = dir.filePath("project").toStdString(), rec = folder + "/recordings/tabletop";
  tof::synth::SynthSettings s;
  s.kind = tof::synth::SceneKind::ObjectMix;
  s.frames = 2;
  s.seed = 9;
  s.tofWidth = 640;  // registered in the background (over 2 x 176x144 pixels)
  s.tofHeight = 480;
  tof::project::Project project = tof::project::createProject(folder, "4k labels", tof::synth::tabletopClasses());
  write4kColourRecording(rec, s);
  tof::project::addRecording(project, rec);
  project = tof::project::loadProject(folder);
  // Frame 1: its left half labelled with the first class.
  const std::uint16_t classId = project.classes.classes().front().id;
  cv::Mat labels(480, 640, CV_16UC1, cv::Scalar(0));
  labels(cv::Rect(0, 0, 320, 480)).setTo(classId);
  tof::project::saveLabels(project, project.recordings[0].id, 1, labels);
  const tof::io::RecordingReader reader(rec);
  const tof::io::Frame frame1 = reader.readFrame(1);
  const cv::Mat owners = tof::registration::tofPixelsOnColour(tof::geometry::backProject(frame1.depth, reader.rig().tof), reader.rig().tof, reader.rig().colour[0]);

  window_->setStream(Stream::Colour, 0);
  window_->setCloudColouring(tof::workbench::CloudColouring::Depth);
  QVERIFY(window_->openPath(QString::fromStdString(folder)));
  QTRY_VERIFY_WITH_TIMEOUT(window_->currentFrame() == 0, tof::test::scaledMs(20000));
  window_->openLabelling();
  QVERIFY(tof::test::waitForIdle(window_));
  // When frame 1 is shown, its picture is its colour image as it is: nothing waited for the map.
  auto asMat = [](const QImage& image) {
    const QImage rgb = image.convertToFormat(QImage::Format_RGB888);
    cv::Mat m(rgb.height(), rgb.width(), CV_8UC3, const_cast<uchar*>(rgb.constBits()), static_cast<size_t>(rgb.bytesPerLine()));
    cv::Mat bgr;
    cv::cvtColor(m, bgr, cv::COLOR_RGB2BGR);
    return bgr;
  };
  bool plainAtShow = false, pendingAtShow = false;
  auto connection = connect(window_, &MainWindow::frameShown, this, [&](int i) {
    if (i != 1) return;
    pendingAtShow = window_->registeredColour().empty();
    plainAtShow = cv::norm(asMat(window_->imageView()->image()), frame1.colour[0], cv::NORM_INF) == 0.0;
  });
  QSignalSpy registered(window_, &MainWindow::colourRegistered);
  window_->frameBrowser()->setCurrentFrame(1);
  QTRY_VERIFY_WITH_TIMEOUT(window_->currentFrame() == 1, tof::test::scaledMs(30000));
  disconnect(connection);
  QVERIFY(pendingAtShow);
  QVERIFY2(plainAtShow, "frame 1 was shown with something over its colour image");
  QTRY_VERIFY_WITH_TIMEOUT(!registered.isEmpty() && registered.last().first().toInt() == 1, tof::test::scaledMs(30000));
  // Then the labels, composed in the background too: changed exactly where a colour pixel shows
  // a labelled ToF pixel.
  QTRY_VERIFY_WITH_TIMEOUT(cv::norm(asMat(window_->imageView()->image()), frame1.colour[0], cv::NORM_INF) > 0, tof::test::scaledMs(30000));
  const cv::Mat shown = asMat(window_->imageView()->image());
  QCOMPARE(shown.size(), cv::Size(3840, 2160));
  const cv::Mat differs = shown != frame1.colour[0];  // per channel
  cv::Mat changed;
  cv::reduce(differs.reshape(1, shown.rows * shown.cols), changed, 1, cv::REDUCE_MAX);
  changed = changed.reshape(1, shown.rows);
  int labelledShown = 0, wrong = 0, unchangedLabelled = 0;
  for (int y = 0; y < owners.rows; ++y)
    for (int x = 0; x < owners.cols; ++x) {
      const int o = owners.at<int>(y, x);
      const bool labelled = o >= 0 && labels.at<std::uint16_t>(o / 640, o % 640) != 0;
      labelledShown += labelled ? 1 : 0;
      if (changed.at<uchar>(y, x) && !labelled) ++wrong;
      if (labelled && !changed.at<uchar>(y, x)) ++unchangedLabelled;
    }
  QVERIFY2(labelledShown > 100000, qPrintable(QString("%1 colour pixels show a labelled ToF pixel").arg(labelledShown)));
  QCOMPARE(wrong, 0);
  // (a blend may leave a pixel of the class's own colour as it was)
  QVERIFY2(unchangedLabelled < labelledShown / 100, qPrintable(QString("%1 of %2 labelled pixels unchanged").arg(unchangedLabelled).arg(labelledShown)));
  QVERIFY(window_->saveScreenshot(screenshotPath("labels_over_4k_colour.png")));
  window_->setStream(Stream::Depth);
  QVERIFY(window_->openPath(demoDir_.filePath("demo")));
}

void WorkbenchGuiTest::wheelOverAScrollingPanelScrollsItAndChangesNoValue() {
  // The Labels and Forest panel in a short window scrolls; the wheel passing over "Functions per
  // node" while the user scrolls must not change it (it silently turned 400 into 392 before).
  window_->openLabelling();
  const QSize size = window_->size();
  window_->resize(size.width(), 620);
  auto* area = window_->findChild<QScrollArea*>("labelScroll");
  QVERIFY(area);
  QTRY_VERIFY(area->verticalScrollBar()->maximum() > 0);
  QSpinBox* spin = nullptr;
  for (auto* s : area->findChildren<QSpinBox*>())
    if (s->isVisible() && s->isEnabled() && s->objectName() != "brushRadius") spin = s;
  QVERIFY(spin);
  area->ensureWidgetVisible(spin);
  QTRY_VERIFY(spin->visibleRegion().boundingRect().height() > 0);
  spin->clearFocus();
  // Room to scroll further down, with the spin box still under the cursor.
  if (area->verticalScrollBar()->value() >= area->verticalScrollBar()->maximum())
    area->verticalScrollBar()->setValue(area->verticalScrollBar()->maximum() - 20);
  QTRY_VERIFY(spin->visibleRegion().boundingRect().height() > 0);
  const int value = spin->value(), scrolled = area->verticalScrollBar()->value();
  QVERIFY2(area->verticalScrollBar()->maximum() > 0, "the panel does not scroll in a 620 px window");
  QVERIFY(spin->visibleRegion().boundingRect().height() > 0);
  wheelDown(spin);
  QCOMPARE(spin->value(), value);
  QVERIFY2(area->verticalScrollBar()->value() > scrolled,
           qPrintable(QString("the panel did not scroll (%1 -> %2)").arg(scrolled).arg(area->verticalScrollBar()->value())));
  QVERIFY(!spin->hasFocus());  // the wheel does not hand it the focus either
  auto* combo = area->findChild<QComboBox*>("featurePreset");
  QVERIFY(combo);
  const QString preset = combo->currentText();
  wheelDown(combo);
  QCOMPARE(combo->currentText(), preset);
  // Focused (clicked or tabbed to), the spin box takes the wheel as usual.
  QApplication::setActiveWindow(window_);
  spin->setFocus();
  QTRY_VERIFY(spin->hasFocus());
  wheelDown(spin);
  QCOMPARE(spin->value(), value - spin->singleStep());
  spin->setValue(value);
  window_->resize(size);
}

void WorkbenchGuiTest::brushStartsSizedForTheSensor() {
  // A 2 px brush is a thin line on a 640x480 frame shown at half size: the default follows the
  // ToF grid until the user picks a size.
  tof::widgets::LabelPanel panel;
  panel.suggestBrushFor(640, 480);
  QCOMPARE(panel.brushRadius(), 7);
  panel.suggestBrushFor(176, 144);
  QCOMPARE(panel.brushRadius(), 2);
  panel.suggestBrushFor(1280, 720);
  QCOMPARE(panel.brushRadius(), 10);
  panel.setBrushRadius(4);  // the user's choice stays for the next recording
  panel.suggestBrushFor(640, 480);
  QCOMPARE(panel.brushRadius(), 4);
}

void WorkbenchGuiTest::forestPanelOffersTheHistogramThresholdSearch() {
  tof::widgets::LabelPanel panel;
  panel.show();
  auto* search = panel.findChild<QComboBox*>("forestThresholdSearch");
  auto* thresholds = panel.findChild<QSpinBox*>("forestThresholds");
  auto* bins = panel.findChild<QSpinBox*>("forestBins");
  QVERIFY(search && thresholds && bins);
  QCOMPARE(panel.forestSettings().thresholdSearch, tof::forest::ThresholdSearch::Random);  // the seed's by default
  QVERIFY(thresholds->isVisible() && !bins->isVisible());
  search->setCurrentIndex(search->findData(static_cast<int>(tof::forest::ThresholdSearch::Histogram)));
  bins->setValue(128);
  QVERIFY(!thresholds->isVisible() && bins->isVisible());
  const tof::forest::ForestSettings f = panel.forestSettings();
  QCOMPARE(f.thresholdSearch, tof::forest::ThresholdSearch::Histogram);
  QCOMPARE(f.histogramBins, 128);
  f.validate();
  // Large frames: fast by default (the large-frame geometry of new specs), exact on request (off:
  // every pixel, as models before 2026-12-16); the choice reaches the spec a training uses.
  auto* large = panel.findChild<QComboBox*>("forestLargeFrames");
  QVERIFY(large && large->isVisible());
  QVERIFY(panel.featureSpec().largeFrames == tof::features::LargeFrameGeometry{});
  large->setCurrentIndex(1);
  QCOMPARE(panel.featureSpec().largeFrames.abovePixels, 0L);
  QVERIFY(!panel.featureSpec().largeFrames.appliesTo(640, 480));
  large->setCurrentIndex(0);
  QVERIFY(panel.featureSpec().largeFrames.appliesTo(640, 480));
}

void WorkbenchGuiTest::newProjectsAreMadeFilledAndCopied() {
  QTemporaryDir dir;
  const QString demo = demoDir_.filePath("demo");
  const tof::project::Project demoProject = tof::project::loadProject(demo.toStdString());
  const QString tabletop = QString::fromStdString(demoProject.recordingPath(demoProject.recordings[0]));
  // The dialog says why a folder cannot take a project, before anything is written.
  {
    tof::widgets::NewProjectDialog d(demo, QString(), window_);
    QVERIFY2(d.problem().contains("already holds a project"), qPrintable(d.problem()));
    QVERIFY(!d.findChild<QDialogButtonBox*>()->button(QDialogButtonBox::Ok)->isEnabled());
    d.setFolder(dir.filePath("fresh"));
    QVERIFY2(d.problem().isEmpty(), qPrintable(d.problem()));
    QCOMPARE(d.projectName(), QString("fresh"));
    d.setClassChoice("names");
    d.setClassNames("background, cup, cup");
    QVERIFY2(d.problem().contains("named twice"), qPrintable(d.problem()));
    d.setClassNames("background, cup");
    QCOMPARE(static_cast<int>(d.classes().size()), 2);
    QVERIFY(!QFileInfo::exists(dir.filePath("fresh")));
  }
  // An empty project opens with nothing shown and says how to fill it.
  QVERIFY(window_->newProject(dir.filePath("empty"), "Empty", tof::project::classPreset("seed")));
  QVERIFY(window_->project());
  QCOMPARE(window_->frameCount(), 0);
  QVERIFY(window_->imageView()->image().isNull());
  QVERIFY(window_->windowTitle().startsWith("Empty"));
  window_->openLabelling();
  QVERIFY(window_->labelPanel()->findChild<QPushButton*>("addClass")->isEnabled());  // classes before recordings
  QVERIFY(!window_->labelPanel()->findChild<QPushButton*>("trainButton")->isEnabled());
  QVERIFY(window_->addClass("lid", QColor(10, 20, 30)));
  QVERIFY(tof::project::loadProject(dir.filePath("empty").toStdString()).classes.idOf("lid"));
  // Add Recording to Project: the demo's tabletop recording joins and is shown.
  QVERIFY(window_->addRecordingToProject(tabletop));
  QCOMPARE(window_->frameCount(), tof::io::RecordingReader(tabletop.toStdString()).frameCount());
  QCOMPARE(window_->project()->recordings.size(), size_t(1));
  QVERIFY(!window_->addRecordingToProject(tabletop));  // twice: refused, says so
  QVERIFY2(window_->lastError().contains("already in the project"), qPrintable(window_->lastError()));
  // Paint one stroke (saved into the new project, not the demo), then Save As.
  window_->setStream(Stream::Depth);
  window_->openLabelling();
  window_->labelPanel()->chooseClassRow(1);
  dragThrough(window_->imageView(), {QPoint(30, 130), QPoint(60, 130)});
  const tof::project::Project made = tof::project::loadProject(dir.filePath("empty").toStdString());
  QTRY_VERIFY(tof::project::hasLabels(made, made.recordings[0].id, window_->currentFrame()));
  QSignalSpy saved(window_, &MainWindow::projectSaved);
  QVERIFY(window_->saveProjectAs(dir.filePath("copy")));  // copied in the background
  QVERIFY(!window_->imageView()->paintMode());             // painting waits for the copy
  QVERIFY(saved.wait(tof::test::scaledMs(20000)));
  QCOMPARE(saved.at(0).at(0).toBool(), true);
  QCOMPARE(QString::fromStdString(window_->project()->folder), dir.filePath("copy"));
  QTRY_VERIFY(window_->imageView()->paintMode());
  const tof::project::Project copy = tof::project::loadProject(dir.filePath("copy").toStdString());
  QVERIFY(tof::project::hasLabels(copy, copy.recordings[0].id, window_->currentFrame()));
  // Open Recent lists what was opened, newest first.
  const QStringList recent = window_->recentPaths();
  QVERIFY2(!recent.isEmpty() && recent.front() == QFileInfo(dir.filePath("copy")).absoluteFilePath(), qPrintable(recent.join("; ")));
  QVERIFY(recent.contains(QFileInfo(dir.filePath("empty")).absoluteFilePath()));
  // Remove Recording: the project is empty again, the labels stay on disk.
  QVERIFY(window_->removeShownRecording());
  QCOMPARE(window_->frameCount(), 0);
  QVERIFY(tof::project::loadProject(dir.filePath("copy").toStdString()).recordings.empty());
  QVERIFY(QFileInfo::exists(QString::fromStdString(tof::project::labelFolder(copy, copy.recordings[0].id))));
  QVERIFY(window_->saveScreenshot(screenshotPath("empty_project.png")));
  // File > New Project with a bare recording shown, through the dialog as a user answers it:
  // "Add the recording shown" (ticked) puts it into the new project.
  QVERIFY(window_->openPath(tabletop));
  QVERIFY(!window_->project());
  QTimer::singleShot(200, [&] {
    auto* d = qobject_cast<tof::widgets::NewProjectDialog*>(QApplication::activeModalWidget());
    if (!d) return;
    d->setFolder(dir.filePath("around"));
    QTest::mouseClick(d->findChild<QDialogButtonBox*>()->button(QDialogButtonBox::Ok), Qt::LeftButton);
  });
  window_->openNewProjectDialog();
  QVERIFY(window_->project());
  QCOMPARE(QString::fromStdString(window_->project()->folder), dir.filePath("around"));
  QCOMPARE(window_->project()->recordings.size(), size_t(1));
  QCOMPARE(window_->frameCount(), tof::io::RecordingReader(tabletop.toStdString()).frameCount());
  QVERIFY(window_->openPath(demo));
}

void WorkbenchGuiTest::ownRecordingImportedThenProjectPaintedAndTrained() {
  // The walk a new user takes: a folder of frames from their own RGB-D camera (color/ and depth/
  // PNGs, 16-bit mm, as RealSense tools write them; here made from the demo's table-top frames so
  // the truth is known), imported as a recording of its own, a project made around it with one
  // click, two classes painted, trained, the prediction seen.
  QTemporaryDir dir;
  const std::string src = dir.filePath("my_camera").toStdString();
  const tof::io::RecordingReader demo(demoDir_.filePath("demo/recordings/tabletop").toStdString());
  std::vector<cv::Mat> truth;
  QVERIFY(writeAsImageFolder(demo, 4, src, &truth));
  window_->openImport(QString::fromStdString(src));
  auto* dialog = window_->findChild<tof::widgets::ImportDialog*>("importDialog");
  QVERIFY(dialog);
  QTRY_VERIFY_WITH_TIMEOUT(dialog->hasPlan(), tof::test::scaledMs(10000));
  dialog->findChild<QLineEdit*>("importIntrinsics")->setText("220,220,87.5,71.5");
  for (auto* box : dialog->findChildren<QCheckBox*>())
    if (box->text().contains("open project")) box->setChecked(false);  // a recording of its own
  dialog->setTarget(dir.filePath("imported"));
  QSignalSpy inspected(dialog, &tof::widgets::ImportDialog::inspected);
  dialog->inspect();
  QVERIFY(inspected.wait(tof::test::scaledMs(10000)));
  QSignalSpy finished(dialog, &tof::widgets::ImportDialog::importFinished);
  QTest::mouseClick(dialog->findChild<QPushButton*>("importButton"), Qt::LeftButton);
  QVERIFY(finished.count() > 0 || finished.wait(tof::test::scaledMs(20000)));
  QCOMPARE(finished.first().first().toBool(), true);
  QTRY_COMPARE(window_->frameCount(), 4);
  QVERIFY(!window_->project());  // a bare recording: painting waits for a project

  // The Labels panel offers the project in one click.
  window_->openLabelling();
  window_->setStream(Stream::Depth);
  auto* create = window_->labelPanel()->findChild<QPushButton*>("createProjectForRecording");
  QVERIFY(create);
  QTRY_VERIFY(create->isVisible());
  QVERIFY(!window_->imageView()->paintMode());
  QVERIFY(window_->saveScreenshot(screenshotPath("bare_recording_offers_a_project.png")));
  QTest::mouseClick(create, Qt::LeftButton);
  QVERIFY(window_->project());
  QCOMPARE(QString::fromStdString(window_->project()->folder), dir.filePath("imported-project"));
  QCOMPARE(window_->project()->classes.size(), size_t(2));
  QVERIFY(!create->isVisible());
  QVERIFY(window_->imageView()->paintMode());

  // Paint background along the table and the largest object at its centre, frame 0.
  window_->frameBrowser()->setCurrentFrame(0);
  QTRY_COMPARE(window_->currentFrame(), 0);
  const int object = largestObjectClass(truth[0]);
  double radius = 0;
  const cv::Point deepest = deepestPixelOf(truth[0], object, &radius);
  auto* panel = window_->labelPanel();
  // The panel as a new user finds it (earlier cases changed the brush and the features).
  panel->findChild<QComboBox*>("brushUnit")->setCurrentIndex(0);
  panel->setBrushRadius(2);
  panel->findChild<QComboBox*>("featurePreset")->setCurrentText("texture-depth-0.1");
  panel->chooseClassRow(0);  // background
  dragThrough(window_->imageView(), {QPoint(20, 134), QPoint(60, 136), QPoint(100, 134), QPoint(150, 136)});
  panel->chooseClassRow(1);  // object: a cross over its middle, as a user marks a thing
  const int arm = std::max(2, static_cast<int>(0.6 * radius));
  dragThrough(window_->imageView(), {QPoint(deepest.x - arm, deepest.y), QPoint(deepest.x + arm, deepest.y)});
  dragThrough(window_->imageView(), {QPoint(deepest.x, deepest.y - arm), QPoint(deepest.x, deepest.y + arm)});
  const cv::Mat painted = window_->labels().clone();
  QVERIFY(cv::countNonZero(painted == 1) > 100);
  QVERIFY(cv::countNonZero(painted == 2) > 5);
  QSignalSpy trained(window_, &MainWindow::trainingFinished);
  QTest::mouseClick(panel->findChild<QPushButton*>("trainButton"), Qt::LeftButton);
  QVERIFY2(trained.wait(tof::test::scaledMs(120000)), "training did not finish");
  QVERIFY2(trained.front().front().toBool(), qPrintable(panel->findChild<QLabel*>("trainStatus")->text()));
  const cv::Mat predicted = window_->prediction();
  QVERIFY(!predicted.empty());
  QVERIFY(window_->saveScreenshot(screenshotPath("own_recording_painted_and_trained.png")));
  // The strokes come out as painted, and the object class reaches well beyond its strokes over
  // the object the ground truth outlines (measured: about half of its 1,677 pixels from a cross
  // of ~60 painted ones; 3x the painted count is the floor).
  const auto [right, total] = paintedPredictedAsPainted(painted, predicted);
  QVERIFY2(right >= 0.9 * total, qPrintable(QString("%1 of %2 painted pixels predicted as painted").arg(right).arg(total)));
  int objectRight = 0;
  for (int y = 0; y < predicted.rows; ++y)
    for (int x = 0; x < predicted.cols; ++x)
      objectRight += truth[0].at<std::uint16_t>(y, x) == object && predicted.at<std::uint16_t>(y, x) == 2;
  const int paintedObject = cv::countNonZero(painted == 2);
  QVERIFY2(objectRight >= 3 * paintedObject,
           qPrintable(QString("%1 object pixels predicted as the object from %2 painted").arg(objectRight).arg(paintedObject)));
  // The labels are in the new project, on disk.
  const tof::project::Project made = tof::project::loadProject(dir.filePath("imported-project").toStdString());
  QTRY_VERIFY(tof::project::hasLabels(made, made.recordings[0].id, 0));
  QVERIFY(window_->openPath(demoDir_.filePath("demo")));
}

void WorkbenchGuiTest::projectWithAMovedRecordingOpensAndLocatesIt() {
  QTemporaryDir dir;
  for (const char* name : {"rec_a", "rec_b"}) QVERIFY(tof::test::writeMixRecording(dir.filePath(name), "mix-3"));  // 3 frames (fixture test_recordings)
  tof::project::Project p = tof::project::createProject(dir.filePath("p").toStdString(), "", tof::project::classPreset("seed"));
  tof::project::addRecording(p, dir.filePath("rec_a").toStdString());
  tof::project::addRecording(p, dir.filePath("rec_b").toStdString());
  QVERIFY(QDir().rename(dir.filePath("rec_a"), dir.filePath("moved_a")));
  // The project opens on the recording that is there and says which one is missing.
  QVERIFY(window_->openPath(dir.filePath("p")));
  QCOMPARE(window_->frameCount(), 3);
  const QString said = window_->statusBar()->currentMessage();
  QVERIFY2(said.contains("rec_a") && said.contains("moved"), qPrintable(said));
  // Removing the recording shown when the only other one cannot be read leaves nothing shown
  // (not the removed recording's labels, painted on under the other's id).
  window_->openLabelling();
  QVERIFY(window_->removeShownRecording());
  QCOMPARE(window_->frameCount(), 0);
  QVERIFY(!window_->imageView()->paintMode());
  QCOMPARE(window_->project()->recordings.size(), size_t(1));
  tof::project::Project again = tof::project::loadProject(dir.filePath("p").toStdString());
  tof::project::addRecording(again, dir.filePath("rec_b").toStdString());  // back, for what follows
  QVERIFY(window_->openPath(dir.filePath("p")));
  QCOMPARE(window_->frameCount(), 3);
  // Locating it: a recording of the wrong length is refused, the moved one is taken.
  QVERIFY(tof::test::writeMixRecording(dir.filePath("short"), "mix-2"));
  tof::project::saveLabels(*window_->project(), "rec_a", 2, cv::Mat(144, 176, CV_16UC1, cv::Scalar(1)));
  QVERIFY(!window_->relocateRecording("rec_a", dir.filePath("short")));
  QVERIFY2(window_->lastError().contains("frames"), qPrintable(window_->lastError()));
  QVERIFY(window_->relocateRecording("rec_a", dir.filePath("moved_a")));
  QCOMPARE(window_->frameCount(), 3);
  const tof::project::Project back = tof::project::loadProject(dir.filePath("p").toStdString());
  for (const auto& st : tof::project::recordingStatus(back)) QVERIFY2(st.found, st.problem.c_str());
  QVERIFY(window_->openPath(demoDir_.filePath("demo")));
}

void WorkbenchGuiTest::classMergeReachesTheLabelsOfRemovedAndMovedRecordings() {
  // Labels kept for a removed recording (and a moved one's) must follow a class merge: re-added
  // later, they would otherwise bring back the merged class's id, which a new class may reuse.
  QTemporaryDir dir;
  for (const char* name : {"shown", "removed", "moved"}) QVERIFY(tof::test::writeMixRecording(dir.filePath(name), "mix-2"));  // 2 frames (fixture test_recordings)
  tof::project::Project p = tof::project::createProject(dir.filePath("p").toStdString(), "", tof::project::classPreset("seed"));
  for (const char* name : {"shown", "removed", "moved"}) tof::project::addRecording(p, dir.filePath(name).toStdString());
  cv::Mat threes(144, 176, CV_16UC1, cv::Scalar(0));
  threes(cv::Rect(10, 10, 20, 20)).setTo(3);
  tof::project::saveLabels(p, "removed", 1, threes);
  tof::project::saveLabels(p, "moved", 0, threes);
  tof::project::removeRecording(p, "removed");
  QVERIFY(QDir().rename(dir.filePath("moved"), dir.filePath("elsewhere")));
  QVERIFY(window_->openPath(dir.filePath("p")));
  window_->undoStack()->clear();
  QVERIFY2(window_->mergeClass(3, 2), qPrintable(window_->lastError()));
  QTRY_VERIFY(!window_->isEditingClasses());
  const tof::project::Project after = tof::project::loadProject(dir.filePath("p").toStdString());
  for (const auto& [id, frame] : std::vector<std::pair<std::string, int>>{{"removed", 1}, {"moved", 0}}) {
    const cv::Mat l = tof::project::loadPaintedLabels(after, id, frame);
    QCOMPARE(cv::countNonZero(l == 3), 0);
    QCOMPARE(cv::countNonZero(l == 2), 400);
  }
  window_->undoStack()->undo();
  // Recordings not shown are rewritten on the writing lane, off the GUI thread.
  QTRY_COMPARE(cv::countNonZero(tof::project::loadPaintedLabels(after, "removed", 1) == 3), 400);
  QTRY_COMPARE(cv::countNonZero(tof::project::loadPaintedLabels(after, "moved", 0) == 3), 400);
  QVERIFY(window_->openPath(demoDir_.filePath("demo")));
}

void WorkbenchGuiTest::germanTranslationIsCompiledIn() {
  QTranslator de;
  QVERIFY(de.load(":/i18n/tofworkbench_de.qm"));
  QCOMPARE(de.translate("tof::workbench::MainWindow", "&File"), QString("&Datei"));
  QCOMPARE(de.translate("tof::workbench::FrameDisplay", "Depth"), QString("Tiefe"));  // the 2D view's stream list
}

void WorkbenchGuiTest::labelOverlayBlendsKnownPixels() {
  using tof::imaging::OverlayClassLook;
  // Class 1 red, painted at 0.6, predicted at 0.3; class 2 hidden (weights 0); class 7 unknown (black).
  auto lookOf = [](std::uint16_t id) {
    OverlayClassLook l;
    if (id == 1) l.colour = cv::Vec3b(0, 0, 255), l.painted = 0.6, l.predicted = 0.3;
    if (id == 7) l.painted = 0.5, l.predicted = 0.25;
    return l;
  };
  cv::Mat picture(2, 4, CV_8UC3, cv::Scalar(100, 150, 200));
  cv::Mat painted = (cv::Mat_<std::uint16_t>(2, 4) << 1, 0, 2, 7, 0, 0, 1, 0);
  cv::Mat predicted = (cv::Mat_<std::uint16_t>(2, 4) << 2, 1, 1, 1, 0, 7, 2, 1);
  tof::imaging::OverlayLooks looks(lookOf);
  cv::Mat grid = picture.clone();
  tof::imaging::composeLabelOverlay(grid, painted, predicted, cv::Mat(), looks, cv::Rect(0, 0, 4, 2));
  const cv::Vec3b keep(100, 150, 200), red6(40, 60, 233), red3(70, 105, 217), black5(50, 75, 100), black25(75, 113, 150);
  // round((1 - w) v + w c): 0.4 * 200 + 0.6 * 255 = 233, 0.7 * 150 = 105, 0.75 * 150 + 0.5 = 113 ...
  const cv::Vec3b want[2][4] = {{red6, red3, keep, black5}, {keep, black25, red6, red3}};
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 4; ++x) QVERIFY2(grid.at<cv::Vec3b>(y, x) == want[y][x], qPrintable(QString("grid pixel %1, %2").arg(x).arg(y)));
  // Only inside the region asked for.
  cv::Mat part = picture.clone();
  tof::imaging::composeLabelOverlay(part, painted, predicted, cv::Mat(), looks, cv::Rect(1, 0, 2, 2));
  QVERIFY(part.at<cv::Vec3b>(0, 0) == keep && part.at<cv::Vec3b>(0, 1) == red3 && part.at<cv::Vec3b>(1, 2) == red6 &&
          part.at<cv::Vec3b>(1, 3) == keep);
  // On a colour image (3 x 1 here) each pixel takes the labels of the ToF pixel it shows; -1 none.
  cv::Mat colour(1, 3, CV_8UC3, cv::Scalar(100, 150, 200));
  cv::Mat owners = (cv::Mat_<int>(1, 3) << 0, -1, 5);  // ToF (0, 0) painted 1; ToF (1, 1) predicted 7
  tof::imaging::composeLabelOverlay(colour, painted, predicted, owners, looks, cv::Rect(0, 0, 3, 1));
  QVERIFY(colour.at<cv::Vec3b>(0, 0) == red6 && colour.at<cv::Vec3b>(0, 1) == keep && colour.at<cv::Vec3b>(0, 2) == black25);
}

void WorkbenchGuiTest::cleanupTestCase() { delete window_; }

int main(int argc, char** argv) {
  tof::widgets::setDefaultSurfaceFormatForVtk();
  QStandardPaths::setTestModeEnabled(true);  // Open Recent and other settings stay out of the user's
  tof::test::usePrivateSettings();            // and out of every other test process's
  QApplication app(argc, argv);
  WorkbenchGuiTest t;
  return QTest::qExec(&t, argc, argv);
}

#include "workbench_gui_test.moc"
