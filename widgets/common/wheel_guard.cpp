#include "widgets/common/wheel_guard.h"

#include <QAbstractScrollArea>
#include <QAbstractSlider>
#include <QAbstractSpinBox>
#include <QApplication>
#include <QComboBox>
#include <QEvent>
#include <QScrollBar>
#include <QVariant>

namespace tof::widgets {
namespace {

/// A value widget the wheel would change.
bool changesOnWheel(QObject* o) {
  return qobject_cast<QAbstractSpinBox*>(o) || qobject_cast<QComboBox*>(o) ||
         (qobject_cast<QAbstractSlider*>(o) && !qobject_cast<QScrollBar*>(o));
}

/// The scroll area whose viewport holds `w` (a panel that scrolls), or null.
QAbstractScrollArea* scrollingPanelOf(const QWidget* w) {
  for (const QWidget* p = w->parentWidget(); p; p = p->parentWidget())
    if (auto* area = qobject_cast<QAbstractScrollArea*>(p->parentWidget()); area && area->viewport() == p) return area;
  return nullptr;
}

class WheelGuard : public QObject {
 public:
  using QObject::QObject;

 protected:
  bool eventFilter(QObject* o, QEvent* e) override {
    if (e->type() == QEvent::Wheel && changesOnWheel(o)) {
      auto* w = static_cast<QWidget*>(o);
      if (QAbstractScrollArea* area = w->hasFocus() ? nullptr : scrollingPanelOf(w)) {
        // Not for this widget: the panel scrolls instead (handed over here rather than left to
        // Qt's propagation, which synthetic events do not get).
        QCoreApplication::sendEvent(area->viewport(), e);
        return true;
      }
    } else if (e->type() == QEvent::Polish && changesOnWheel(o)) {
      // Qt's default WheelFocus would hand the focus to whatever the wheel passes over.
      auto* w = static_cast<QWidget*>(o);
      if (w->focusPolicy() == Qt::WheelFocus) w->setFocusPolicy(Qt::StrongFocus);
    }
    return QObject::eventFilter(o, e);
  }
};

}  // namespace

void installWheelGuard(QApplication& app) {
  if (app.property("tof_wheel_guard").toBool()) return;
  app.setProperty("tof_wheel_guard", true);
  app.installEventFilter(new WheelGuard(&app));
}

}  // namespace tof::widgets
