// TimelineStrip: thumbnails for the frames it has room for, loaded in the background and drawn;
// a press, drag and release along the strip asks for the frame under the cursor, with scrubbing
// announced around it; a closed recording draws nothing and asks for nothing.
#include <QSignalSpy>
#include <QtTest/QtTest>
#include <cmath>
#include <memory>

#include "tests/widgets/widget_test_support.h"
#include "widgets/browser/timeline_strip.h"

using tof::widgets::TimelineStrip;
using tof::widgets::test::sendMouse;

class TimelineStripTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void initTestCase() { recording_ = std::make_unique<tof::widgets::test::SyntheticRecording>(kFrames); }

  void thumbnailsSpanTheRecordingAndAreDrawn() {
    TimelineStrip strip;
    strip.resize(600, 96);
    strip.setRecording(recording_->reader.get());
    const QVector<int> frames = strip.thumbnailFrames();
    QVERIFY(frames.size() >= 3);
    QCOMPARE(frames.front(), 0);
    QCOMPARE(frames.back(), kFrames - 1);
    QVERIFY(std::is_sorted(frames.begin(), frames.end()));
    QTRY_COMPARE_WITH_TIMEOUT(strip.loadedThumbnails(), static_cast<int>(frames.size()), 10000);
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
    strip.setRecording(recording_->reader.get());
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
    strip.setRecording(recording_->reader.get());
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
    strip.setRecording(recording_->reader.get());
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
    strip.setRecording(recording_->reader.get());
    strip.setRecording(nullptr);
    QSignalSpy requested(&strip, &TimelineStrip::frameRequested);
    sendMouse(&strip, QEvent::MouseButtonPress, QPointF(300, 40));
    sendMouse(&strip, QEvent::MouseButtonRelease, QPointF(300, 40), Qt::LeftButton, Qt::NoButton);
    QCOMPARE(requested.count(), 0);
    QVERIFY(!strip.isScrubbing());
    QVERIFY(strip.thumbnailFrames().isEmpty());
    QCOMPARE(strip.loadedThumbnails(), 0);
  }

 private:
  static constexpr int kFrames = 12;
  std::unique_ptr<tof::widgets::test::SyntheticRecording> recording_;
};

QTEST_MAIN(TimelineStripTest)
#include "timeline_strip_test.moc"
