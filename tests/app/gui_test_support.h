#pragma once
// What the workbench's GUI test and the guide's screenshot driver share: a drag through the 2D
// view, where in a ground-truth image the biggest object is, where screenshots go, and the wait
// for the workbench's background work to end (instead of a fixed sleep).
#include <QCoreApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QFileInfo>
#include <QSettings>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QPoint>
#include <QPointF>
#include <QString>
#include <QTest>
#include <cstdint>
#include <exception>
#include <map>
#include <vector>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "tests/app/test_recordings.h"
#include "tests/support/timeouts.h"
#include "widgets/common/task_scheduler.h"
#include "widgets/views/frame_image_view.h"

namespace tof::test {

#ifdef TOF_SCREENSHOT_DIR
/// Where a GUI test's screenshot `name` goes: the build tree's screenshots/ (made on first use).
inline QString screenshotPath(const QString& name) {
  QDir().mkpath(TOF_SCREENSHOT_DIR);
  return QString(TOF_SCREENSHOT_DIR) + "/" + name;
}
#endif

/// A left-button drag in the 2D view through pixels of the image it shows (one pixel: a click).
inline void dragThrough(tof::widgets::FrameImageView* view, const std::vector<QPoint>& pixels) {
  auto at = [&](QPoint p) { return view->imageToWidget(QPointF(p)).toPoint(); };
  QTest::mousePress(view, Qt::LeftButton, {}, at(pixels.front()));
  for (size_t i = 1; i < pixels.size(); ++i) QTest::mouseMove(view, at(pixels[i]));
  QTest::mouseRelease(view, Qt::LeftButton, {}, at(pixels.back()));
}

/// The object class (id above background's 1) with the most pixels in a ground-truth image, 0 if none.
inline int largestObjectClass(const cv::Mat& truth) {
  std::map<int, int> area;
  for (int y = 0; y < truth.rows; ++y)
    for (int x = 0; x < truth.cols; ++x) ++area[truth.at<std::uint16_t>(y, x)];
  int object = 0;
  for (const auto& [id, n] : area)
    if (id > 1 && (object == 0 || n > area[object])) object = id;
  return object;
}

/// The pixel of class `cls` farthest from the class's edge, and that distance in `radius`.
inline cv::Point deepestPixelOf(const cv::Mat& truth, int cls, double* radius = nullptr) {
  cv::Mat dist;
  cv::distanceTransform(truth == cls, dist, cv::DIST_L2, 3);
  cv::Point deepest;
  cv::minMaxLoc(dist, nullptr, radius, nullptr, &deepest);
  return deepest;
}

/// Copies the folder `from` (files and subfolders) to `to`, which must not exist yet.
inline bool copyFolderTree(const QString& from, const QString& to) {
  if (!QDir().mkpath(to)) return false;
  for (const QFileInfo& e : QDir(from).entryInfoList(QDir::Files | QDir::Dirs | QDir::NoDotAndDotDot | QDir::Hidden)) {
    const QString target = to + "/" + e.fileName();
    if (e.isDir() ? !copyFolderTree(e.filePath(), target) : !QFile::copy(e.filePath(), target)) return false;
  }
  return true;
}

/// The demo project made once per test run by the CTest fixture workbench_gui_demo (tofcli demo,
/// $TOF_TEST_DEMO) copied to `folder`, so that each test function, a process of its own, starts
/// from a fresh one without making it again; false (nothing copied) when there is none.
/// $TOF_TEST_DEMO is a link to the newest set (tests/app/make_test_demo.sh), which another ctest
/// run may move and whose old sets it removes: the link is resolved once, and the set's lock file
/// is held shared for the copy, so that the fixture's cleaner skips the set; a set removed before
/// the lock was taken (its lock file gone or another) is given up for the one the link names now.
inline bool copyTestDemo(const QString& folder) {
  const QString made = qEnvironmentVariable("TOF_TEST_DEMO");
  if (made.isEmpty()) return false;
  for (int attempt = 0; attempt < 10; ++attempt) {
    const QString demo = QFileInfo(made).canonicalFilePath();
    if (demo.isEmpty()) return false;
    const QByteArray lock = QFile::encodeName(QFileInfo(demo).path() + "/lock");
    const int fd = ::open(lock.constData(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) continue;  // removed since the link was read
    struct stat held {}, there {};
    const bool ok = ::flock(fd, LOCK_SH) == 0 && ::fstat(fd, &held) == 0 && ::stat(lock.constData(), &there) == 0 &&
                    held.st_ino == there.st_ino && held.st_dev == there.st_dev;
    const bool copied = ok && QFile::exists(demo + "/project.json") && copyFolderTree(demo, folder);
    ::close(fd);  // the lock goes with it
    if (ok) return copied;
  }
  return false;
}

/// The named synthetic recording of tests/app/test_recordings.h (and, for an object-views one, its
/// k-NN at `folder` + ".objects.json") written to `folder`: copied from the one the CTest fixture
/// test_recordings rendered for this run ($TOF_TEST_RECORDINGS), else rendered here with the same
/// settings. What the GUI tests' initTestCase did by hand with writeSyntheticRecording, once a
/// function; false (with a warning naming the recording) if it could not be written.
inline bool writeTestRecording(const QString& name, const QString& folder) {
  try {
    tof::test::writeTestRecording(name.toStdString(), folder.toStdString());
    return true;
  } catch (const std::exception& e) {
    qWarning("test recording %s to %s: %s", qPrintable(name), qPrintable(folder), e.what());
    return false;
  }
}

/// An object-mix recording (two or three objects a frame): "mix-2" (2 frames, seed 1), "mix-3",
/// "mix-2-seed21" or "mix-4-seed21" of tests/app/test_recordings.h.
inline bool writeMixRecording(const QString& folder, const QString& name = "mix-2") { return writeTestRecording(name, folder); }

/// This process's QSettings in a folder of its own, empty at the start: every test function runs
/// as a process of its own (one CTest entry each, two at a time), so no function sees what another
/// run, or one running beside it, kept in ~/.qttest. Call before the first QSettings is made.
inline void usePrivateSettings() {
  static QTemporaryDir dir;
  QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, dir.path());
  QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, dir.path());
}

/// Waits until the background work of `window` (its TaskScheduler: every lane's job, every
/// pending write) has ended and the events it posted have been handled, at most `timeoutMs`
/// (default 30 s, scaled under the sanitizers: tests/support/timeouts.h);
/// false if it did not. What a "nothing more happened" check waits on, never a fixed time.
inline bool waitForIdle(QObject* window, int timeoutMs = scaledMs(30000)) {
  auto* tasks = window->findChild<tof::widgets::TaskScheduler*>();
  if (!tasks) return false;
  QElapsedTimer clock;
  clock.start();
  for (;;) {
    // Posted events first (a shown frame starts its jobs from there), twice: a handled event may post one.
    QCoreApplication::processEvents();
    QCoreApplication::processEvents();
    if (tasks->isIdle()) return true;
    const qint64 left = timeoutMs - clock.elapsed();
    if (left <= 0) return false;
    QSignalSpy idle(tasks, &tof::widgets::TaskScheduler::idle);
    if (!idle.wait(static_cast<int>(left)) && !tasks->isIdle()) return false;
  }
}

}  // namespace tof::test
