// FrameBrowser: the list, the slider and the steps agree on the frame shown, and each change is
// announced once with the frame's index; the details give each stream's time.
#include <QLabel>
#include <QListView>
#include <QSignalSpy>
#include <QSlider>
#include <QtTest/QtTest>
#include <memory>

#include "tests/widgets/widget_test_support.h"
#include "widgets/browser/frame_browser.h"

using tof::widgets::FrameBrowser;

class FrameBrowserTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void initTestCase() { recording_ = std::make_unique<tof::widgets::test::SyntheticRecording>(kFrames); }

  void emptyBrowserSaysNoRecordingAndIgnoresSteps() {
    FrameBrowser b;
    QSignalSpy changed(&b, &FrameBrowser::currentFrameChanged);
    b.next();
    b.last();
    QVERIFY(!b.findChild<QSlider*>()->isEnabled());  // nothing to scrub: a user cannot drag it
    b.findChild<QSlider*>()->setValue(3);  // a slider with nothing behind it moves no frame
    QCOMPARE(changed.count(), 0);
    QCOMPARE(b.currentFrame(), -1);
    QCOMPARE(b.frameCount(), 0);
    bool says = false;
    for (auto* l : b.findChildren<QLabel*>()) says = says || l->text() == "No recording";
    QVERIFY(says);
  }

  void stepsAnnounceEachFrameOnceAndStopAtTheEnds() {
    FrameBrowser b;
    b.setRecording(recording_->reader.get());
    QCOMPARE(b.frameCount(), kFrames);
    QSignalSpy changed(&b, &FrameBrowser::currentFrameChanged);
    b.first();
    b.next();
    b.next();
    b.previous();
    b.last();
    b.next();  // past the end: stays, nothing announced
    b.setCurrentFrame(-3);  // clamped to the first
    QList<int> seen;
    for (const auto& args : changed) seen << args[0].toInt();
    QCOMPARE(seen, (QList<int>{0, 1, 2, 1, kFrames - 1, 0}));
    QCOMPARE(b.currentFrame(), 0);
    b.setCurrentFrame(0);  // the frame shown already: no signal
    QCOMPARE(changed.count(), 6);
  }

  void sliderAndListFollowTheFrameAndDriveIt() {
    FrameBrowser b;
    b.setRecording(recording_->reader.get());
    auto* slider = b.findChild<QSlider*>();
    auto* list = b.findChild<QListView*>();
    QVERIFY(slider && list);
    QCOMPARE(slider->maximum(), kFrames - 1);
    b.setCurrentFrame(3);
    QCOMPARE(slider->value(), 3);
    QCOMPARE(list->currentIndex().row(), 3);
    QCOMPARE(list->model()->rowCount(), kFrames);
    QVERIFY(list->model()->data(list->model()->index(2, 0)).toString().contains("0.200 s"));

    QSignalSpy changed(&b, &FrameBrowser::currentFrameChanged);
    slider->setValue(1);  // the user drags the slider
    QCOMPARE(changed.count(), 1);
    QCOMPARE(changed.last()[0].toInt(), 1);
    QCOMPARE(list->currentIndex().row(), 1);
    list->setCurrentIndex(list->model()->index(4, 0));  // or picks a row
    QCOMPARE(changed.count(), 2);
    QCOMPARE(changed.last()[0].toInt(), 4);
    QCOMPARE(b.currentFrame(), 4);
    QCOMPARE(slider->value(), 4);
  }

  void scrubbingFollowsTheSliderHandle() {
    FrameBrowser b;
    b.setRecording(recording_->reader.get());
    auto* slider = b.findChild<QSlider*>();
    QSignalSpy scrubbing(&b, &FrameBrowser::scrubbingChanged);
    slider->setSliderDown(true);
    QVERIFY(b.isScrubbing());
    slider->setSliderDown(false);
    QVERIFY(!b.isScrubbing());
    QCOMPARE(scrubbing.count(), 2);
    QCOMPARE(scrubbing[0][0].toBool(), true);
    QCOMPARE(scrubbing[1][0].toBool(), false);
  }

  void detailsGiveTheFramesTimeAndTheColourOffset() {
    FrameBrowser b;
    b.setRecording(recording_->reader.get());
    b.setCurrentFrame(2);
    auto* details = b.findChild<QLabel*>("frameDetails");
    QVERIFY(details);
    QVERIFY2(details->text().startsWith("ToF 0.2000 s"), qPrintable(details->text()));
    const auto& e = recording_->reader->indexEntry(2);
    QCOMPARE(static_cast<int>(e.colourTimestampNs.size()), static_cast<int>(recording_->reader->rig().colour.size()));
    QVERIFY(!e.colourTimestampNs.empty());
    for (size_t c = 0; c < e.colourTimestampNs.size(); ++c) {  // each colour camera's offset from the ToF exposure
      const QString offset = QString::number((e.colourTimestampNs[c] - e.tofTimestampNs) * 1e-6, 'f', 2);
      QVERIFY2(details->text().contains(QString("colour %1: %2 ms from ToF").arg(c).arg(offset)), qPrintable(details->text()));
    }
    b.setRecording(nullptr);  // closing the recording clears them
    QVERIFY(details->text().isEmpty());
    QCOMPARE(b.frameCount(), 0);
  }

 private:
  static constexpr int kFrames = 6;
  std::unique_ptr<tof::widgets::test::SyntheticRecording> recording_;
};

QTEST_MAIN(FrameBrowserTest)
#include "frame_browser_test.moc"
