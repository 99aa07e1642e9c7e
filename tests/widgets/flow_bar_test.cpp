// FlowBar: its controls stay on one row while they fit and flow onto more rows when the bar is
// narrower, none hidden or cut; a hidden control takes no room; an action's button follows the
// action.
#include <QAction>
#include <QLabel>
#include <QLayout>
#include <QPushButton>
#include <QToolButton>
#include <QtTest/QtTest>
#include <cstdlib>
#include <set>
#include <vector>

#include "widgets/common/flow_bar.h"

using tof::widgets::FlowBar;

namespace {

/// A bar of six 80 px wide buttons.
std::vector<QPushButton*> fill(FlowBar& bar) {
  std::vector<QPushButton*> buttons;
  for (int i = 0; i < 6; ++i) {
    auto* b = new QPushButton(QString("Button %1").arg(i));
    b->setFixedSize(80, 24);
    bar.addWidget(b);
    buttons.push_back(b);
  }
  return buttons;
}

int rows(const std::vector<QPushButton*>& buttons) {
  std::set<int> tops;
  for (auto* b : buttons)
    if (b->isVisibleTo(b->parentWidget())) tops.insert(b->geometry().top());
  return static_cast<int>(tops.size());
}

/// Every visible button lies inside the bar, none over another.
bool allInside(const FlowBar& bar, const std::vector<QPushButton*>& buttons) {
  for (size_t i = 0; i < buttons.size(); ++i) {
    if (!buttons[i]->isVisibleTo(&bar)) continue;
    if (!bar.rect().contains(buttons[i]->geometry())) return false;
    for (size_t j = i + 1; j < buttons.size(); ++j)
      if (buttons[j]->isVisibleTo(&bar) && buttons[i]->geometry().intersects(buttons[j]->geometry())) return false;
  }
  return true;
}

void layOut(FlowBar& bar, int width) {
  if (!bar.isVisible()) {  // children of a bar never shown count as hidden
    bar.show();
    QVERIFY(QTest::qWaitForWindowExposed(&bar));
  }
  bar.resize(width, bar.heightForWidth(width));
  bar.layout()->activate();
  bar.layout()->setGeometry(bar.rect());
}

}  // namespace

class FlowBarTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void wideBarKeepsOneRow() {
    FlowBar bar;
    const auto buttons = fill(bar);
    layOut(bar, 600);
    QCOMPARE(rows(buttons), 1);
    QVERIFY(allInside(bar, buttons));
    QVERIFY(bar.sizeHint().width() >= 6 * 80);
  }

  void narrowBarWrapsOntoMoreRowsAndGrowsTaller() {
    FlowBar bar;
    const auto buttons = fill(bar);
    layOut(bar, 600);
    const int oneRow = bar.height();
    layOut(bar, 200);  // two buttons a row
    QCOMPARE(rows(buttons), 3);
    QVERIFY(allInside(bar, buttons));
    QVERIFY2(bar.height() >= 3 * 24 && bar.height() > oneRow, qPrintable(QString::number(bar.height())));
    QCOMPARE(bar.heightForWidth(200), bar.height());
    // Never narrower than its widest control.
    QVERIFY(bar.minimumSizeHint().width() >= 80 || bar.layout()->minimumSize().width() >= 80);
  }

  void hiddenControlsTakeNoRoom() {
    FlowBar bar;
    const auto buttons = fill(bar);
    layOut(bar, 200);
    QCOMPARE(rows(buttons), 3);
    buttons[2]->hide();
    buttons[3]->hide();
    layOut(bar, 200);
    QCOMPARE(rows(buttons), 2);
    QCOMPARE(buttons[4]->geometry().top(), buttons[1]->geometry().bottom() + 1 + 3);  // the next row, a half gap below
    QVERIFY(allInside(bar, buttons));
  }

  void groupsWrapTogether() {
    FlowBar bar;
    auto* label = new QLabel("Stream");
    auto* value = new QPushButton("Depth");
    label->setFixedSize(60, 20);
    value->setFixedSize(100, 24);
    auto* first = new QPushButton("First");
    first->setFixedSize(100, 24);
    bar.addWidget(first);
    QWidget* group = bar.addGroup({label, value});
    layOut(bar, 200);  // the group does not fit beside "First": both of its parts go down
    QCOMPARE(label->parentWidget(), group);
    QVERIFY(group->geometry().top() > first->geometry().bottom());
    QVERIFY(std::abs(label->mapTo(&bar, QPoint(0, 10)).y() - value->mapTo(&bar, QPoint(0, 12)).y()) <= 1);  // centred alike
    group->hide();
    QVERIFY(!value->isVisibleTo(&bar));
  }

  void actionButtonFollowsTheAction() {
    FlowBar bar;
    QAction action("Overlay");
    action.setCheckable(true);
    bar.addAction(&action);
    auto* button = bar.findChild<QToolButton*>();
    QVERIFY(button);
    QCOMPARE(button->text(), QString("Overlay"));
    action.setChecked(true);
    QVERIFY(button->isChecked());
    action.setEnabled(false);
    QVERIFY(!button->isEnabled());
    action.setEnabled(true);
    int triggered = 0;
    connect(&action, &QAction::triggered, this, [&] { ++triggered; });
    button->click();
    QCOMPARE(triggered, 1);
    QVERIFY(!action.isChecked());
  }
};

QTEST_MAIN(FlowBarTest)
#include "flow_bar_test.moc"
