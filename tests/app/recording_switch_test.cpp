// Switching recordings never waits on the GUI thread for a frame being read (issue 22 item 3):
// the frame cache of the recording before, whose loading thread may be inside a read (tens of ms
// at 640x480, hundreds for 4K colour, a stuck network disk: longer), is let go in the background,
// and only quitting waits for it. A read held on a latch (ProjectController::setFrameRead) shows
// it: on the code before, opening the next recording returned only when the watchdog had
// released the read. Under Xvfb, one CTest entry per function (recording_switch_gui_*).
#include <QApplication>
#include <QElapsedTimer>
#include <QMouseEvent>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QtTest/QtTest>
#include <chrono>
#include <memory>
#include <set>
#include <string>
#include <thread>

#include "app/workbench/controllers/project_controller.h"
#include "app/workbench/main_window.h"
#include "core/io/frame.h"
#include "core/io/recording.h"
#include "tests/app/gui_test_support.h"
#include "tests/support/latch.h"
#include "widgets/browser/frame_browser.h"
#include "widgets/browser/timeline_strip.h"
#include "tests/support/timeouts.h"

using tof::workbench::MainWindow;
using tof::workbench::ProjectController;

namespace {

/// Holds every read of a frame other than 0 of the recordings in `folders` on a latch until
/// release() (or, so that the code before finishes too, 10 s). Frame 0 is read at once: the
/// workbench waits for a recording's first frame when it shows it.
class HeldReads {
 public:
  explicit HeldReads(std::set<std::string> folders) : folders_(std::move(folders)) {}

  ProjectController::FrameRead read(const std::shared_ptr<HeldReads>& self) const {
    return [self](const tof::io::RecordingReader& reader, int i) {
      if (i == 0 || self->folders_.count(reader.folder()) == 0) return reader.readFrame(i);
      return self->latch_.through([&] { return reader.readFrame(i); });
    };
  }
  void release() { latch_.release(); }
  int entered() const { return latch_.entered(); }
  int finished() const { return latch_.finished(); }

 private:
  const std::set<std::string> folders_;
  tof::test::Latch latch_{std::chrono::seconds(10)};
};

}  // namespace

class RecordingSwitchTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void initTestCase();
  void init();
  void switchingRecordingsDoesNotWaitForAFrameBeingRead();
  void switchingBackAndForthQuicklyShowsTheLastOne();
  void quittingWaitsForTheFrameStillBeingRead();
  void cleanup();

 private:
  /// Opens `folder` and waits for its first frame on screen.
  bool open(const QString& folder) {
    QSignalSpy shown(window_, &MainWindow::frameShown);
    if (!window_->openPath(folder)) return false;
    return !shown.isEmpty() || shown.wait(tof::test::scaledMs(20000));
  }
  /// The timeline pressed (scrubbing) or released at the x of frame `frame` of `frames`.
  void timelineMouse(QEvent::Type type, int frame, int frames) {
    auto* timeline = window_->timeline();
    const double x = 4.0 + frame * (timeline->width() - 8.0) / std::max(1, frames - 1);
    const QPointF at(x, timeline->height() / 2.0);
    QMouseEvent e(type, at, timeline->mapToGlobal(at), Qt::LeftButton, type == QEvent::MouseButtonRelease ? Qt::NoButton : Qt::LeftButton,
                  Qt::NoModifier);
    QApplication::sendEvent(timeline, &e);
  }
  void hold(const std::set<std::string>& folders) {
    held_ = std::make_shared<HeldReads>(folders);
    window_->findChild<ProjectController*>()->setFrameRead(held_->read(held_));
  }

  QTemporaryDir dir_;
  QString a_, b_;  // 2 and 3 frames
  MainWindow* window_ = nullptr;
  std::shared_ptr<HeldReads> held_;
};

void RecordingSwitchTest::initTestCase() {
  tof::test::usePrivateSettings();
  QVERIFY(dir_.isValid());
  qApp->setProperty("tof_no_dialogs", true);
  a_ = dir_.filePath("a");
  b_ = dir_.filePath("b");
  QVERIFY(tof::test::writeMixRecording(a_, "mix-2"));  // made once per run (fixture test_recordings)
  QVERIFY(tof::test::writeMixRecording(b_, "mix-3"));
}

void RecordingSwitchTest::init() {
  window_ = new MainWindow;
  window_->resize(1400, 900);
  window_->show();
  QVERIFY(QTest::qWaitForWindowExposed(window_));
  QVERIFY(window_->findChild<ProjectController*>());
}

void RecordingSwitchTest::switchingRecordingsDoesNotWaitForAFrameBeingRead() {
  hold({a_.toStdString()});
  QVERIFY(open(a_));
  QCOMPARE(window_->frameCount(), 2);
  // A's loading thread reads ahead: frame 1, held.
  QTRY_COMPARE_WITH_TIMEOUT(held_->entered(), 1, tof::test::scaledMs(10000));
  // Scrubbing the timeline to frame 1 asks for it without waiting: it is shown when it arrives.
  timelineMouse(QEvent::MouseButtonPress, 1, 2);
  QVERIFY(window_->timeline()->isScrubbing());
  QCOMPARE(window_->currentFrame(), 0);

  QSignalSpy shown(window_, &MainWindow::frameShown);
  QElapsedTimer clock;
  clock.start();
  QVERIFY(window_->openPath(b_));
  const qint64 switchMs = clock.elapsed();
  // B is on screen while A's frame 1 is still being read: the switch did not wait for it.
  QVERIFY2(held_->finished() == 0, qPrintable(QString("opening B returned only after A's read had ended (%1 ms)").arg(switchMs)));
  QCOMPARE(window_->frameCount(), 3);
  QTRY_COMPARE_WITH_TIMEOUT(window_->currentFrame(), 0, tof::test::scaledMs(10000));  // while scrubbing, when it has been read
  qInfo("opening B took %lld ms with A's frame being read", static_cast<long long>(switchMs));
  timelineMouse(QEvent::MouseButtonRelease, 0, 3);
  QVERIFY(!window_->timeline()->isScrubbing());

  // A's read ends (on another thread): nothing of A is shown, B's frame 0 stays.
  const int shownBefore = static_cast<int>(shown.size());
  held_->release();
  QTRY_COMPARE_WITH_TIMEOUT(held_->finished(), 1, tof::test::scaledMs(10000));
  QVERIFY(tof::test::waitForIdle(window_));
  QCoreApplication::processEvents();
  QCOMPARE(static_cast<int>(shown.size()), shownBefore);
  QCOMPARE(window_->frameCount(), 3);
  QCOMPARE(window_->currentFrame(), 0);
  // B reads on as before: its frame 2, asked for now, is shown.
  window_->frameBrowser()->setCurrentFrame(2);
  QTRY_COMPARE_WITH_TIMEOUT(window_->currentFrame(), 2, tof::test::scaledMs(10000));
}

void RecordingSwitchTest::switchingBackAndForthQuicklyShowsTheLastOne() {
  hold({a_.toStdString(), b_.toStdString()});
  QVERIFY(open(a_));
  QTRY_COMPARE_WITH_TIMEOUT(held_->entered(), 1, tof::test::scaledMs(10000));
  // A, B, A, B, each opened while every recording's read-ahead is held.
  for (const QString& next : {b_, a_, b_}) {
    QElapsedTimer clock;
    clock.start();
    QVERIFY(window_->openPath(next));
    QVERIFY2(held_->finished() == 0,
             qPrintable(QString("opening %1 returned only after a read of the recording before had ended (%2 ms)").arg(next).arg(clock.elapsed())));
    QCOMPARE(window_->frameCount(), next == a_ ? 2 : 3);
    QCOMPARE(window_->currentFrame(), 0);
  }
  held_->release();
  QTRY_VERIFY_WITH_TIMEOUT(held_->finished() == held_->entered(), tof::test::scaledMs(10000));
  QVERIFY(tof::test::waitForIdle(window_));
  QCoreApplication::processEvents();
  QCOMPARE(window_->frameCount(), 3);
  QCOMPARE(window_->currentFrame(), 0);
  window_->frameBrowser()->setCurrentFrame(2);
  QTRY_COMPARE_WITH_TIMEOUT(window_->currentFrame(), 2, tof::test::scaledMs(10000));
}

void RecordingSwitchTest::quittingWaitsForTheFrameStillBeingRead() {
  hold({a_.toStdString()});
  QVERIFY(open(a_));
  QTRY_COMPARE_WITH_TIMEOUT(held_->entered(), 1, tof::test::scaledMs(10000));
  QVERIFY(window_->openPath(b_));
  QCOMPARE(held_->finished(), 0);
  // The window closes while A's read is held; the read is released a moment later, from another
  // thread (the GUI thread is in the window's destructor then). Closing waits for it: no thread
  // reads through A's reader once the window is gone.
  std::thread releaser([held = held_] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    held->release();
  });
  delete window_;
  window_ = nullptr;
  const int finished = held_->finished();
  releaser.join();
  QCOMPARE(finished, 1);
}

void RecordingSwitchTest::cleanup() {
  if (held_) held_->release();
  delete window_;
  window_ = nullptr;
  held_.reset();
}

QTEST_MAIN(RecordingSwitchTest)
#include "recording_switch_test.moc"
