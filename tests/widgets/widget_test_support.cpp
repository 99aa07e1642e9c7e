#include "tests/widgets/widget_test_support.h"

#include <QApplication>
#include <QWheelEvent>
#include <QWidget>

#include "core/synth/generator.h"

namespace tof::widgets::test {

SyntheticRecording::SyntheticRecording(int frames, unsigned seed) {
  if (!dir.isValid()) qFatal("cannot make a temporary folder: %s", qPrintable(dir.errorString()));
  synth::SynthSettings s;
  s.kind = synth::SceneKind::ObjectMix;
  s.frames = frames;
  s.seed = seed;
  const std::string folder = dir.filePath("rec").toStdString();
  synth::writeSyntheticRecording(s, folder);
  reader = std::make_shared<io::RecordingReader>(folder);
}

void sendMouse(QWidget* w, QEvent::Type type, QPointF at, Qt::MouseButton button, Qt::MouseButtons buttons) {
  QMouseEvent e(type, at, w->mapToGlobal(at), button, buttons, Qt::NoModifier);
  QApplication::sendEvent(w, &e);
}

void sendWheel(QWidget* w, QPointF at, int delta) {
  QWheelEvent e(at, w->mapToGlobal(at), QPoint(), QPoint(0, delta), Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
  QApplication::sendEvent(w, &e);
}

}  // namespace tof::widgets::test
