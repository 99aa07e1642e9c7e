// The wheel guard: a wheel over an unfocused spin box, combo box or slider in a scrolling panel
// scrolls the panel and changes no value; once the user focuses the control, the wheel changes
// it; outside a scrolling panel the wheel works as Qt's does.
#include <QApplication>
#include <QComboBox>
#include <QLabel>
#include <QScrollArea>
#include <QScrollBar>
#include <QSlider>
#include <QSpinBox>
#include <QVBoxLayout>
#include <QtTest/QtTest>

#include "tests/widgets/widget_test_support.h"
#include "widgets/common/wheel_guard.h"

namespace {

/// One notch down over `w`'s centre.
void wheelDown(QWidget* w) { tof::widgets::test::sendWheel(w, QPointF(w->width() / 2.0, w->height() / 2.0), -120); }

/// A 300 x 300 scrolling panel over a tall column: a label, a spin box, a combo box and a slider
/// among 600 px spacers, scrolled so that the spin box is in view with room to scroll further.
struct Panel {
  QScrollArea area;
  QSpinBox* spin = nullptr;
  QComboBox* combo = nullptr;
  QSlider* slider = nullptr;

  Panel() {
    auto* column = new QWidget;
    auto* layout = new QVBoxLayout(column);
    layout->addSpacing(100);
    spin = new QSpinBox;
    spin->setRange(0, 1000);
    spin->setValue(400);
    layout->addWidget(spin);
    layout->addSpacing(100);
    combo = new QComboBox;
    combo->addItems({"one", "two", "three"});
    layout->addWidget(combo);
    layout->addSpacing(100);
    slider = new QSlider(Qt::Horizontal);
    slider->setRange(0, 100);
    slider->setValue(50);
    layout->addWidget(slider);
    layout->addSpacing(1500);
    area.setWidget(column);
    area.setWidgetResizable(true);
    area.resize(300, 300);
  }
  int scrolled() const { return area.verticalScrollBar()->value(); }
};

}  // namespace

class WheelGuardTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void initTestCase() {
    tof::widgets::installWheelGuard(*qApp);
    tof::widgets::installWheelGuard(*qApp);  // a second call adds nothing
  }

  void wheelOverUnfocusedControlsScrollsThePanelAndChangesNothing() {
    Panel p;
    p.area.show();
    QVERIFY(QTest::qWaitForWindowExposed(&p.area));
    QVERIFY(p.area.verticalScrollBar()->maximum() > 1000);
    QVERIFY(!p.spin->hasFocus());
    int before = p.scrolled();
    wheelDown(p.spin);
    QCOMPARE(p.spin->value(), 400);
    QVERIFY2(p.scrolled() > before, qPrintable(QString("%1 -> %2").arg(before).arg(p.scrolled())));
    QVERIFY(!p.spin->hasFocus());  // nor does the wheel hand it the focus
    // As far as one wheel step over the panel itself scrolls it (the guard is installed once).
    const int step = p.scrolled() - before;
    before = p.scrolled();
    wheelDown(p.area.viewport());
    QCOMPARE(p.scrolled() - before, step);

    p.area.verticalScrollBar()->setValue(0);
    wheelDown(p.combo);
    QCOMPARE(p.combo->currentIndex(), 0);
    QVERIFY(p.scrolled() > 0);
    p.area.verticalScrollBar()->setValue(0);
    wheelDown(p.slider);
    QCOMPARE(p.slider->value(), 50);
    QVERIFY(p.scrolled() > 0);
  }

  void focusedSpinBoxTakesTheWheel() {
    Panel p;
    p.area.show();
    QVERIFY(QTest::qWaitForWindowExposed(&p.area));
    QApplication::setActiveWindow(&p.area);
    p.spin->setFocus();
    QTRY_VERIFY(p.spin->hasFocus());
    const int before = p.scrolled();
    wheelDown(p.spin);
    QCOMPARE(p.spin->value(), 399);
    QCOMPARE(p.scrolled(), before);
  }

  void theWheelGivesNoFocusToWhatItPasses() {
    Panel p;
    p.area.show();
    QVERIFY(QTest::qWaitForWindowExposed(&p.area));
    // Qt's WheelFocus would focus a spin box the wheel passes over; the guard makes it StrongFocus.
    QCOMPARE(p.spin->focusPolicy(), Qt::StrongFocus);
    QCOMPARE(p.combo->focusPolicy(), Qt::StrongFocus);
  }

  void outsideAScrollingPanelTheWheelChangesTheValue() {
    QWidget window;
    auto* spin = new QSpinBox(&window);
    spin->setRange(0, 1000);
    spin->setValue(400);
    window.resize(200, 80);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(!spin->hasFocus());
    wheelDown(spin);
    QCOMPARE(spin->value(), 399);
  }
};

QTEST_MAIN(WheelGuardTest)
#include "wheel_guard_test.moc"
