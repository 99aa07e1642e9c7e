#pragma once
// The 2D view: one image of the frame (depth, amplitude, colour, labels ...) fitted to the
// widget, with wheel zoom about the cursor, drag to pan, and a hover cursor in image pixels.
#include <QImage>
#include <QPoint>
#include <QWidget>

namespace tof::widgets {

class FrameImageView : public QWidget {
  Q_OBJECT

 public:
  explicit FrameImageView(QWidget* parent = nullptr);

  void setImage(const QImage& image);
  const QImage& image() const { return image_; }
  /// Draws a crosshair at an image pixel; a negative pixel hides it.
  void setMarker(QPoint pixel);
  void resetZoom();
  double zoom() const { return zoom_; }

  /// Widget position to image pixel (may lie outside the image).
  QPoint widgetToImage(const QPointF& p) const;
  QPointF imageToWidget(const QPointF& pixel) const;

 Q_SIGNALS:
  /// The pixel under the mouse, or (-1, -1) when the mouse leaves the image.
  void pixelHovered(QPoint pixel);

 protected:
  void paintEvent(QPaintEvent*) override;
  void wheelEvent(QWheelEvent* e) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void leaveEvent(QEvent*) override;
  void mouseDoubleClickEvent(QMouseEvent*) override;

 private:
  double baseScale() const;
  QImage image_;
  QPoint marker_{-1, -1};
  double zoom_ = 1.0;
  QPointF pan_{0, 0};
  QPointF dragStart_;
  bool dragging_ = false;
};

}  // namespace tof::widgets
