// Opening a project while a class edit is being written never waits on the GUI thread (issue 22
// item 3). A merge rewrites every label file of the project on the writing lane (~20 ms a frame
// at 640x480), and the project open before is closed only after the writes posted for it (its
// journal's checkpoints among them). The open now waits for the lane through
// TaskScheduler::afterWrites and goes on on the GUI thread. The lane is held here on a latch
// posted before the merge: on the code before, openPath returned only when the watchdog had
// released it (10 s). Under Xvfb, one CTest entry per function (open_during_class_edit_gui_*).
#include <QApplication>
#include <QElapsedTimer>
#include <QSignalSpy>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTimer>
#include <QtTest/QtTest>
#include <chrono>
#include <memory>
#include <thread>

#include "app/workbench/main_window.h"
#include "core/labels/class_table.h"
#include "core/project/project.h"
#include "core/project/project_setup.h"
#include "tests/app/gui_test_support.h"
#include "tests/support/latch.h"
#include "widgets/common/task_scheduler.h"
#include "tests/support/timeouts.h"

using tof::test::Latch;
using tof::workbench::MainWindow;

namespace {

constexpr int kFrames = 3;               // mix-3
constexpr int kClass3Pixels = 40 * 30;   // painted class 3 on each frame
constexpr int kClass2Pixels = 20 * 20;   // painted class 2 on each frame

}  // namespace

class OpenDuringClassEditTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void initTestCase();
  void init();
  void openDuringAClassMergeReturnsAtOnceAndTheLastOneAskedForOpens();
  void reopeningTheSameProjectDuringAMergeOpensItMerged();
  void quittingWhileAnOpenWaitsWritesTheMergeWhole();
  void cleanup();

 private:
  /// A project of the "seed" classes in `name` with the recording, every frame painted with
  /// class 3 and class 2.
  QString makeProject(const QString& name) {
    const QString folder = dir_.filePath(name);
    tof::project::Project p = tof::project::createProject(folder.toStdString(), name.toStdString(), tof::project::classPreset("seed"));
    tof::project::addRecording(p, recording_.toStdString());
    for (int f = 0; f < kFrames; ++f) {
      cv::Mat l(144, 176, CV_16UC1, cv::Scalar(0));
      l(cv::Rect(10 + f, 10, 40, 30)).setTo(3);
      l(cv::Rect(100, 60 + f, 20, 20)).setTo(2);
      tof::project::saveLabels(p, p.recordings.front().id, f, l);
    }
    return folder;
  }
  /// Opens `folder` and waits for its first frame on screen.
  bool open(const QString& folder) {
    QSignalSpy shown(window_, &MainWindow::frameShown);
    if (!window_->openPath(folder)) return false;
    return !shown.isEmpty() || shown.wait(tof::test::scaledMs(20000));
  }
  /// Class 3 merged into 2 in every label file of `folder`, each file whole: no pixel of 3 left,
  /// every one of them and of 2 now 2, and class 3 gone from the table.
  static QString mergedOnDisk(const QString& folder) {
    const tof::project::Project p = tof::project::loadProject(folder.toStdString());
    if (p.classes.find(3)) return "class 3 is still in the project's class table";
    for (int f = 0; f < kFrames; ++f) {
      const cv::Mat l = tof::project::loadPaintedLabels(p, p.recordings.front().id, f);
      const int threes = cv::countNonZero(l == 3), twos = cv::countNonZero(l == 2);
      if (threes != 0 || twos != kClass3Pixels + kClass2Pixels)
        return QString("frame %1: %2 pixels of class 3 and %3 of class 2 (expected 0 and %4)").arg(f).arg(threes).arg(twos).arg(kClass3Pixels + kClass2Pixels);
    }
    return {};
  }
  tof::widgets::TaskScheduler* tasks() const { return window_->findChild<tof::widgets::TaskScheduler*>(); }
  /// Holds the writing lane with a write on a latch (released by the test, or after 10 s so that
  /// the code before, which waits for the lane on the GUI thread, ends too), then merges class 3
  /// into 2 behind it.
  std::shared_ptr<Latch> holdLaneAndMerge() {
    auto latch = std::make_shared<Latch>(std::chrono::seconds(10));
    tasks()->write([latch] { latch->through([] {}); });
    if (!window_->mergeClass(3, 2)) return nullptr;
    return latch;
  }

  QTemporaryDir dir_;
  QString recording_;
  MainWindow* window_ = nullptr;
};

void OpenDuringClassEditTest::initTestCase() {
  tof::test::usePrivateSettings();
  QVERIFY(dir_.isValid());
  qApp->setProperty("tof_no_dialogs", true);
  recording_ = dir_.filePath("rec");
  QVERIFY(tof::test::writeMixRecording(recording_, "mix-3"));  // made once per run (fixture test_recordings)
}

void OpenDuringClassEditTest::init() {
  window_ = new MainWindow;
  window_->resize(1400, 900);
  window_->show();
  QVERIFY(QTest::qWaitForWindowExposed(window_));
  QVERIFY(tasks());
}

void OpenDuringClassEditTest::openDuringAClassMergeReturnsAtOnceAndTheLastOneAskedForOpens() {
  const QString a = makeProject("a"), b = makeProject("b"), c = makeProject("c");
  QVERIFY(open(a));
  const auto latch = holdLaneAndMerge();
  QVERIFY2(latch, qPrintable(window_->lastError()));
  QVERIFY(window_->isEditingClasses());

  QElapsedTimer clock;
  clock.start();
  QVERIFY(window_->openPath(b));
  const qint64 openMs = clock.elapsed();
  QVERIFY2(latch->finished() == 0, qPrintable(QString("opening b returned only after the writing lane was released (%1 ms)").arg(openMs)));
  qInfo("openPath returned after %lld ms with the merge held", static_cast<long long>(openMs));
  // a stays open, and the status bar says what the open waits for.
  QCOMPARE(QString::fromStdString(window_->project()->folder), a);
  QVERIFY2(window_->statusBar()->currentMessage().contains("before opening b"), qPrintable(window_->statusBar()->currentMessage()));

  // The GUI thread runs meanwhile: a timer fires.
  int ticks = 0;
  QTimer timer;
  connect(&timer, &QTimer::timeout, [&] { ++ticks; });
  timer.start(10);
  QTRY_VERIFY_WITH_TIMEOUT(ticks >= 5, tof::test::scaledMs(5000));
  QCOMPARE(latch->finished(), 0);

  // Another open asked for during the wait replaces it.
  QVERIFY(window_->openPath(c));
  QCOMPARE(QString::fromStdString(window_->project()->folder), a);
  QVERIFY(window_->statusBar()->currentMessage().contains("before opening c"));

  latch->release();
  QTRY_COMPARE_WITH_TIMEOUT(QString::fromStdString(window_->project()->folder), c, tof::test::scaledMs(15000));
  QVERIFY(tof::test::waitForIdle(window_));
  const QString merged = mergedOnDisk(a);
  QVERIFY2(merged.isEmpty(), qPrintable(merged));
  // c opened as it was (not merged), and b never opened.
  QVERIFY(window_->project()->classes.find(3));
  QCOMPARE(window_->frameCount(), kFrames);
  const QStringList recent = window_->recentPaths();
  QVERIFY(!recent.isEmpty());
  QCOMPARE(recent.front(), QFileInfo(c).absoluteFilePath());
  QVERIFY(!recent.contains(QFileInfo(b).absoluteFilePath()));
  QVERIFY2(window_->statusBar()->currentMessage().startsWith("Opened"), qPrintable(window_->statusBar()->currentMessage()));
}

void OpenDuringClassEditTest::reopeningTheSameProjectDuringAMergeOpensItMerged() {
  // The project closed after its writes: opened again, it shows the merge (its classes and the
  // shown frame's labels) and its journal brings nothing from before the merge back.
  const QString a = makeProject("a");
  QVERIFY(open(a));
  const auto latch = holdLaneAndMerge();
  QVERIFY2(latch, qPrintable(window_->lastError()));
  QVERIFY(window_->openPath(a));
  QCOMPARE(latch->finished(), 0);
  latch->release();
  QTRY_VERIFY_WITH_TIMEOUT(!window_->isEditingClasses() && window_->statusBar()->currentMessage().startsWith("Opened"),
      tof::test::scaledMs(15000));
  QVERIFY(tof::test::waitForIdle(window_));
  QVERIFY(!window_->project()->classes.find(3));
  QCOMPARE(cv::countNonZero(window_->labels() == 3), 0);
  QCOMPARE(cv::countNonZero(window_->labels() == 2), kClass3Pixels + kClass2Pixels);
  const QString merged = mergedOnDisk(a);
  QVERIFY2(merged.isEmpty(), qPrintable(merged));
}

void OpenDuringClassEditTest::quittingWhileAnOpenWaitsWritesTheMergeWhole() {
  const QString a = makeProject("a"), b = makeProject("b");
  QVERIFY(open(a));
  const auto latch = holdLaneAndMerge();
  QVERIFY2(latch, qPrintable(window_->lastError()));
  QVERIFY(window_->openPath(b));
  QCOMPARE(latch->finished(), 0);
  // The window goes while the lane is held: its bounded wait at quit lets the merge finish.
  std::thread releaser([latch] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    latch->release();
  });
  delete window_;
  window_ = nullptr;
  releaser.join();
  QCOMPARE(latch->finished(), 1);
  QCoreApplication::processEvents();  // the waiting open's continuation finds nothing to open
  const QString merged = mergedOnDisk(a);
  QVERIFY2(merged.isEmpty(), qPrintable(merged));
}

void OpenDuringClassEditTest::cleanup() {
  delete window_;
  window_ = nullptr;
  for (const char* name : {"a", "b", "c"}) QDir(dir_.filePath(name)).removeRecursively();
}

QTEST_MAIN(OpenDuringClassEditTest)
#include "open_during_class_edit_test.moc"
