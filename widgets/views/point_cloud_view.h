#pragma once
// The 3D view: a VTK render window drawn into a QOpenGLWindow (VTK 9.1 has no Qt6 widget; see
// ../shared/docs/platform.md), embedded as a native child window. A QOpenGLWidget would make Qt
// compose the whole main window with OpenGL on every repaint of any widget, about 30 ms a frame
// with software OpenGL; a window of its own leaves the rest of the GUI on the raster paint
// path (measured: longest GUI stall while training 32 -> 8-11 ms). Shows an organized point
// cloud with per-point colours and a marker for the linked cursor. VTK types stay in the .cpp.
#include <QImage>
#include <QWidget>

class QWindow;
#include <QPoint>
#include <QPointF>
#include <QString>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <vector>

namespace tof::widgets {

class PointCloudView : public QWidget {
  Q_OBJECT

 public:
  explicit PointCloudView(QWidget* parent = nullptr);
  ~PointCloudView() override;

  /// points: CV_32FC3 in the ToF frame (NaN: no point); colours: CV_8UC3 BGR of the same size.
  /// Up to kSynchronousCloudPixels pixels the cloud is shown at once; a bigger one is built on
  /// a thread of the view's own and shown when ready (cloudReady), the one before meanwhile.
  void setCloud(const cv::Mat& points, const cv::Mat& colours);
  static constexpr long long kSynchronousCloudPixels = 640LL * 480;
  /// The last cloud given is still being built.
  bool cloudPending() const;
  /// Line segments drawn with the cloud (camera frusta, board outlines ...), in the same frame;
  /// `colours` BGR, one per segment. Replaces earlier lines.
  void setLines(const std::vector<cv::Vec3f>& from, const std::vector<cv::Vec3f>& to, const std::vector<cv::Vec3b>& colours);
  /// Text tags in the scene, each at a 3D point, facing the viewer (`colours` BGR, one per tag):
  /// the Objects workspace's class and confidence over each box. Replaces earlier tags.
  void setCaptions(const std::vector<cv::Vec3f>& at, const std::vector<QString>& texts, const std::vector<cv::Vec3b>& colours);
  int captionCount() const;
  /// Marks a 3D point (the linked cursor); a NaN point hides the marker.
  void setMarker(const cv::Vec3f& point);
  /// Looks from the ToF camera's own viewpoint, the cloud in full view.
  void resetCamera();
  /// Turns the camera about the focal point (degrees): to see a rig or a cloud from the side.
  void orbit(double azimuthDeg, double elevationDeg);
  /// Moves the camera back along its view direction until everything drawn is in view.
  void fitAll();

  /// Points of the cloud given (valid pixels), and of them the ones drawn: every
  /// drawStride-th row and column, so that at most about kDrawnPointBudget are drawn.
  int pointCount() const;
  int drawnPointCount() const;
  static constexpr long kDrawnPointBudget = 120000;
  /// 1 up to kDrawnPointBudget pixels (the SR4000's 25k, a 320x240 frame), 2 at 640x480, 3 at 1280x720.
  static int drawStride(long pixels);
  /// Renders the view now and returns what it shows (for tests and screenshots).
  QImage grabFramebuffer();
  /// The native window the user's clicks land in (its events come here).
  QWindow* renderWindow() const;

  /// Painting: the left button picks points (pointPicked while dragging, then pickFinished)
  /// instead of turning the view; Ctrl+left still turns it, middle and right pan and zoom.
  void setPaintMode(bool on);
  bool paintMode() const;
  /// The grid pixel (row-major position in the organized cloud) of the visible point nearest
  /// `widgetPos`, within `radius` widget pixels; (-1, -1) if there is none. A point counts as
  /// visible when no point drawn next to it on screen is nearer the camera by 2 cm and 2 %.
  QPoint pixelAt(const QPointF& widgetPos, double radius = 6) const;
  /// Where the point of grid pixel `pixel` appears in the widget; NaN if it has no point or is
  /// behind the camera.
  QPointF widgetPositionOf(QPoint pixel) const;

 Q_SIGNALS:
  /// A point picked in paint mode; `first` starts a new stroke.
  void pointPicked(QPoint pixel, bool first);
  void pickFinished();
  /// A big cloud given to setCloud is built and drawn.
  void cloudReady();

 protected:
  // Events reach the view from its render window (where the user's clicks land) or directly.
  void mousePressEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;
  void keyPressEvent(QKeyEvent* e) override;

 private:
  friend class PointCloudRenderWindow;
  void initializeGL();
  void paintGL(unsigned framebuffer);
  void resizeGL(int w, int h);
  void redraw();
  /// Shifts each caption whose anchor is in view so that none is cut at the view's edges.
  void keepCaptionsInView();
  struct Impl;
  std::unique_ptr<Impl> d_;
};

/// Must run before the QApplication exists: an OpenGL 3.2 core profile with depth buffer,
/// which VTK's OpenGL2 backend needs.
void setDefaultSurfaceFormatForVtk();

}  // namespace tof::widgets
