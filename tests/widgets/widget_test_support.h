#pragma once
// What the widget tests share: a small synthetic recording on disk (the browser and the timeline
// read frames through a RecordingReader), mouse events sent straight to a widget, and a widget's
// named child.
#include <QMouseEvent>
#include <QPointF>
#include <QString>
#include <QWidget>

namespace tof::widgets::test {

/// Writes a synthetic object-mix recording of `frames` frames (176x144 ToF and the synthetic
/// rig's colour cameras, 0.1 s apart) into `folder` and returns the folder.
QString writeSyntheticRecording(const QString& folder, int frames);

/// Sends a mouse event of `type` at widget position `at` (QTest's mouse functions send no moves
/// with a button held).
void sendMouse(QWidget* w, QEvent::Type type, QPointF at, Qt::MouseButton button = Qt::LeftButton,
               Qt::MouseButtons buttons = Qt::LeftButton);

/// The child of `w` named `name` (its objectName); the test stops, naming it, if there is none.
template <typename T>
T* child(const QWidget& w, const char* name) {
  T* c = w.findChild<T*>(name);
  if (!c) qFatal("no %s", name);
  return c;
}

}  // namespace tof::widgets::test
