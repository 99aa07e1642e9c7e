#pragma once
// A tool bar that wraps: its controls flow onto a second row when the bar is too narrow for
// them, instead of hiding behind a ">>" button (a view's bar beside two open docks).
#include <QWidget>

#include <initializer_list>

class QAction;

namespace tof::widgets {

class FlowBar : public QWidget {
 public:
  explicit FlowBar(QWidget* parent = nullptr);
  /// `w` joins the bar (reparented); hide it to take it out of the flow.
  void addWidget(QWidget* w);
  /// `widgets` side by side as one item (they wrap together, e.g. a label and its box);
  /// returns their container, to hide or show them at once.
  QWidget* addGroup(std::initializer_list<QWidget*> widgets);
  /// A flat tool button for `a` (text, check state, enabled state follow the action).
  void addAction(QAction* a);
  /// A thin vertical line between groups.
  void addSeparator();
};

}  // namespace tof::widgets
