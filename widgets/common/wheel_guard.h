#pragma once
// Spin boxes, combo boxes and sliders inside a scrolling panel take the mouse wheel only when
// they have keyboard focus (a click or Tab gives it): otherwise the wheel scrolls the panel, so
// that scrolling past "Functions per node" never changes it.
class QApplication;

namespace tof::widgets {

/// Installs the guard on the application, once (later calls do nothing). Every such widget made
/// after the call, anywhere in the app, follows the rule.
void installWheelGuard(QApplication& app);

}  // namespace tof::widgets
