// PreprocessPanel: every control the user changes announces settingsChanged once, with settings()
// already holding the new value; a typed amplitude counts when it is confirmed, not per key;
// setSettings() shows settings without announcing a change.
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QSignalSpy>
#include <QtTest/QtTest>

#include "tests/widgets/widget_test_support.h"
#include "widgets/preprocess/preprocess_panel.h"

using tof::preprocess::PreprocessSettings;
using tof::widgets::PreprocessPanel;

using tof::widgets::test::child;

class PreprocessPanelTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void startsWithTheDefaults() {
    PreprocessPanel p;
    QVERIFY(p.settings() == PreprocessSettings{});
    QVERIFY(!p.showIn3D());
  }

  void eachControlAnnouncesItsChangeWithTheNewValue() {
    PreprocessPanel p;
    QSignalSpy changed(&p, &PreprocessPanel::settingsChanged);
    std::vector<PreprocessSettings> seen;
    connect(&p, &PreprocessPanel::settingsChanged, this, [&] { seen.push_back(p.settings()); });
    child<QCheckBox>(p, "amplitudeFilter")->click();
    child<QDoubleSpinBox>(p, "minAmplitude")->setValue(250);
    child<QCheckBox>(p, "medianFilter")->click();
    p.findChild<QComboBox*>()->setCurrentIndex(1);  // 5 x 5
    child<QCheckBox>(p, "jumpEdgeFilter")->click();
    child<QDoubleSpinBox>(p, "jumpEdgeAngle")->setValue(20);
    QCOMPARE(changed.count(), 6);
    QCOMPARE(seen[0].amplitudeFilter, false);
    QCOMPARE(seen[1].minAmplitude, 250.0);
    QCOMPARE(seen[2].medianFilter, false);
    QCOMPARE(seen[3].medianSize, 5);
    QCOMPARE(seen[4].jumpEdgeFilter, false);
    QCOMPARE(seen[5].jumpEdgeAngleDeg, 20.0);
    child<QCheckBox>(p, "preprocessIn3D")->click();  // the 3D view shows the result: also a change
    QCOMPARE(changed.count(), 7);
    QVERIFY(p.showIn3D());
  }

  void typedAmplitudeCountsWhenConfirmed() {
    PreprocessPanel p;
    p.show();
    QVERIFY(QTest::qWaitForWindowExposed(&p));
    auto* amplitude = child<QDoubleSpinBox>(p, "minAmplitude");
    amplitude->setFocus();
    amplitude->selectAll();
    QSignalSpy changed(&p, &PreprocessPanel::settingsChanged);
    QTest::keyClicks(amplitude, "450");
    QCOMPARE(changed.count(), 0);  // no retraining per key (4, 45, 450)
    QTest::keyClick(amplitude, Qt::Key_Return);
    QCOMPARE(changed.count(), 1);
    QCOMPARE(p.settings().minAmplitude, 450.0);
  }

  void setSettingsShowsThemSilently() {
    PreprocessPanel p;
    QSignalSpy changed(&p, &PreprocessPanel::settingsChanged);
    PreprocessSettings s;
    s.amplitudeFilter = false;
    s.minAmplitude = 123;
    s.medianFilter = false;
    s.medianSize = 5;
    s.jumpEdgeFilter = false;
    s.jumpEdgeAngleDeg = 33;
    p.setSettings(s);
    QCOMPARE(changed.count(), 0);
    QVERIFY(p.settings() == s);
    QVERIFY(!child<QCheckBox>(p, "amplitudeFilter")->isChecked());
    QCOMPARE(child<QDoubleSpinBox>(p, "jumpEdgeAngle")->value(), 33.0);
  }

  void resultSaysWhatWasRemoved() {
    PreprocessPanel p;
    tof::preprocess::PreprocessResult r;
    r.lowAmplitude = 120;
    r.jumpEdges = 45;
    p.setResult(r, 25000);
    QCOMPARE(child<QLabel>(p, "preprocessSummary")->text(),
             QString("Of 25000 valid pixels: 120 below the amplitude threshold, 45 jump edges removed."));
  }
};

QTEST_MAIN(PreprocessPanelTest)
#include "preprocess_panel_test.moc"
