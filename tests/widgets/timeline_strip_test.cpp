// TimelineStrip: thumbnails for the frames it has room for, loaded in the background and drawn;
// a press, drag and release along the strip asks for the frame under the cursor, with scrubbing
// announced around it; a closed recording draws nothing and asks for nothing; a frame that
// cannot be read shows red. Switching recordings, or closing the strip, while a thumbnail is being
// read (a slow disk) does not wait for it: the read keeps its reader alive, and its thumbnail is
// dropped, never drawn over the recording shown.
#include <QSignalSpy>
#include <QtTest/QtTest>
#include <cmath>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <stdexcept>

#include "tests/support/latch.h"
#include "tests/widgets/widget_test_support.h"
#include "widgets/browser/timeline_strip.h"
#include "tests/support/timeouts.h"

using tof::io::RecordingReader;
using tof::test::Latch;
using tof::widgets::TimelineStrip;
using tof::widgets::test::sendMouse;

namespace {

constexpr QRgb kUnreadable = 0xff781e1e;  // QColor(120, 30, 30): the strip's colour of a frame that cannot be read
constexpr QRgb kPlaceholder = 0xff3c3c3c;  // QColor(60, 60, 60): a slot whose thumbnail has not come yet

/// Pixels of the strip's image of colour `rgb`.
int pixelsOf(const QImage& shown, QRgb rgb) {
  int n = 0;
  for (int y = 0; y < shown.height(); ++y)
    for (int x = 0; x < shown.width(); ++x) n += shown.pixel(x, y) == rgb;
  return n;
}

}  // namespace

class TimelineStripTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void initTestCase() {
    recording_ = std::make_unique<tof::widgets::test::SyntheticRecording>(kFrames);
    other_ = std::make_unique<tof::widgets::test::SyntheticRecording>(kOtherFrames, 11);
  }

  void thumbnailsSpanTheRecordingAndAreDrawn() {
    TimelineStrip strip;
    strip.resize(600, 96);
    strip.setRecording(recording_->reader);
    const QVector<int> frames = strip.thumbnailFrames();
    QVERIFY(frames.size() >= 3);
    QCOMPARE(frames.front(), 0);
    QCOMPARE(frames.back(), kFrames - 1);
    QVERIFY(std::is_sorted(frames.begin(), frames.end()));
    QTRY_COMPARE_WITH_TIMEOUT(strip.loadedThumbnails(), static_cast<int>(frames.size()), tof::test::scaledMs(10000));
    // The middle of the first slot shows a depth rendering, not the grey placeholder.
    const QImage shown = strip.grab().toImage();
    const QColor window = strip.palette().window().color();
    int rendered = 0, total = 0;
    for (int y = 20; y < 60; y += 2)
      for (int x = 30; x < 70; x += 2, ++total) rendered += shown.pixelColor(x, y) != QColor(60, 60, 60) && shown.pixelColor(x, y) != window;
    QVERIFY2(rendered > total / 2, qPrintable(QString("%1 of %2").arg(rendered).arg(total)));
  }

  void aNarrowStripShowsFewerFramesStillFirstAndLast() {
    TimelineStrip strip;
    strip.resize(600, 96);
    strip.setRecording(recording_->reader);
    const int wide = strip.thumbnailFrames().size();
    strip.resize(150, 96);
    const QVector<int> narrow = strip.thumbnailFrames();
    QVERIFY2(narrow.size() < wide, qPrintable(QString("%1 vs %2").arg(narrow.size()).arg(wide)));
    QCOMPARE(narrow.front(), 0);
    if (narrow.size() > 1) QCOMPARE(narrow.back(), kFrames - 1);
  }

  void dragAsksForTheFrameUnderTheCursor() {
    TimelineStrip strip;
    strip.resize(600, 96);
    strip.setRecording(recording_->reader);
    QSignalSpy requested(&strip, &TimelineStrip::frameRequested);
    QSignalSpy scrubbing(&strip, &TimelineStrip::scrubbingChanged);
    // The strip maps x in [4, width - 4] linearly onto the frames.
    auto frameAt = [&](int x) { return static_cast<int>(std::lround((x - 4.0) / (strip.width() - 8.0) * (kFrames - 1))); };
    const double y = strip.height() / 2.0;
    sendMouse(&strip, QEvent::MouseButtonPress, QPointF(4, y));
    QVERIFY(strip.isScrubbing());
    sendMouse(&strip, QEvent::MouseMove, QPointF(300, y));
    sendMouse(&strip, QEvent::MouseButtonRelease, QPointF(450, y), Qt::LeftButton, Qt::NoButton);
    QVERIFY(!strip.isScrubbing());
    QCOMPARE(requested.count(), 3);
    QCOMPARE(requested[0][0].toInt(), 0);
    QCOMPARE(requested[1][0].toInt(), frameAt(300));
    QCOMPARE(requested[2][0].toInt(), frameAt(450));
    QCOMPARE(scrubbing.count(), 2);
    QCOMPARE(scrubbing[0][0].toBool(), true);
    QCOMPARE(scrubbing[1][0].toBool(), false);
    // Past the ends: the first and the last frame.
    sendMouse(&strip, QEvent::MouseButtonPress, QPointF(-50, y));
    sendMouse(&strip, QEvent::MouseButtonRelease, QPointF(5000, y), Qt::LeftButton, Qt::NoButton);
    QCOMPARE(requested[3][0].toInt(), 0);
    QCOMPARE(requested.last()[0].toInt(), kFrames - 1);
    // A move without a press is hover: no frame asked for.
    const int before = requested.count();
    sendMouse(&strip, QEvent::MouseMove, QPointF(100, y), Qt::NoButton, Qt::NoButton);
    QCOMPARE(requested.count(), before);
  }

  void cursorMarksTheCurrentFrame() {
    TimelineStrip strip;
    strip.resize(600, 96);
    strip.setRecording(recording_->reader);
    strip.setCurrentFrame(kFrames - 1);
    const QImage shown = strip.grab().toImage();
    // The cursor is a 2 px amber line at the last frame's x (width - 4).
    bool amber = false;
    for (int x = strip.width() - 6; x <= strip.width() - 3; ++x) amber = amber || shown.pixelColor(x, 2) == QColor(255, 200, 0);
    QVERIFY(amber);
  }

  void withoutARecordingNothingIsAskedFor() {
    TimelineStrip strip;
    strip.resize(600, 96);
    strip.setRecording(recording_->reader);
    strip.setRecording(nullptr);
    QSignalSpy requested(&strip, &TimelineStrip::frameRequested);
    sendMouse(&strip, QEvent::MouseButtonPress, QPointF(300, 40));
    sendMouse(&strip, QEvent::MouseButtonRelease, QPointF(300, 40), Qt::LeftButton, Qt::NoButton);
    QCOMPARE(requested.count(), 0);
    QVERIFY(!strip.isScrubbing());
    QVERIFY(strip.thumbnailFrames().isEmpty());
    QCOMPARE(strip.loadedThumbnails(), 0);
  }

  void aFrameThatCannotBeReadShowsRed() {
    TimelineStrip strip;
    strip.resize(600, 96);
    strip.setDepthRead([](const RecordingReader& r, int f) -> cv::Mat {
      if (f == 0) throw std::runtime_error("depth/000000.tiff: cannot be read");
      return r.readDepth(f);
    });
    strip.setRecording(recording_->reader);
    QTRY_COMPARE_WITH_TIMEOUT(strip.loadedThumbnails(), static_cast<int>(strip.thumbnailFrames().size()), tof::test::scaledMs(10000));
    const QImage shown = strip.grab().toImage();
    // The first slot (about 80 x 70 pixels) is red, and nothing else.
    const int red = pixelsOf(shown, kUnreadable);
    QVERIFY2(red > 2000, qPrintable(QString("%1 red pixels").arg(red)));
    for (int x = shown.width() / 2; x < shown.width(); ++x) QVERIFY(shown.pixel(x, 40) != kUnreadable);
  }

  void switchingRecordingsDoesNotWaitForAThumbnailBeingRead() {
    // The strip shows a reader of its own of the first recording: the test lets go of it below.
    auto first = std::make_shared<const RecordingReader>(recording_->reader->folder());
    const std::weak_ptr<const RecordingReader> firstAlive = first;
    const RecordingReader* firstRead = first.get();
    // A depth read held on the thumbnail thread (a disk that takes its time); after 5 s it goes
    // on by itself, so that a strip that waits for it ends too, and says so.
    auto held = std::make_shared<Latch>(std::chrono::seconds(5));
    TimelineStrip strip;
    strip.resize(600, 96);
    // The first recording's frames are read slowly, then fail: a thumbnail of it would be red.
    strip.setDepthRead([held, firstRead](const RecordingReader& r, int f) -> cv::Mat {
      if (&r != firstRead) return r.readDepth(f);
      return held->through([&]() -> cv::Mat {
        (void)r.readDepth(f);  // through the reader, after the switch: it must still be there
        throw std::runtime_error("a frame of the recording before");
      });
    });
    strip.setRecording(first);
    first.reset();
    QTRY_VERIFY(held->entered() > 0);
    strip.setRecording(other_->reader);
    // setRecording came back while the read of the first recording's thumbnail still holds on.
    QVERIFY2(!held->timedOut(), "setRecording waited for the thumbnail being read (it went on by itself after 5 s)");
    QCOMPARE(held->finished(), 0);
    QVERIFY2(!firstAlive.expired(), "the read in progress must keep its reader");
    QCOMPARE(strip.loadedThumbnails(), 0);
    held->release();
    // The second recording's thumbnails come, every one, and the first one's read let go of its reader.
    const QVector<int> frames = strip.thumbnailFrames();
    QCOMPARE(frames.back(), kOtherFrames - 1);
    QTRY_COMPARE_WITH_TIMEOUT(strip.loadedThumbnails(), static_cast<int>(frames.size()), tof::test::scaledMs(10000));
    QCOMPARE(held->finished(), 1);
    QTRY_VERIFY(firstAlive.expired());
    QCoreApplication::sendPostedEvents();
    const QImage shown = strip.grab().toImage();
    // A slot is about 80 x 70 pixels: the stale (red) thumbnail was dropped and no slot waits for one
    // (a few pixels of a depth rendering may happen to have either colour).
    const int red = pixelsOf(shown, kUnreadable), grey = pixelsOf(shown, kPlaceholder);
    QVERIFY2(red < 100, qPrintable(QString("%1 red pixels").arg(red)));
    QVERIFY2(grey < 200, qPrintable(QString("%1 placeholder pixels").arg(grey)));
  }

  void closingTheStripDoesNotWaitForAThumbnailBeingRead() {
    auto first = std::make_shared<const RecordingReader>(recording_->reader->folder());
    const std::weak_ptr<const RecordingReader> firstAlive = first;
    // A depth read held on the thumbnail thread (a disk that takes its time); after 5 s it goes
    // on by itself, so that a strip that waits for it ends too, and says so.
    auto held = std::make_shared<Latch>(std::chrono::seconds(5));
    auto strip = std::make_unique<TimelineStrip>();
    strip->resize(600, 96);
    strip->setDepthRead([held](const RecordingReader& r, int f) { return held->through([&] { return r.readDepth(f); }); });
    strip->setRecording(first);
    first.reset();
    QTRY_VERIFY(held->entered() > 0);
    strip.reset();
    QVERIFY2(!held->timedOut(), "the strip's destructor waited for the thumbnail being read (it went on by itself after 5 s)");
    QCOMPARE(held->finished(), 0);
    QVERIFY(!firstAlive.expired());
    held->release();
    // The read ends on the thumbnail thread and lets go of the reader; its thumbnail goes nowhere.
    QTRY_VERIFY(firstAlive.expired());
    QCOMPARE(held->finished(), 1);
    QCoreApplication::sendPostedEvents();
  }

 private:
  static constexpr int kFrames = 12, kOtherFrames = 7;
  std::unique_ptr<tof::widgets::test::SyntheticRecording> recording_, other_;
};

QTEST_MAIN(TimelineStripTest)
#include "timeline_strip_test.moc"
