// Issue 23's whole loop in the workbench under Xvfb, with real mouse and key events: an object is
// learnt by showing it on one synthetic object-track recording (Learning mode: the user names it,
// clicks it once, steps through the frames; every view is collected and the forest learnt again),
// then another recording of the same two objects (other places, other turns, the other lane each)
// joins the project; the objects on its first frame are named right, and tracking it over the
// recording follows each object with its exported 3D centroid (the workbench's own JSON export)
// within 2 cm of the generator's truth (instances.json: the visible surface's centroid from exact
// pixel-centre rays) on at least 95 % of the frames it is well in view, as tests/core/objects/
// tracking_test.cpp checks for the core's tracker.
#include <QApplication>
#include <QAction>
#include <QComboBox>
#include <QDockWidget>
#include <QFile>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest/QtTest>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "app/workbench/controllers/object_learning.h"
#include "app/workbench/controllers/objects_controller.h"
#include "app/workbench/main_window.h"
#include "app/workbench/reactions/objects_export_reactions.h"
#include "core/objects/collected_views.h"
#include "core/objects/object_model_file.h"
#include "core/project/project.h"
#include "core/synth/generator.h"
#include "core/synth/instance_truth.h"
#include "tests/app/gui_test_support.h"
#include "widgets/browser/frame_browser.h"
#include "widgets/objects/classifier_comparison.h"
#include "widgets/objects/objects_panel.h"
#include "widgets/views/frame_image_view.h"
#include "widgets/views/point_cloud_view.h"
#include "tests/support/timeouts.h"

using tof::test::screenshotPath;
using tof::workbench::MainWindow;
namespace synth = tof::synth;

namespace {

constexpr int kLearnFrames = tof::test::kLearnTrackLearnFrames;  // recording A: each object shown over all of them
constexpr int kTrackFrames = tof::test::kLearnTrackTrackFrames;  // recording B, tracked from end to end
constexpr int kMinPixels = 60;     // "well in view" at 176x144, as the core's tracking test

// Both recordings' settings (trackSettings, seedWithTheSameObjectsSwapped) are in
// tests/app/test_recordings.h: the fixture test_recordings renders them once per run.
using tof::test::objectTrackSettings;
using tof::test::seedWithTheSameObjectsSwapped;
synth::SynthSettings trackSettings(std::uint64_t seed, int frames) { return objectTrackSettings(seed, frames); }

/// The most interior pixel of truth object `id` (its distance transform's peak) on the ToF grid.
QPoint interiorPixel(const cv::Mat& instances, int id) {
  cv::Mat inside = instances == id, distance;
  cv::distanceTransform(inside, distance, cv::DIST_L2, 3);
  cv::Point peak;
  cv::minMaxLoc(distance, nullptr, nullptr, nullptr, &peak);
  return {peak.x, peak.y};
}

/// The truth object most of an outline's pixels see (0: none).
int truthUnder(const tof::widgets::FrameImageView::Outline& o, const cv::Mat& instances) {
  std::map<int, int> votes;
  for (int y = 0; y < instances.rows; ++y)
    for (int x = 0; x < instances.cols; ++x) {
      const QPointF c(x + 0.5, y + 0.5);
      bool in = false;
      for (const QPolygonF& ring : o.rings) in = in || ring.containsPoint(c, Qt::OddEvenFill);
      if (in && instances.at<std::uint16_t>(y, x) > 0) ++votes[instances.at<std::uint16_t>(y, x)];
    }
  int best = 0, most = 0;
  for (const auto& [id, n] : votes)
    if (n > most) best = id, most = n;
  return best;
}

}  // namespace

class ObjectsLearnTrackTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void initTestCase();
  void learnTwoObjectsByShowingThem();
  void anotherRecordingOfThemIsNamedRight();
  void trackingItFollowsTheTruthWithin2Cm();
  void cleanupTestCase();

 private:
  bool waitRecognised(int timeoutMs = 30000);
  /// Learning mode for `name`: typed into the class box, Learn pressed, the object clicked at `pixel`.
  void learn(const QString& name, QPoint pixel);
  void step(int key, int frame);
  void ensureLearnt();
  void ensureSecondRecordingShown();
  bool learnt_ = false, secondShown_ = false;
  QTemporaryDir dir_;
  QString learnFolder_, trackFolder_;
  synth::SynthSettings learnSettings_, trackSettings_;
  QStringList names_;  // recording A's objects 1 and 2, as the generator names them
  MainWindow* window_ = nullptr;
};

bool ObjectsLearnTrackTest::waitRecognised(int timeoutMs) {
  // What the last change asked for has been posted and has run: the workbench idle, nothing pending.
  QElapsedTimer clock;
  clock.start();
  while (tof::test::waitForIdle(window_, static_cast<int>(std::max<qint64>(1, timeoutMs - clock.elapsed()))))
    if (!window_->objectsController()->isRecognising()) return true;
  return false;
}

// Each function runs as a process of its own: a later step of the walk first takes the steps
// before it (their checks included) in this process.
void ObjectsLearnTrackTest::ensureLearnt() {
  if (!learnt_) learnTwoObjectsByShowingThem();
}

void ObjectsLearnTrackTest::ensureSecondRecordingShown() {
  ensureLearnt();
  if (!QTest::currentTestFailed() && !secondShown_) anotherRecordingOfThemIsNamedRight();
}

void ObjectsLearnTrackTest::learn(const QString& name, QPoint pixel) {
  auto* panel = window_->objectsPanel();
  auto* cls = panel->findChild<QComboBox*>("objectsLearnClass");
  QVERIFY(cls && cls->lineEdit());
  cls->lineEdit()->selectAll();
  QTest::keyClicks(cls->lineEdit(), name);
  auto* button = panel->findChild<QPushButton*>("objectsLearn");
  if (button->isChecked()) QTest::mouseClick(button, Qt::LeftButton);
  QTest::mouseClick(button, Qt::LeftButton);
  QVERIFY(window_->objectLearning()->isLearning());
  auto* view = window_->imageView();
  QTest::mouseClick(view, Qt::LeftButton, {}, view->imageToWidget(QPointF(pixel.x() + 0.5, pixel.y() + 0.5)).toPoint());
}

void ObjectsLearnTrackTest::step(int key, int frame) {
  QTest::keyClick(window_->frameBrowser(), static_cast<Qt::Key>(key));
  QTRY_COMPARE_WITH_TIMEOUT(window_->currentFrame(), frame, tof::test::scaledMs(10000));
}

void ObjectsLearnTrackTest::initTestCase() {
  QVERIFY(dir_.isValid());
  qApp->setProperty("tof_no_dialogs", true);
  QSettings("ToFWorkbench", "tofworkbench").remove("objects");  // segmentation settings an earlier run kept
  learnSettings_ = trackSettings(5, kLearnFrames);
  const std::uint64_t other = seedWithTheSameObjectsSwapped(learnSettings_, 100);
  QVERIFY2(other > 0, "no seed holds the same two objects");
  trackSettings_ = trackSettings(other, kTrackFrames);
  for (const auto& p : synth::objectTrackPaths(learnSettings_)) names_ << QString::fromStdString(synth::categoryName(p.category));
  QVERIFY(names_[0] != names_[1]);
  learnFolder_ = dir_.filePath("shown");
  trackFolder_ = dir_.filePath("again");
  // The same settings as the fixture's recordings of these names (tests/app/test_recordings.h).
  QCOMPARE(tof::test::findTestRecording("learn-track-shown")->settings.seed, learnSettings_.seed);
  QCOMPARE(tof::test::findTestRecording("learn-track-again")->settings.seed, trackSettings_.seed);
  QVERIFY(tof::test::writeTestRecording("learn-track-shown", learnFolder_));
  QVERIFY(tof::test::writeTestRecording("learn-track-again", trackFolder_));

  window_ = new MainWindow;
  window_->resize(1400, 860);
  window_->show();
  QVERIFY(QTest::qWaitForWindowExposed(window_));
  QSignalSpy shown(window_, &MainWindow::frameShown);
  QVERIFY(window_->openPath(learnFolder_));
  if (shown.isEmpty()) QVERIFY(shown.wait(tof::test::scaledMs(20000)));
  QVERIFY(window_->createProjectForShownRecording());  // the Labels panel's one click
  QVERIFY(window_->project());
  window_->activateWindow();
  QVERIFY(QTest::qWaitForWindowActive(window_));
  window_->imageView()->setFocus();
  QTest::keyClick(window_->imageView(), Qt::Key_O, Qt::ControlModifier | Qt::ShiftModifier);  // Tools > Objects
  QVERIFY(window_->findChild<QDockWidget*>("objectsDock")->isVisible());
  QVERIFY(waitRecognised());
  QTRY_COMPARE_WITH_TIMEOUT(window_->imageView()->outlines().size(), 2, tof::test::scaledMs(10000));
}

void ObjectsLearnTrackTest::learnTwoObjectsByShowingThem() {
  auto* learning = window_->objectLearning();
  QSignalSpy views(learning, &tof::workbench::ObjectLearningController::viewsChanged);
  QSignalSpy learnt(window_, &MainWindow::objectsLearnt);
  // The first object, clicked once on frame 0 and followed over frames 1..7.
  cv::Mat truth = synth::readInstanceMask(learnFolder_.toStdString(), 0, 176, 144);
  learn(names_[0], interiorPixel(truth, 1));
  QCOMPARE(views.size(), 1);
  for (int f = 1; f < kLearnFrames; ++f) {
    step(Qt::Key_PageDown, f);
    QTRY_COMPARE_WITH_TIMEOUT(views.size(), f + 1, tof::test::scaledMs(20000));
  }
  // The second, clicked on the last frame and followed back to the first.
  truth = synth::readInstanceMask(learnFolder_.toStdString(), kLearnFrames - 1, 176, 144);
  learn(names_[1], interiorPixel(truth, 2));
  QTRY_COMPARE_WITH_TIMEOUT(views.size(), kLearnFrames + 1, tof::test::scaledMs(20000));
  for (int f = kLearnFrames - 2; f >= 0; --f) {
    step(Qt::Key_PageUp, f);
    QTRY_COMPARE_WITH_TIMEOUT(views.size(), 2 * kLearnFrames - f, tof::test::scaledMs(20000));
  }
  QTest::mouseClick(window_->objectsPanel()->findChild<QPushButton*>("objectsLearn"), Qt::LeftButton);  // learning off
  QVERIFY(!learning->isLearning());
  QCOMPARE(window_->objectsPanel()->viewCount(), 2 * kLearnFrames);
  // Every view kept in the project is of the object clicked, once a frame: its mask covers that
  // object's truth in its frame: IoU over 0.5 (another object's view would have 0). Measured: the
  // cup 0.91-0.94; the computer mouse 0.55-0.62, its low sloping rim under the segmentation's
  // 1.2 cm height band above the table.
  const std::string project = window_->project()->folder;
  const auto kept = tof::objects::readCollectedViews(project);
  QCOMPARE(int(kept.size()), 2 * kLearnFrames);
  std::map<std::string, std::set<int>> framesOf;
  for (const auto& v : kept) {
    const int id = v.className == names_[0].toStdString() ? 1 : v.className == names_[1].toStdString() ? 2 : 0;
    QVERIFY2(id > 0, v.className.c_str());
    QVERIFY2(framesOf[v.className].insert(v.frame).second, "a frame's view taken twice");
    const cv::Mat object = synth::readInstanceMask(learnFolder_.toStdString(), v.frame, 176, 144) == id;
    const cv::Mat mask = tof::objects::readCollectedMask(project, v) > 0;
    const double iou = double(cv::countNonZero(object & mask)) / std::max(1, cv::countNonZero(object | mask));
    qInfo("%s frame %d: IoU %.3f", v.className.c_str(), v.frame, iou);
    QVERIFY2(iou > 0.5, qPrintable(QString("%1 on frame %2: IoU %3").arg(QString::fromStdString(v.className)).arg(v.frame).arg(iou)));
  }
  QTRY_VERIFY_WITH_TIMEOUT(!learnt.isEmpty() && learnt.last().at(0).toBool() && !learning->isRetraining(), tof::test::scaledMs(60000));
  QTRY_VERIFY_WITH_TIMEOUT(window_->objectsPanel()->findChild<QLabel*>("objectsModel")->text().contains("Learnt model"),
      tof::test::scaledMs(10000));
  const auto* model = window_->objectsController()->model();
  QVERIFY(model);
  std::set<std::string> classes(model->classifier.classes().begin(), model->classifier.classes().end());
  QCOMPARE(classes, (std::set<std::string>{names_[0].toStdString(), names_[1].toStdString()}));
  QCOMPARE(model->provenance.instances, 2 * kLearnFrames);
  // Saved and loaded again as a file: the same forest, in use from its file. Compare Object
  // Classifiers does not offer it for the reliability (a forest drops no descriptor): the model
  // field is left empty, so that a k-NN is learnt from the views.
  const QString saved = dir_.filePath("learnt.json");
  QVERIFY(window_->saveObjectModel(saved));
  QSignalSpy loaded(window_, &MainWindow::objectsModelLoaded);
  QVERIFY(window_->loadObjectModel(saved));
  QVERIFY(loaded.wait(tof::test::scaledMs(30000)));
  QVERIFY(loaded.last().at(0).toBool());
  QCOMPARE(window_->objectsController()->modelPath(), saved);
  QCOMPARE(window_->objectsController()->model()->classifier.kind(), tof::objects::ObjectClassifierKind::Forest);
  QVERIFY(waitRecognised());
  auto* compare = window_->findChildren<tof::workbench::CompareObjectClassifiersReaction*>().first();
  compare->action()->trigger();
  QVERIFY(compare->dialog()->isVisible());
  QCOMPARE(compare->dialog()->findChild<QLineEdit*>("comparisonModel")->text(), QString());
  compare->dialog()->close();
  learnt_ = true;
}

void ObjectsLearnTrackTest::anotherRecordingOfThemIsNamedRight() {
  ensureLearnt();
  if (QTest::currentTestFailed()) return;
  // File > Add Recording to Project: the second recording is shown, the learnt model kept.
  QSignalSpy shown(window_, &MainWindow::frameShown);
  QVERIFY(window_->addRecordingToProject(trackFolder_));
  if (shown.isEmpty()) QVERIFY(shown.wait(tof::test::scaledMs(20000)));
  QCOMPARE(window_->currentFrame(), 0);
  QVERIFY(window_->objectsController()->model());
  QVERIFY(waitRecognised());
  QTRY_COMPARE_WITH_TIMEOUT(window_->imageView()->outlines().size(), 2, tof::test::scaledMs(10000));
  QVERIFY(waitRecognised());
  // Each outline's caption names the object under it: recording B's object 1 is A's object 2.
  const cv::Mat truth = synth::readInstanceMask(trackFolder_.toStdString(), 0, 176, 144);
  const QStringList truthNames = {names_[1], names_[0]};
  std::set<int> seen;
  for (const auto& o : window_->imageView()->outlines()) {
    const int id = truthUnder(o, truth);
    QVERIFY2(id == 1 || id == 2, qPrintable(o.caption));
    seen.insert(id);
    QVERIFY2(o.caption.startsWith(truthNames[id - 1] + " "), qPrintable(QString("'%1' over the %2").arg(o.caption, truthNames[id - 1])));
  }
  QCOMPARE(seen.size(), size_t(2));
  QVERIFY(window_->saveScreenshot(screenshotPath("objects_learnt_named.png")));
  secondShown_ = true;
}

void ObjectsLearnTrackTest::trackingItFollowsTheTruthWithin2Cm() {
  ensureSecondRecordingShown();
  if (QTest::currentTestFailed()) return;
  QSignalSpy tracked(window_, &MainWindow::objectsTracked);
  auto* button = window_->objectsPanel()->findChild<QPushButton*>("objectsTrack");
  QVERIFY(button && button->isEnabled());
  QTest::mouseClick(button, Qt::LeftButton);
  QVERIFY(tracked.wait(tof::test::scaledMs(120000)));
  QCOMPARE(tracked.last().at(0).toBool(), true);
  QVERIFY2(window_->objectsPanel()->trackingText().startsWith(QString("2 track(s) over %1 frame(s)").arg(kTrackFrames)),
           qPrintable(window_->objectsPanel()->trackingText()));
  window_->frameBrowser()->setCurrentFrame(kTrackFrames / 2);
  QTRY_COMPARE_WITH_TIMEOUT(window_->currentFrame(), kTrackFrames / 2, tof::test::scaledMs(10000));
  QVERIFY(window_->saveScreenshot(screenshotPath("objects_learnt_tracked.png")));
  // The workbench's JSON export against the generator's truth.
  const QString path = dir_.filePath("tracks.json");
  QVERIFY(window_->exportTracks(path));
  QFile file(path);
  QVERIFY(file.open(QIODevice::ReadOnly));
  const nlohmann::json j = nlohmann::json::parse(file.readAll().toStdString());
  QCOMPARE(j.at("format").get<std::string>(), std::string("tofworkbench.object-tracks"));
  const auto& frames = j.at("frames");
  QCOMPARE(int(frames.size()), kTrackFrames);
  const auto truth = synth::readInstanceIndex(trackFolder_.toStdString());
  QCOMPARE(int(truth.size()), kTrackFrames);
  auto centroidOf = [](const nlohmann::json& t) {
    const auto& c = t.at("centroid");
    return Eigen::Vector3d(c[0].get<double>(), c[1].get<double>(), c[2].get<double>());
  };
  // Each truth object's track: the one nearest it on frame 0; it carries the object's class.
  std::map<int, int> trackOf;
  for (const auto& t : frames[0].at("tracks")) {
    QVERIFY(!t.at("centroid").is_null());
    int best = 0;
    double bestD = 1e9;
    for (const auto& o : truth[0])
      if (o.pixels > 0 && (o.centroid - centroidOf(t)).norm() < bestD) bestD = (o.centroid - centroidOf(t)).norm(), best = o.id;
    QVERIFY(best > 0);
    QVERIFY2(!trackOf.count(best), "two tracks start on one object");
    trackOf[best] = t.at("id").get<int>();
    QCOMPARE(QString::fromStdString(t.at("class").get<std::string>()), QString::fromStdString(truth[0][size_t(best - 1)].className));
  }
  QCOMPARE(trackOf.size(), size_t(2));
  for (const auto& [id, track] : trackOf) {
    int visible = 0, within = 0;
    double worst = 0;
    for (int f = 0; f < kTrackFrames; ++f) {
      const auto& o = truth[size_t(f)][size_t(id - 1)];
      QCOMPARE(int(o.id), id);
      if (o.pixels < kMinPixels) continue;
      ++visible;
      for (const auto& t : frames[size_t(f)].at("tracks"))
        if (t.at("id").get<int>() == track && !t.at("centroid").is_null()) {
          const double e = (centroidOf(t) - o.centroid).norm();
          worst = std::max(worst, e);
          within += e <= 0.02;
          QCOMPARE(QString::fromStdString(t.at("class").get<std::string>()), QString::fromStdString(o.className));
        }
    }
    qInfo("truth object %d (%s): %d of %d frames within 2 cm, worst %.4f m", id, truth[0][size_t(id - 1)].className.c_str(), within,
          visible, worst);
    QVERIFY(visible >= kTrackFrames / 2);
    QVERIFY2(within >= 0.95 * visible, qPrintable(QString("truth object %1: %2 of %3 frames within 2 cm (worst %4 m)")
                                                      .arg(id).arg(within).arg(visible).arg(worst, 0, 'f', 4)));
  }
}

void ObjectsLearnTrackTest::cleanupTestCase() {
  delete window_;
  QSettings("ToFWorkbench", "tofworkbench").remove("objects");
}

int main(int argc, char** argv) {
  tof::widgets::setDefaultSurfaceFormatForVtk();
  QStandardPaths::setTestModeEnabled(true);
  tof::test::usePrivateSettings();  // every function a process of its own, two at a time
  QApplication app(argc, argv);
  ObjectsLearnTrackTest t;
  return QTest::qExec(&t, argc, argv);
}

#include "objects_learn_track_test.moc"
