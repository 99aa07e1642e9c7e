#pragma once
// The 2D view: one image of the frame (depth, amplitude, colour, labels ...) fitted to the
// widget, with wheel zoom about the cursor, drag to pan, and a hover cursor in image pixels.
// Zoomed out to half size or less, it draws from a pyramid of the image (each level half the
// one before, averaged over its pixels as cv::INTER_AREA does), made off the GUI thread for big
// images: a 4K colour frame fitted to the view is drawn from its 960x540 level, not sampled
// from 8 million pixels (which aliases fine texture); zoomed in, from the image itself.
#include <QColor>
#include <QImage>
#include <QPolygonF>
#include <QString>
#include <QPoint>
#include <QRect>
#include <QVector>
#include <QWidget>
#include <memory>
#include <vector>

class QPainter;

namespace tof::widgets {
class LatestJob;
}

namespace tof::widgets {

class FrameImageView : public QWidget {
  Q_OBJECT

 public:
  explicit FrameImageView(QWidget* parent = nullptr);
  ~FrameImageView() override;

  void setImage(const QImage& image);
  /// The same image with only the pixels in `changed` new: repaints only there (a brush stroke
  /// on a 640x480 frame then redraws a few hundred pixels, not the whole view).
  void setImage(const QImage& image, const QRect& changed);
  const QImage& image() const { return image_; }
  /// Draws a crosshair at an image pixel; a negative pixel hides it.
  void setMarker(QPoint pixel);
  void resetZoom();
  double zoom() const { return zoom_; }

  /// Widget position to image pixel (may lie outside the image).
  QPoint widgetToImage(const QPointF& p) const;
  QPointF imageToWidget(const QPointF& pixel) const;

  /// Painting: the left button draws strokes (strokePoint / strokeFinished) instead of panning;
  /// the middle button, or the left one with Space held, still pans. A circle of
  /// `brushRadius` image pixels follows the cursor.
  void setPaintMode(bool on);
  bool paintMode() const { return paintMode_; }
  void setBrushRadius(int pixels);
  /// The corners of a polygon being drawn (image pixels), outlined over the image; empty hides it.
  void setPolygon(const QVector<QPoint>& corners);

  /// A shape drawn over the image: its rings (image pixels) outlined in `colour`, with
  /// `caption` on a tag at its top left (the Objects workspace's detections).
  struct Outline {
    QVector<QPolygonF> rings;
    QString caption;
    QColor colour;
    bool dashed = false;  ///< a guess rather than a measurement (a track lost this frame)
  };
  /// Replaces the outlines drawn; an empty list draws none.
  void setOutlines(const QVector<Outline>& outlines);
  const QVector<Outline>& outlines() const { return outlines_; }

  /// The pyramid of the image shown: levels made so far beyond the image itself (level k is
  /// 1/2^k of its size; none until the view is first drawn zoomed out to half size or less).
  int pyramidLevels() const { return static_cast<int>(levels_.size()); }
  /// Level `k` (1..pyramidLevels()), as drawn.
  const QImage& pyramidLevel(int k) const { return levels_.at(static_cast<size_t>(k - 1)); }
  /// The level the view draws from at its zoom and size (0: the image itself), once it is made.
  int levelForZoom() const;
  /// Whether the levels of the image shown are being made in the background.
  bool pyramidPending() const;
  /// Images of up to this many pixels have their pyramid made on the GUI thread, when first
  /// needed (640x480: about 1 ms); bigger ones in the background, drawn from the image itself
  /// meanwhile.
  static constexpr long long kSynchronousPyramidPixels = 1280LL * 960;

 Q_SIGNALS:
  /// The pixel under the mouse, or (-1, -1) when the mouse leaves the image.
  void pixelHovered(QPoint pixel);
  /// A point of a stroke in image pixels; `first` starts a new stroke.
  void strokePoint(QPoint pixel, bool first);
  void strokeFinished();
  /// A left click (no drag) on image pixel `pixel`, outside paint mode.
  void clicked(QPoint pixel);
  /// The pyramid of the image shown has been made (in the background) and is drawn from.
  void pyramidReady();

 protected:
  void paintEvent(QPaintEvent*) override;
  void wheelEvent(QWheelEvent* e) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void leaveEvent(QEvent*) override;
  void mouseDoubleClickEvent(QMouseEvent*) override;
  void keyPressEvent(QKeyEvent* e) override;
  void keyReleaseEvent(QKeyEvent* e) override;

 private:
  double baseScale() const;
  void paintOutlines(QPainter& painter) const;
  /// The widget area image pixels `pixels` cover, with a pixel's margin (smooth scaling reads
  /// neighbours).
  QRect widgetAreaOf(const QRect& pixels) const;
  /// The widget area the marker (crosshair or brush outline) at `pixel` covers.
  QRect markerArea(QPoint pixel) const;
  /// The image's levels: made here (small images) or started in the background (big ones).
  void ensurePyramid();
  /// After `changed` pixels of the image changed: the same pixels of every level again.
  void updatePyramid(const QRect& changed);
  QImage image_;
  std::vector<QImage> levels_;  // levels_[k - 1]: pyramid level k
  bool pyramidFailed_ = false;  // making this image's levels failed: drawn from the image itself
  QRect pyramidDirty_;          // pixels changed while the levels were being made
  std::unique_ptr<LatestJob> pyramidJob_;  // makes a big image's levels; only the newest image's are kept
  QPoint marker_{-1, -1};
  double zoom_ = 1.0;
  QPointF pan_{0, 0};
  QPointF dragStart_;
  bool dragging_ = false;
  QPointF clickAt_;  // where the left button went down (a release near it is a click)
  bool paintMode_ = false, stroking_ = false, spaceHeld_ = false;
  int brushRadius_ = 2;
  QVector<QPoint> polygon_;
  QVector<Outline> outlines_;
};

}  // namespace tof::widgets
