#pragma once
// What the widget tests share: a small synthetic recording on disk (the browser and the timeline
// read frames through a RecordingReader) and mouse events sent straight to a widget.
#include <QMouseEvent>
#include <QPointF>
#include <QString>

class QWidget;

namespace tof::widgets::test {

/// Writes a synthetic object-mix recording of `frames` frames (176x144 ToF and the synthetic
/// rig's colour cameras, 0.1 s apart) into `folder` and returns the folder.
QString writeSyntheticRecording(const QString& folder, int frames);

/// Sends a mouse event of `type` at widget position `at` (QTest's mouse functions send no moves
/// with a button held).
void sendMouse(QWidget* w, QEvent::Type type, QPointF at, Qt::MouseButton button = Qt::LeftButton,
               Qt::MouseButtons buttons = Qt::LeftButton);

}  // namespace tof::widgets::test
