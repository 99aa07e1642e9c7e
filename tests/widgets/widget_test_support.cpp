#include "tests/widgets/widget_test_support.h"

#include <QApplication>
#include <QWidget>

#include "core/synth/generator.h"

namespace tof::widgets::test {

QString writeSyntheticRecording(const QString& folder, int frames) {
  synth::SynthSettings s;
  s.kind = synth::SceneKind::ObjectMix;
  s.frames = frames;
  s.seed = 3;
  synth::writeSyntheticRecording(s, folder.toStdString());
  return folder;
}

void sendMouse(QWidget* w, QEvent::Type type, QPointF at, Qt::MouseButton button, Qt::MouseButtons buttons) {
  QMouseEvent e(type, at, w->mapToGlobal(at), button, buttons, Qt::NoModifier);
  QApplication::sendEvent(w, &e);
}

}  // namespace tof::widgets::test
