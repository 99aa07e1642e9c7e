#pragma once
// The native OpenGL window the 3D view draws into: a QOpenGLWindow, behind a small interface so
// that the file that includes VTK's GLEW never sees Qt's OpenGL headers (they clash).
#include <QImage>
#include <Qt>

class QWindow;

namespace tof::widgets {

class PointCloudView;
class PointCloudRenderWindow;

class RenderSurface {
 public:
  /// The window's paint, resize and input events go to `view`.
  explicit RenderSurface(PointCloudView* view);
  /// For QWidget::createWindowContainer, which then owns it.
  QWindow* window() const;
  void makeCurrent();
  void doneCurrent();
  /// The framebuffer to draw into (the window's own, kept between frames).
  unsigned framebuffer() const;
  double pixelRatio() const;
  /// What was last drawn.
  QImage grab();
  /// Schedules a repaint.
  void redraw();
  void setCursor(Qt::CursorShape shape);

 private:
  PointCloudRenderWindow* w_;
};

}  // namespace tof::widgets
