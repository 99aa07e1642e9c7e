#pragma once
// What the widget tests share: a small synthetic recording on disk (the browser and the timeline
// read frames through a RecordingReader), mouse and wheel events sent straight to a widget, and a
// widget's named child.
#include <QMouseEvent>
#include <QPointF>
#include <QString>
#include <QTemporaryDir>
#include <QWidget>
#include <memory>

#include "core/io/recording.h"

namespace tof::widgets::test {

/// A synthetic object-mix recording of `frames` frames (176x144 ToF and the synthetic rig's
/// colour cameras, 0.1 s apart; `seed` makes another scene), written into a temporary folder and
/// opened; removed with it.
/// The test stops, naming the folder, if it cannot be written.
struct SyntheticRecording {
  explicit SyntheticRecording(int frames, unsigned seed = 3);
  QTemporaryDir dir;
  std::shared_ptr<io::RecordingReader> reader;
};

/// Sends a mouse event of `type` at widget position `at` (QTest's mouse functions send no moves
/// with a button held).
void sendMouse(QWidget* w, QEvent::Type type, QPointF at, Qt::MouseButton button = Qt::LeftButton,
               Qt::MouseButtons buttons = Qt::LeftButton);

/// Sends a wheel turn of `delta` (eighths of a degree: 120 one notch away from the user, -120 one
/// towards) at widget position `at`, as Qt delivers a real one.
void sendWheel(QWidget* w, QPointF at, int delta);

/// The child of `w` named `name` (its objectName); the test stops, naming it, if there is none.
template <typename T>
T* child(const QWidget& w, const char* name) {
  T* c = w.findChild<T*>(name);
  if (!c) qFatal("no %s", name);
  return c;
}

}  // namespace tof::widgets::test
