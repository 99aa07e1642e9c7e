// The Objects workspace (Tools > Objects) under Xvfb, driven with real key events: on a synthetic
// object-mix recording (core/synth, made here) every object is found, outlined on the 2D view
// (depth grid and both colour cameras) and boxed in 3D; an object model learnt here from a
// synthetic object-views recording names them; settings re-run it; a broken model file is refused
// with the old model kept; an object-track recording is tracked from end to end, drawn on the
// views and the timeline and exported as the core's tracker writes it. On a real Kinect frame, the UW RGB-D Scenes table_1 recording
// (../shared/data/washington_rgbd_samples/rgbd-scenes/table/table_1, imported here; skipped when
// absent), the objects on the table are found at 640x480.
#include <QApplication>
#include <QCheckBox>
#include <QDir>
#include <QComboBox>
#include <QDockWidget>
#include <QRegularExpression>
#include <QSettings>
#include <QLineEdit>
#include <QListWidget>
#include <QDoubleSpinBox>
#include <QFile>
#include <QLabel>
#include <QPushButton>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QtTest/QtTest>

#include "app/workbench/controllers/object_learning.h"
#include "app/workbench/controllers/objects_controller.h"
#include "app/workbench/main_window.h"
#include "tests/app/gui_test_support.h"
#include "core/importers/import_plan.h"
#include "core/io/recording.h"
#include "core/objects/collected_views.h"
#include "core/objects/labelled_views.h"
#include "core/project/project.h"
#include "core/objects/object_model_file.h"
#include "core/objects/tracking.h"
#include "core/synth/generator.h"
#include "tests/support/test_support.h"
#include "widgets/browser/frame_browser.h"
#include "widgets/browser/timeline_strip.h"
#include "widgets/objects/objects_panel.h"
#include "widgets/views/frame_image_view.h"
#include "widgets/views/point_cloud_view.h"
#include "tests/support/timeouts.h"

using tof::test::screenshotPath;
using tof::workbench::MainWindow;
using tof::workbench::Stream;

namespace {

/// Every outline point inside a w x h image.
bool outlinesInside(const QVector<tof::widgets::FrameImageView::Outline>& outlines, int w, int h) {
  for (const auto& o : outlines)
    for (const QPolygonF& ring : o.rings)
      for (const QPointF& p : ring)
        if (p.x() < 0 || p.y() < 0 || p.x() >= w || p.y() >= h) return false;
  return true;
}

}  // namespace

class ObjectsWorkspaceTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void initTestCase();
  void init();
  void shortcutOpensTheWorkspaceAndOutlinesEveryObject();
  void outlinesFollowTheStreamShown();
  void aModelNamesTheObjects();
  void aSettingChangedFindsThemAgain();
  void nextFrameIsRecognisedToo();
  void brokenModelIsRefusedAndTheOldOneKept();
  void closingThePanelClearsTheViews();
  void trackRecordingFollowsTheObjectsAndExports();
  void learningCollectsViewsAndNamesTheObjects();
  void realKinectFrameOfTheUwTable();
  void cleanupTestCase();

 private:
  bool waitRecognised(int timeoutMs = 30000);
  bool loadModel();           // the k-NN of initTestCase, as aModelNamesTheObjects loads it
  bool openTrackRecording();  // made on first use
  QTemporaryDir dir_;
  QString mix_, model_;
  MainWindow* window_ = nullptr;
  int mixObjects_ = 0;
};

bool ObjectsWorkspaceTest::waitRecognised(int timeoutMs) {
  // What the last change asked for has been posted and has run: the workbench idle, nothing pending.
  QElapsedTimer clock;
  clock.start();
  while (tof::test::waitForIdle(window_, static_cast<int>(std::max<qint64>(1, timeoutMs - clock.elapsed()))))
    if (!window_->objectsController()->isRecognising()) return true;
  return false;
}

void ObjectsWorkspaceTest::init() {
  // Each function runs as a process of its own: the workspace open on the object-mix frame (as
  // the first function leaves it), except for the function that opens it.
  if (QByteArray(QTest::currentTestFunction()) == "shortcutOpensTheWorkspaceAndOutlinesEveryObject") return;
  auto* dock = window_->findChild<QDockWidget*>("objectsDock");
  QVERIFY(dock);
  if (dock->isVisible()) return;
  window_->activateWindow();  // keys reach the window (Xvfb has no window manager to activate it)
  QVERIFY(QTest::qWaitForWindowActive(window_));
  window_->openObjects();
  QVERIFY(waitRecognised());
  mixObjects_ = window_->objectsPanel()->rowCount();
  QVERIFY2(mixObjects_ >= 2 && mixObjects_ <= 3, qPrintable(window_->objectsPanel()->summary()));
}

bool ObjectsWorkspaceTest::loadModel() {
  if (window_->objectsController()->modelPath() == model_) return true;
  QSignalSpy loaded(window_, &MainWindow::objectsModelLoaded);
  return window_->loadObjectModel(model_) && loaded.wait(tof::test::scaledMs(30000)) && loaded.last().at(0).toBool() && waitRecognised();
}

bool ObjectsWorkspaceTest::openTrackRecording() {
  // Two objects sliding and turning on the table over 16 frames (tofcli synth --kind object-track).
  const QString folder = dir_.filePath("track");
  if (!QFileInfo::exists(folder) && !tof::test::writeTestRecording("track-16-seed8", folder)) return false;
  QSignalSpy shown(window_, &MainWindow::frameShown);
  if (!window_->openPath(folder)) return false;
  if (shown.isEmpty() && !shown.wait(tof::test::scaledMs(20000))) return false;
  return waitRecognised();
}

void ObjectsWorkspaceTest::initTestCase() {
  QVERIFY(dir_.isValid());
  qApp->setProperty("tof_no_dialogs", true);
  QSettings("ToFWorkbench", "tofworkbench").remove("objects");  // segmentation settings an earlier session kept
  // The recording shown: object-mix frames (two or three objects each) of the SR4000-like rig
  // (4 frames, seed 21). The model: a k-NN learnt from an object-views recording's truth masks
  // (28 frames, seed 4; 7 categories). Both made once per run by the fixture test_recordings.
  mix_ = dir_.filePath("mix");
  QVERIFY(tof::test::writeMixRecording(mix_, "mix-4-seed21"));
  const QString views = dir_.filePath("views");
  QVERIFY(tof::test::writeTestRecording("views-28-seed4", views));
  model_ = QString::fromStdString(tof::test::knnModelPathBeside(views.toStdString()));
  QVERIFY(QFileInfo::exists(model_));

  window_ = new MainWindow;
  window_->resize(1400, 860);
  window_->show();
  QVERIFY(QTest::qWaitForWindowExposed(window_));
  QSignalSpy shown(window_, &MainWindow::frameShown);
  QVERIFY(window_->openPath(mix_));
  if (shown.isEmpty()) QVERIFY(shown.wait(tof::test::scaledMs(20000)));
}

void ObjectsWorkspaceTest::shortcutOpensTheWorkspaceAndOutlinesEveryObject() {
  auto* dock = window_->findChild<QDockWidget*>("objectsDock");
  QVERIFY(dock);
  QVERIFY(!dock->isVisible());
  QSignalSpy recognised(window_, &MainWindow::objectsRecognised);
  window_->activateWindow();
  QVERIFY(QTest::qWaitForWindowActive(window_));
  window_->imageView()->setFocus();
  QTest::keyClick(window_->imageView(), Qt::Key_O, Qt::ControlModifier | Qt::ShiftModifier);
  QVERIFY(dock->isVisible());
  QVERIFY(recognised.wait(tof::test::scaledMs(30000)));
  QCOMPARE(recognised.last().at(1).toBool(), true);
  auto* panel = window_->objectsPanel();
  mixObjects_ = panel->rowCount();
  QVERIFY2(mixObjects_ >= 2 && mixObjects_ <= 3, qPrintable(QString("%1 objects; %2").arg(mixObjects_).arg(panel->summary())));
  // One outline with its tag per object on the depth image, inside the 176x144 grid.
  const auto outlines = window_->imageView()->outlines();
  QCOMPARE(outlines.size(), mixObjects_);
  QVERIFY(outlinesInside(outlines, 176, 144));
  for (const auto& o : outlines) QVERIFY2(o.caption.startsWith("object "), qPrintable(o.caption));  // no model yet
  // One box (12 edges) and one tag per object in 3D.
  QCOMPARE(window_->cloudView()->captionCount(), mixObjects_);
  QVERIFY(panel->summary().contains("found in"));
  QVERIFY(window_->saveScreenshot(screenshotPath("objects_found.png")));
}

void ObjectsWorkspaceTest::outlinesFollowTheStreamShown() {
  // On each colour camera's 640x480 image the objects are outlined in its own pixels.
  for (int camera : {0, 1}) {
    window_->setStream(Stream::Colour, camera);
    const auto outlines = window_->imageView()->outlines();
    QCOMPARE(outlines.size(), mixObjects_);
    QVERIFY(outlinesInside(outlines, 640, 480));
    QVERIFY(!outlines.isEmpty());
    // Colour pixels are about 3.6 x the ToF's: a colour outline spans more than its depth one.
    QRectF box;
    for (const QPolygonF& r : outlines.front().rings) box = box.united(r.boundingRect());
    QVERIFY2(box.width() > 20, qPrintable(QString::number(box.width())));
  }
  window_->setStream(Stream::Depth);
  QCOMPARE(window_->imageView()->outlines().size(), mixObjects_);
}

void ObjectsWorkspaceTest::aModelNamesTheObjects() {
  QSignalSpy loaded(window_, &MainWindow::objectsModelLoaded);
  QSignalSpy recognised(window_, &MainWindow::objectsRecognised);
  QVERIFY(window_->loadObjectModel(model_));
  QVERIFY(loaded.wait(tof::test::scaledMs(30000)));
  QCOMPARE(loaded.last().at(0).toBool(), true);
  if (recognised.isEmpty()) QVERIFY(recognised.wait(tof::test::scaledMs(30000)));
  QVERIFY(waitRecognised());
  auto* table = window_->objectsPanel()->findChild<QTableWidget*>("objectsTable");
  QCOMPARE(table->rowCount(), mixObjects_);
  for (int r = 0; r < table->rowCount(); ++r) {
    const QString cls = table->item(r, 1)->text();
    QVERIFY2(!cls.startsWith("object"), qPrintable(cls));
    QVERIFY2(table->item(r, 2)->text().endsWith("%"), qPrintable(table->item(r, 2)->text()));
  }
  for (const auto& o : window_->imageView()->outlines()) QVERIFY2(o.caption.endsWith("%"), qPrintable(o.caption));
  QVERIFY(window_->objectsPanel()->findChild<QLabel*>("objectsModel")->text().contains("objects.json"));
  QVERIFY(window_->objectsPanel()->summary().contains("named in"));
  QVERIFY(window_->saveScreenshot(screenshotPath("objects_named.png")));
}

void ObjectsWorkspaceTest::aSettingChangedFindsThemAgain() {
  // "Largest object" down to 2 cm: every object on the table is larger, so none is left; typed
  // into the spin box as a user does.
  auto* maxSize = window_->objectsPanel()->findChild<QDoubleSpinBox*>("objectsMaxSize");
  QVERIFY(maxSize);
  const double before = maxSize->value();
  QSignalSpy recognised(window_, &MainWindow::objectsRecognised);
  maxSize->setFocus();
  maxSize->selectAll();
  QTest::keyClicks(maxSize, "2");
  QTest::keyClick(maxSize, Qt::Key_Return);
  QVERIFY(recognised.wait(tof::test::scaledMs(30000)));
  QVERIFY(waitRecognised());
  QCOMPARE(window_->objectsPanel()->rowCount(), 0);
  QVERIFY2(window_->objectsPanel()->summary().startsWith("No objects"), qPrintable(window_->objectsPanel()->summary()));
  QVERIFY(window_->imageView()->outlines().isEmpty());
  QCOMPARE(window_->cloudView()->captionCount(), 0);
  maxSize->setValue(before);
  QVERIFY(waitRecognised());
  QCOMPARE(window_->objectsPanel()->rowCount(), mixObjects_);
}

void ObjectsWorkspaceTest::nextFrameIsRecognisedToo() {
  QSignalSpy recognised(window_, &MainWindow::objectsRecognised);
  window_->frameBrowser()->setFocus();
  QTest::keyClick(window_, Qt::Key_PageDown);
  QTRY_COMPARE_WITH_TIMEOUT(window_->currentFrame(), 1, tof::test::scaledMs(10000));
  QVERIFY(recognised.wait(tof::test::scaledMs(30000)) || !recognised.isEmpty());
  QVERIFY(waitRecognised());
  QCOMPARE(recognised.last().at(0).toInt(), 1);
  const int n = window_->objectsPanel()->rowCount();
  QVERIFY2(n >= 2 && n <= 3, qPrintable(window_->objectsPanel()->summary()));
  QCOMPARE(window_->imageView()->outlines().size(), n);
}

void ObjectsWorkspaceTest::brokenModelIsRefusedAndTheOldOneKept() {
  QVERIFY(loadModel());
  const QString broken = dir_.filePath("broken.json");
  QFile f(broken);
  QVERIFY(f.open(QIODevice::WriteOnly));
  f.write("{\"format\": \"tofworkbench.object-classifier\", \"version\": 1, \"classes\": [");  // cut short
  f.close();
  QSignalSpy loaded(window_, &MainWindow::objectsModelLoaded);
  QVERIFY(window_->loadObjectModel(broken));
  QVERIFY(loaded.wait(tof::test::scaledMs(30000)));
  QCOMPARE(loaded.last().at(0).toBool(), false);
  QVERIFY2(window_->lastError().contains("broken.json"), qPrintable(window_->lastError()));
  QCOMPARE(window_->objectsController()->modelPath(), model_);  // the model loaded before stays
  QVERIFY(window_->objectsPanel()->findChild<QLabel*>("objectsModel")->text().contains("objects.json"));
}

void ObjectsWorkspaceTest::closingThePanelClearsTheViews() {
  auto* dock = window_->findChild<QDockWidget*>("objectsDock");
  dock->close();
  QVERIFY(window_->imageView()->outlines().isEmpty());
  QCOMPARE(window_->cloudView()->captionCount(), 0);
  // Opened again from the menu: back at once for the frame it had found.
  window_->openObjects();
  QVERIFY(waitRecognised());
  QVERIFY(!window_->imageView()->outlines().isEmpty());
}

void ObjectsWorkspaceTest::trackRecordingFollowsTheObjectsAndExports() {
  QVERIFY(loadModel());
  QVERIFY(openTrackRecording());
  const QString folder = dir_.filePath("track");
  QSignalSpy tracked(window_, &MainWindow::objectsTracked);
  auto* button = window_->objectsPanel()->findChild<QPushButton*>("objectsTrack");
  QVERIFY(button && button->isEnabled());
  QTest::mouseClick(button, Qt::LeftButton);
  QVERIFY(tracked.wait(tof::test::scaledMs(120000)));
  QCOMPARE(tracked.last().at(0).toBool(), true);
  const QString text = window_->objectsPanel()->trackingText();
  QVERIFY2(text.startsWith("2 track(s) over 16 frame(s)"), qPrintable(text));
  // A bar per track on the timeline, a window per track on the frame shown.
  QCOMPARE(window_->timeline()->laneCount(), 2);
  QTRY_COMPARE_WITH_TIMEOUT(window_->imageView()->outlines().size(), 2, tof::test::scaledMs(5000));
  for (const auto& o : window_->imageView()->outlines()) QVERIFY2(o.caption.startsWith("#"), qPrintable(o.caption));
  window_->frameBrowser()->setCurrentFrame(10);
  QTRY_COMPARE_WITH_TIMEOUT(window_->currentFrame(), 10, tof::test::scaledMs(10000));
  QVERIFY(!window_->imageView()->outlines().isEmpty());
  QVERIFY(window_->saveScreenshot(screenshotPath("objects_tracks.png")));
  // The export is what the core's tracker writes for the same recording, model and settings
  // (tofcli objects track runs the same code).
  const QString csv = dir_.filePath("tracks.csv");
  QVERIFY(window_->exportTracks(csv));
  const tof::io::RecordingReader reader(folder.toStdString());
  auto model = std::make_shared<tof::objects::ObjectModel>(tof::objects::readObjectModel(model_.toStdString()));
  const auto run = tof::objects::trackRecording([&](int i) { return reader.readFrame(i); }, reader.frameCount(), reader.rig(),
                                                std::shared_ptr<const tof::objects::ObjectClassifier>(model, &model->classifier),
                                                window_->objectsPanel()->settings(), {});
  QFile written(csv);
  QVERIFY(written.open(QIODevice::ReadOnly));
  QCOMPARE(written.readAll().toStdString(), tof::objects::tracksToCsv(run));
  QCOMPARE(run.frames.size(), size_t(16));
  // Hiding the tracks gives the frame's own detections back.
  window_->objectsPanel()->findChild<QCheckBox*>("objectsShowTracks")->click();
  QCOMPARE(window_->timeline()->laneCount(), 0);
  QVERIFY(waitRecognised());
  for (const auto& o : window_->imageView()->outlines()) QVERIFY2(!o.caption.startsWith("#"), qPrintable(o.caption));
  window_->objectsPanel()->findChild<QCheckBox*>("objectsShowTracks")->click();
  QCOMPARE(window_->timeline()->laneCount(), 2);
}

/// Clicks the middle of outline `k` of the 2D view (the object's box centre, inside it for the
/// convex objects of the synthetic scenes).
void clickOutline(tof::widgets::FrameImageView* view, int k) {
  const auto outlines = view->outlines();
  QRectF box;
  for (const QPolygonF& r : outlines[k].rings) box = box.united(r.boundingRect());
  QTest::mouseClick(view, Qt::LeftButton, {}, view->imageToWidget(box.center()).toPoint());
}

void ObjectsWorkspaceTest::learningCollectsViewsAndNamesTheObjects() {
  // The object-track recording (of the test before), in a project made for it (Labels panel's one click).
  if (window_->frameCount() != 16) QVERIFY(openTrackRecording());  // the mix has 4 frames, the track 16
  QVERIFY(window_->createProjectForShownRecording());
  QVERIFY(window_->project());
  const std::string project = window_->project()->folder;
  auto* panel = window_->objectsPanel();
  auto* showTracks = panel->findChild<QCheckBox*>("objectsShowTracks");
  if (showTracks->isChecked()) showTracks->click();  // the frame's own detections, to click on
  window_->frameBrowser()->setCurrentFrame(0);
  QTRY_COMPARE_WITH_TIMEOUT(window_->currentFrame(), 0, tof::test::scaledMs(10000));
  QVERIFY(waitRecognised());
  QTRY_COMPARE_WITH_TIMEOUT(window_->imageView()->outlines().size(), 2, tof::test::scaledMs(10000));
  auto* learning = window_->objectLearning();
  QListWidget* list = nullptr;
  QSignalSpy views(learning, &tof::workbench::ObjectLearningController::viewsChanged);
  auto learn = [&](const QString& name, int outline) {
    auto* cls = panel->findChild<QComboBox*>("objectsLearnClass");
    cls->lineEdit()->selectAll();
    QTest::keyClicks(cls->lineEdit(), name);
    auto* button = panel->findChild<QPushButton*>("objectsLearn");
    if (button->isChecked()) QTest::mouseClick(button, Qt::LeftButton);
    QTest::mouseClick(button, Qt::LeftButton);
    QVERIFY(learning->isLearning());
    clickOutline(window_->imageView(), outline);
  };
  // The first object, marked once on frame 0, then followed over frames 1-3.
  learn("teapot", 0);
  QCOMPARE(views.size(), 1);
  for (int f = 1; f <= 3; ++f) {
    QTest::keyClick(window_->frameBrowser(), Qt::Key_PageDown);
    QTRY_COMPARE_WITH_TIMEOUT(window_->currentFrame(), f, tof::test::scaledMs(10000));
    QTRY_COMPARE_WITH_TIMEOUT(views.size(), f + 1, tof::test::scaledMs(20000));
  }
  QCOMPARE(panel->viewCount(), 4);
  QVERIFY2(panel->learningText().contains("4 view(s)"), qPrintable(panel->learningText()));
  // One class only: nothing learnt yet. The second object, on frame 3.
  QSignalSpy learnt(window_, &MainWindow::objectsLearnt);
  learn("vase", 1);
  QTRY_COMPARE_WITH_TIMEOUT(views.size(), 5, tof::test::scaledMs(20000));
  QTest::keyClick(window_->frameBrowser(), Qt::Key_PageDown);
  QTRY_COMPARE_WITH_TIMEOUT(views.size(), 6, tof::test::scaledMs(20000));
  // Learnt from both: the frame's objects are named by what the user called them.
  QTRY_VERIFY_WITH_TIMEOUT(!learnt.isEmpty() && learnt.last().at(0).toBool(), tof::test::scaledMs(60000));
  QVERIFY(waitRecognised());
  QTRY_VERIFY_WITH_TIMEOUT(window_->objectsPanel()->findChild<QLabel*>("objectsModel")->text().contains("Learnt model"),
      tof::test::scaledMs(10000));
  QVERIFY(waitRecognised());
  QStringList names;
  for (const auto& o : window_->imageView()->outlines()) names << o.caption;
  QVERIFY2(names.join(" ").contains("teapot") && names.join(" ").contains("vase"), qPrintable(names.join(", ")));
  // The teapot shown again under another name: learnt, and the panel says the model knows it.
  const int before = views.size();
  learn("kettle", names.indexOf(QRegularExpression("^teapot.*")));
  QTRY_COMPARE_WITH_TIMEOUT(views.size(), before + 1, tof::test::scaledMs(20000));
  QVERIFY2(panel->learningText().contains("takes it for a teapot"), qPrintable(panel->learningText()));
  QTest::mouseClick(panel->findChild<QPushButton*>("objectsLearn"), Qt::LeftButton);  // learning off
  list = panel->findChild<QListWidget*>("objectsViews");
  list->setCurrentRow(list->count() - 1);
  QTest::mouseClick(panel->findChild<QPushButton*>("objectsRejectView"), Qt::LeftButton);  // the kettle view goes again
  QTRY_COMPARE_WITH_TIMEOUT(panel->viewCount(), 6, tof::test::scaledMs(5000));
  // Every view was kept in the project as it was taken; rejecting one removes it there too.
  QCOMPARE(tof::objects::readCollectedViews(project).size(), size_t(6));
  list = panel->findChild<QListWidget*>("objectsViews");
  list->setCurrentRow(0);
  list->setFocus();
  QTest::keyClick(list, Qt::Key_Delete);
  QCOMPARE(panel->viewCount(), 5);
  QCOMPARE(tof::objects::readCollectedViews(project).size(), size_t(5));
  QVERIFY(window_->saveScreenshot(screenshotPath("objects_learning.png")));
  // The learnt model saved is one tofcli reads.
  const QString saved = dir_.filePath("learnt.json");
  QTRY_VERIFY_WITH_TIMEOUT(!learning->isRetraining(), tof::test::scaledMs(60000));
  QVERIFY(window_->saveObjectModel(saved));
  const auto m = tof::objects::readObjectModel(saved.toStdString());
  QCOMPARE(m.classifier.classes(), (std::vector<std::string>{"teapot", "vase"}));
  QVERIFY(!learning->isLearning());  // switched off above
}

void ObjectsWorkspaceTest::realKinectFrameOfTheUwTable() {
  const std::string data = tof::test::sharedDataDir();
  const std::string source = data + "/washington_rgbd_samples/rgbd-scenes/table/table_1";
  if (data.empty() || !QDir(QString::fromStdString(source)).exists())
    QSKIP("needs ../shared/data/washington_rgbd_samples/rgbd-scenes/table/table_1 (absent here)");
  const std::string out = dir_.filePath("uw_table_1").toStdString();
  tof::importers::ImportOptions options;
  tof::importers::importRecording(tof::importers::planImport(source, options), out);
  // The synthetic model's classes mean nothing here: found, not named.
  QTest::mouseClick(window_->objectsPanel()->findChild<QPushButton*>("objectsClearModel"), Qt::LeftButton);
  QVERIFY(window_->objectsController()->modelPath().isEmpty());
  QSignalSpy shown(window_, &MainWindow::frameShown);
  QVERIFY(window_->openPath(QString::fromStdString(out)));
  if (shown.isEmpty()) QVERIFY(shown.wait(tof::test::scaledMs(20000)));
  // The 3D view draws this recording's cloud (283,355 valid points of 307,200 in frame 0) at
  // once, in depth colours while its colour is registered, not the last recording's 176x144 one.
  QVERIFY2(window_->cloudView()->pointCount() > 200000, qPrintable(QString::number(window_->cloudView()->pointCount())));
  // Frame 40, where the camera has turned to see the whole table.
  QSignalSpy registered(window_, &MainWindow::colourRegistered);
  window_->frameBrowser()->setCurrentFrame(40);
  QTRY_COMPARE_WITH_TIMEOUT(window_->currentFrame(), 40, tof::test::scaledMs(20000));
  QVERIFY(waitRecognised());
  auto* panel = window_->objectsPanel();
  // table_1 frame 40: bowls, caps, cereal boxes, coffee mugs and soda cans on the table (the UW
  // annotations box 5 to 9 objects in these frames; segmentation finds them and some clutter).
  QVERIFY2(panel->rowCount() >= 5, qPrintable(panel->summary()));
  QVERIFY(outlinesInside(window_->imageView()->outlines(), 640, 480));
  QCOMPARE(window_->imageView()->outlines().size(), panel->rowCount());
  for (const auto& o : window_->imageView()->outlines()) QVERIFY2(o.caption.startsWith("object "), qPrintable(o.caption));
  if (window_->colourRegistrationPending()) QVERIFY(registered.wait(tof::test::scaledMs(20000)));  // the 3D view waits for it
  QVERIFY(window_->saveScreenshot(screenshotPath("objects_uw_table.png")));
}

void ObjectsWorkspaceTest::cleanupTestCase() { delete window_; }

int main(int argc, char** argv) {
  tof::widgets::setDefaultSurfaceFormatForVtk();
  QStandardPaths::setTestModeEnabled(true);
  tof::test::usePrivateSettings();  // every function a process of its own, two at a time
  QApplication app(argc, argv);
  ObjectsWorkspaceTest t;
  return QTest::qExec(&t, argc, argv);
}

#include "objects_workspace_test.moc"
