#include "widgets/views/point_cloud_render_window.h"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QOpenGLWindow>
#include <QWheelEvent>

#include "widgets/views/point_cloud_view.h"

namespace tof::widgets {

class PointCloudRenderWindow : public QOpenGLWindow {
 public:
  // PartialUpdateBlit: drawing goes to a framebuffer object that outlives the frame, so what
  // was drawn can be read back at any time (the window's back buffer cannot).
  explicit PointCloudRenderWindow(PointCloudView* view) : QOpenGLWindow(QOpenGLWindow::PartialUpdateBlit), view_(view) {}

 protected:
  void initializeGL() override { view_->initializeGL(); }
  void paintGL() override { view_->paintGL(defaultFramebufferObject()); }
  void resizeGL(int w, int h) override { view_->resizeGL(w, h); }
  void mousePressEvent(QMouseEvent* e) override { view_->mousePressEvent(e); }
  void mouseReleaseEvent(QMouseEvent* e) override { view_->mouseReleaseEvent(e); }
  void mouseMoveEvent(QMouseEvent* e) override { view_->mouseMoveEvent(e); }
  void mouseDoubleClickEvent(QMouseEvent* e) override { view_->mousePressEvent(e); }
  void wheelEvent(QWheelEvent* e) override { view_->wheelEvent(e); }
  void keyPressEvent(QKeyEvent* e) override { view_->keyPressEvent(e); }

 private:
  PointCloudView* view_;
};

RenderSurface::RenderSurface(PointCloudView* view) : w_(new PointCloudRenderWindow(view)) {}
QWindow* RenderSurface::window() const { return w_; }
void RenderSurface::makeCurrent() { w_->makeCurrent(); }
void RenderSurface::doneCurrent() { w_->doneCurrent(); }
unsigned RenderSurface::framebuffer() const { return w_->defaultFramebufferObject(); }
double RenderSurface::pixelRatio() const { return w_->devicePixelRatio(); }
QImage RenderSurface::grab() { return w_->grabFramebuffer(); }
void RenderSurface::redraw() { w_->update(); }
void RenderSurface::setCursor(Qt::CursorShape shape) { w_->setCursor(shape); }

}  // namespace tof::widgets
