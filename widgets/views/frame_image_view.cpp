#include "widgets/views/frame_image_view.h"
#include "widgets/views/tag_layout.h"
#include "widgets/common/latest_job.h"

#include <QPolygonF>

#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace tof::widgets {
namespace {

/// The pixels of `image` as a cv::Mat header (no copy; read only unless the image is unshared),
/// for the formats whose channels are bytes; false for the others.
bool asMat(const QImage& image, cv::Mat& m, bool write = false) {
  int type = -1;
  switch (image.format()) {
    case QImage::Format_RGB888:
    case QImage::Format_BGR888: type = CV_8UC3; break;
    case QImage::Format_RGB32:
    case QImage::Format_ARGB32:
    case QImage::Format_ARGB32_Premultiplied:
    case QImage::Format_RGBX8888:
    case QImage::Format_RGBA8888:
    case QImage::Format_RGBA8888_Premultiplied: type = CV_8UC4; break;
    case QImage::Format_Grayscale8: type = CV_8UC1; break;
    default: return false;
  }
  void* bits = write ? static_cast<void*>(const_cast<QImage&>(image).bits()) : const_cast<uchar*>(image.constBits());
  m = cv::Mat(image.height(), image.width(), type, bits, static_cast<size_t>(image.bytesPerLine()));
  return true;
}

/// `image` at half its size (odd sides rounded up), each pixel the average of the ones it
/// covers (cv::INTER_AREA: a 2x2 mean where the sides are even).
QImage halfOf(const QImage& image) {
  cv::Mat from;
  if (!asMat(image, from)) return halfOf(image.convertToFormat(QImage::Format_RGB32));
  QImage half((image.width() + 1) / 2, (image.height() + 1) / 2, image.format());
  cv::Mat to;
  asMat(half, to, true);
  cv::resize(from, to, to.size(), 0, 0, cv::INTER_AREA);  // into the QImage's own pixels
  return half;
}

/// How many levels the pyramid of a `width` x `height` image has: halved (odd sides rounded up)
/// while the smaller side is at least 32, down to about 16 pixels a side.
int levelCount(int width, int height) {
  int n = 0;
  for (; std::min(width, height) >= 32; width = (width + 1) / 2, height = (height + 1) / 2) ++n;
  return n;
}

/// Levels 1, 2, ... of `image`'s pyramid (levelCount of them).
std::vector<QImage> makeLevels(const QImage& image) {
  std::vector<QImage> levels;
  const QImage* last = &image;
  for (int n = levelCount(image.width(), image.height()); n > 0; --n) {
    levels.push_back(halfOf(*last));
    last = &levels.back();
  }
  return levels;
}

}  // namespace

FrameImageView::FrameImageView(QWidget* parent) : QWidget(parent), pyramidJob_(std::make_unique<LatestJob>()) {
  setMouseTracking(true);
  setFocusPolicy(Qt::ClickFocus);
  setMinimumSize(200, 160);
  setAttribute(Qt::WA_OpaquePaintEvent);
  setToolTip(tr("Wheel: zoom, drag: pan, double-click: fit"));
}

FrameImageView::~FrameImageView() = default;  // pyramidJob_ waits for a level being made and drops it

void FrameImageView::setImage(const QImage& image) {
  const bool sizeChanged = image.size() != image_.size();
  image_ = image;
  // The levels are this image's; one being made for the image before is dropped when it ends.
  pyramidJob_->cancel();
  levels_.clear();
  pyramidFailed_ = false;
  pyramidDirty_ = QRect();
  if (sizeChanged) resetZoom();
  update();
}

void FrameImageView::setImage(const QImage& image, const QRect& changed) {
  if (image.size() != image_.size()) {
    setImage(image);
    return;
  }
  image_ = image;
  if (changed.isEmpty()) return;
  if (pyramidPending())
    pyramidDirty_ |= changed;  // redone when the levels arrive
  else
    updatePyramid(changed);
  update(widgetAreaOf(changed));
}

int FrameImageView::levelForZoom() const {
  if (image_.isNull()) return 0;
  // The smallest level still at least as large as drawn: at most 2x reduced by the painter.
  const double s = baseScale() * zoom_ * devicePixelRatioF();
  int k = 0;
  for (double f = s; f <= 0.5 + 1e-9; f *= 2) ++k;
  return std::min(k, levelCount(image_.width(), image_.height()));
}

void FrameImageView::ensurePyramid() {
  if (pyramidPending() || pyramidFailed_ || !levels_.empty() || image_.isNull()) return;
  if (static_cast<long long>(image_.width()) * image_.height() <= kSynchronousPyramidPixels) {
    levels_ = makeLevels(image_);
    return;
  }
  pyramidDirty_ = QRect();
  // A shared copy: setImage replaces image_ and never writes into its pixels (a caller that
  // writes into its own copy detaches from this one). A result for an image before the one
  // shown is dropped (setImage cancels it).
  const QImage source = image_;
  pyramidJob_->submit([source] { return makeLevels(source); },
                      [this](std::vector<QImage>& levels) {
                        levels_ = std::move(levels);
                        if (!pyramidDirty_.isEmpty()) updatePyramid(pyramidDirty_);
                        pyramidDirty_ = QRect();
                        update();
                        Q_EMIT pyramidReady();
                      },
                      [this](const QString&) {  // out of memory: drawn from the image itself, not tried again
                        pyramidFailed_ = true;
                        pyramidDirty_ = QRect();
                      });
}

bool FrameImageView::pyramidPending() const { return pyramidJob_->pending(); }

void FrameImageView::updatePyramid(const QRect& changed) {
  if (levels_.empty()) return;
  cv::Mat probe;
  if (!asMat(image_, probe)) {  // made from a converted copy: all of it again
    levels_.clear();
    return;
  }
  QRect r = changed & image_.rect();
  const QImage* before = &image_;
  for (QImage& level : levels_) {
    if (r.isEmpty()) break;
    cv::Mat from, to;
    asMat(*before, from);
    asMat(level, to, true);
    if (before->width() != 2 * level.width() || before->height() != 2 * level.height()) {
      // Odd sides: each level pixel averages a fraction of its neighbours; the whole level again.
      cv::resize(from, to, to.size(), 0, 0, cv::INTER_AREA);
      r = level.rect();
    } else {
      // Even sides: 2x2 means, so the changed 2x2 blocks alone give the same pixels.
      const int x0 = r.left() & ~1, y0 = r.top() & ~1, x1 = (r.right() + 2) & ~1, y1 = (r.bottom() + 2) & ~1;
      const cv::Rect dst(x0 / 2, y0 / 2, (x1 - x0) / 2, (y1 - y0) / 2);
      cv::Mat part = to(dst);
      cv::resize(from(cv::Rect(x0, y0, x1 - x0, y1 - y0)), part, dst.size(), 0, 0, cv::INTER_AREA);
      r = QRect(dst.x, dst.y, dst.width, dst.height);
    }
    before = &level;
  }
}

QRect FrameImageView::widgetAreaOf(const QRect& pixels) const {
  // Smooth scaling reads a pixel's neighbours: of the level drawn, 2^k image pixels away.
  const int margin = 1 << levelForZoom();
  const QRect p = pixels.adjusted(-margin, -margin, margin, margin);
  const QPointF a = imageToWidget(QPointF(p.left() - 0.5, p.top() - 0.5));
  const QPointF b = imageToWidget(QPointF(p.right() + 0.5, p.bottom() + 0.5));
  return QRectF(a, b).toAlignedRect().adjusted(-1, -1, 1, 1);
}

QRect FrameImageView::markerArea(QPoint pixel) const {
  if (pixel.x() < 0 || pixel.y() < 0) return {};
  const QPointF c = imageToWidget(QPointF(pixel));
  // As paintEvent draws them: the brush circle, or the crosshair's arms (3 s) and pen.
  const double s = std::max(4.0, baseScale() * zoom_);
  const double r = std::max((brushRadius_ + 0.5) * baseScale() * zoom_, 3 * s) + 3;
  return QRectF(c - QPointF(r, r), c + QPointF(r, r)).toAlignedRect();
}

void FrameImageView::setMarker(QPoint pixel) {
  if (pixel == marker_) return;
  // The polygon's edges follow the marker across the view; otherwise only the old and new marker.
  const QRect before = markerArea(marker_);
  marker_ = pixel;
  if (!polygon_.isEmpty())
    update();
  else
    update(before.united(markerArea(marker_)));
}

void FrameImageView::resetZoom() {
  zoom_ = 1.0;
  pan_ = {0, 0};
  update();
}

double FrameImageView::baseScale() const {
  if (image_.isNull()) return 1.0;
  return std::min(width() / static_cast<double>(image_.width()), height() / static_cast<double>(image_.height()));
}

QPointF FrameImageView::imageToWidget(const QPointF& pixel) const {
  const double s = baseScale() * zoom_;
  const QPointF origin(0.5 * (width() - image_.width() * s) + pan_.x(), 0.5 * (height() - image_.height() * s) + pan_.y());
  // Pixel centres sit at integer coordinates (OpenCV's convention): pixel 0 spans [-0.5, 0.5).
  return origin + (pixel + QPointF(0.5, 0.5)) * s;
}

QPoint FrameImageView::widgetToImage(const QPointF& p) const {
  const double s = baseScale() * zoom_;
  const QPointF origin(0.5 * (width() - image_.width() * s) + pan_.x(), 0.5 * (height() - image_.height() * s) + pan_.y());
  const QPointF q = (p - origin) / s;
  return {static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y()))};
}

void FrameImageView::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.fillRect(rect(), QColor(24, 26, 30));
  if (image_.isNull()) {
    painter.setPen(QColor(160, 160, 160));
    painter.drawText(rect(), Qt::AlignCenter, tr("No frame"));
    return;
  }
  const QPointF topLeft = imageToWidget(QPointF(-0.5, -0.5));
  const QPointF bottomRight = imageToWidget(QPointF(image_.width() - 0.5, image_.height() - 0.5));
  // Nearest-neighbour when magnified: a ToF pixel is a measurement, not something to blur.
  painter.setRenderHint(QPainter::SmoothPixmapTransform, zoom_ * baseScale() < 1.0);
  // Zoomed out to half size or less: the pyramid's level at most 2x larger than drawn (the
  // image itself until a big image's levels arrive).
  const QImage* drawn = &image_;
  if (const int level = levelForZoom(); level > 0) {
    ensurePyramid();
    if (!pyramidPending() && static_cast<int>(levels_.size()) >= level) drawn = &levels_[static_cast<size_t>(level - 1)];
  }
  painter.drawImage(QRectF(topLeft, bottomRight), *drawn);
  if (!outlines_.isEmpty()) paintOutlines(painter);
  if (!polygon_.isEmpty()) {
    // The polygon so far, and the edge it would close with to the cursor.
    painter.setRenderHint(QPainter::Antialiasing);
    QPolygonF corners;
    for (const QPoint& c : polygon_) corners << imageToWidget(QPointF(c));
    painter.setPen(QPen(QColor(255, 255, 255), 1.5));
    painter.drawPolyline(corners);
    if (marker_.x() >= 0) {
      painter.setPen(QPen(QColor(255, 255, 255), 1, Qt::DashLine));
      painter.drawLine(corners.back(), imageToWidget(QPointF(marker_)));
      painter.drawLine(imageToWidget(QPointF(marker_)), corners.front());
    }
    painter.setBrush(QColor(255, 255, 255));
    painter.setPen(Qt::NoPen);
    for (const QPointF& c : corners) painter.drawEllipse(c, 2.5, 2.5);
    painter.setBrush(Qt::NoBrush);
  }
  if (paintMode_ && marker_.x() >= 0) {  // the brush outline instead of the crosshair
    const double r = (brushRadius_ + 0.5) * baseScale() * zoom_;
    painter.setRenderHint(QPainter::Antialiasing);
    painter.setPen(QPen(QColor(255, 255, 255), 1.2));
    painter.setBrush(Qt::NoBrush);
    painter.drawEllipse(imageToWidget(QPointF(marker_)), r, r);
  } else if (marker_.x() >= 0 && marker_.y() >= 0) {
    const QPointF c = imageToWidget(QPointF(marker_));
    const double s = std::max(4.0, baseScale() * zoom_);
    painter.setRenderHint(QPainter::Antialiasing);
    painter.setPen(QPen(QColor(255, 40, 150), 1.5));
    painter.drawRect(QRectF(c - QPointF(s / 2, s / 2), QSizeF(s, s)));
    painter.drawLine(c + QPointF(-3 * s, 0), c + QPointF(-s, 0));
    painter.drawLine(c + QPointF(s, 0), c + QPointF(3 * s, 0));
    painter.drawLine(c + QPointF(0, -3 * s), c + QPointF(0, -s));
    painter.drawLine(c + QPointF(0, s), c + QPointF(0, 3 * s));
  }
}

void FrameImageView::wheelEvent(QWheelEvent* e) {
  if (image_.isNull()) return;
  const double factor = std::pow(1.0015, e->angleDelta().y());
  const double newZoom = std::clamp(zoom_ * factor, 0.25, 64.0);
  // Keep the point under the cursor fixed while zooming.
  const QPointF p = e->position();
  const QPointF centre(0.5 * width(), 0.5 * height());
  pan_ = p - centre - (p - centre - pan_) * (newZoom / zoom_);
  zoom_ = newZoom;
  update();
}

void FrameImageView::setPaintMode(bool on) {
  paintMode_ = on;
  stroking_ = false;
  setCursor(on ? Qt::CrossCursor : Qt::ArrowCursor);
  update();
}

void FrameImageView::setBrushRadius(int pixels) {
  brushRadius_ = std::max(0, pixels);
  update();
}

void FrameImageView::setOutlines(const QVector<Outline>& outlines) {
  if (outlines.isEmpty() && outlines_.isEmpty()) return;
  outlines_ = outlines;
  update();
}

void FrameImageView::paintOutlines(QPainter& painter) const {
  painter.save();
  painter.setRenderHint(QPainter::Antialiasing);
  const QFontMetrics metrics(painter.font());
  QVector<QRectF> tagged;   // the shapes with a caption (widget coordinates)
  QVector<QSizeF> tagSize;  // their tags' sizes
  QVector<int> taggedOutline;
  for (int i = 0; i < outlines_.size(); ++i) {
    const Outline& o = outlines_[i];
    QRectF bounds;
    painter.setBrush(Qt::NoBrush);
    // A halo of the opposite lightness under the line: an outline of the class colour stays
    // visible on a depth map of the same hue (the palette's blue on the depth colours' blues).
    const bool light = qGray(o.colour.rgb()) > 140;
    QPen halo(light ? QColor(0, 0, 0, 150) : QColor(255, 255, 255, 170), 4);
    const QPen line(o.colour, 2, o.dashed ? Qt::DashLine : Qt::SolidLine);
    if (o.dashed) halo.setDashPattern({2, 1});  // dash lengths count pen widths: the line's 8 px dashes, 4 px gaps
    for (const QPolygonF& ring : o.rings) {
      QPolygonF shown;
      shown.reserve(ring.size());
      for (const QPointF& p : ring) shown << imageToWidget(p);
      painter.setPen(halo);
      painter.drawPolygon(shown);
      painter.setPen(line);
      painter.drawPolygon(shown);
      bounds = bounds.isNull() ? shown.boundingRect() : bounds.united(shown.boundingRect());
    }
    if (o.caption.isEmpty() || bounds.isNull()) continue;
    tagged << bounds;
    tagSize << QSizeF(metrics.horizontalAdvance(o.caption) + 8, metrics.height() + 2);
    taggedOutline << i;
  }
  // The tags over every outline, each beside its shape and none over another (widgets/views/tag_layout).
  const QVector<QRectF> tags = layoutTags(tagged, tagSize, QRectF(rect()));
  for (int k = 0; k < tags.size(); ++k) {
    const Outline& o = outlines_[taggedOutline[k]];
    painter.setPen(Qt::NoPen);
    painter.setBrush(QColor(o.colour.red(), o.colour.green(), o.colour.blue(), 210));
    painter.drawRoundedRect(tags[k], 3, 3);
    painter.setPen(qGray(o.colour.rgb()) > 140 ? QColor(0, 0, 0) : QColor(255, 255, 255));
    painter.drawText(tags[k], Qt::AlignCenter, o.caption);
  }
  painter.restore();
}

void FrameImageView::setPolygon(const QVector<QPoint>& corners) {
  polygon_ = corners;
  update();
}

void FrameImageView::mousePressEvent(QMouseEvent* e) {
  const bool paint = paintMode_ && e->button() == Qt::LeftButton && !spaceHeld_;
  if (paint) {
    stroking_ = true;
    const QPoint px = widgetToImage(e->position());
    Q_EMIT strokePoint(px, true);
    return;
  }
  if (e->button() == Qt::LeftButton || e->button() == Qt::MiddleButton) {
    dragging_ = true;
    clickAt_ = e->button() == Qt::LeftButton ? e->position() : QPointF(-1e9, -1e9);
    dragStart_ = e->position() - pan_;
    setCursor(Qt::ClosedHandCursor);
  }
}

void FrameImageView::mouseMoveEvent(QMouseEvent* e) {
  if (dragging_) {
    pan_ = e->position() - dragStart_;
    update();
  }
  const QPoint px = widgetToImage(e->position());
  if (stroking_) Q_EMIT strokePoint(px, false);
  const bool inside = !image_.isNull() && px.x() >= 0 && px.y() >= 0 && px.x() < image_.width() && px.y() < image_.height();
  Q_EMIT pixelHovered(inside ? px : QPoint(-1, -1));
}

void FrameImageView::mouseReleaseEvent(QMouseEvent* e) {
  if (stroking_) {
    stroking_ = false;
    Q_EMIT strokeFinished();
  }
  // A left press and release within 3 pixels, no pan: a click on the image pixel there.
  if (dragging_ && e->button() == Qt::LeftButton && (e->position() - clickAt_).manhattanLength() <= 3) {
    const QPoint px = widgetToImage(e->position());
    if (!image_.isNull() && px.x() >= 0 && px.y() >= 0 && px.x() < image_.width() && px.y() < image_.height()) Q_EMIT clicked(px);
  }
  dragging_ = false;
  setCursor(paintMode_ ? Qt::CrossCursor : Qt::ArrowCursor);
}

void FrameImageView::keyPressEvent(QKeyEvent* e) {
  if (e->key() == Qt::Key_Space && !e->isAutoRepeat()) {
    spaceHeld_ = true;
    setCursor(Qt::OpenHandCursor);
    return;
  }
  QWidget::keyPressEvent(e);
}

void FrameImageView::keyReleaseEvent(QKeyEvent* e) {
  if (e->key() == Qt::Key_Space && !e->isAutoRepeat()) {
    spaceHeld_ = false;
    setCursor(paintMode_ ? Qt::CrossCursor : Qt::ArrowCursor);
    return;
  }
  QWidget::keyReleaseEvent(e);
}

void FrameImageView::leaveEvent(QEvent*) { Q_EMIT pixelHovered(QPoint(-1, -1)); }

void FrameImageView::mouseDoubleClickEvent(QMouseEvent*) { resetZoom(); }

}  // namespace tof::widgets
