#include "widgets/browser/timeline_strip.h"

#include <QCoreApplication>
#include <QMouseEvent>
#include <QPainter>
#include <QPointer>
#include <QThreadPool>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/error/errors.h"
#include "core/imaging/colour_map.h"
#include "core/io/recording.h"
#include "widgets/common/image_convert.h"
#include "widgets/common/thread_handoff.h"

namespace tof::widgets {
namespace {
constexpr int kAxisHeight = 18;  // the time labels under the thumbnails
constexpr int kMargin = 4;
constexpr int kMaxThumbHeight = 90;  // a tall dock does not make one giant thumbnail

/// The thread every strip's thumbnails are read on: one, so they never compete with the frame
/// loader for both cores, and not Qt's global pool (the raster engine's fills run there, and a
/// paint must never wait behind a decode). Not the strip's own either: a read still running when
/// its strip switches recordings or goes (a slow disk) finishes here, the strip does not wait for
/// it. The pool goes with the application, which waits then for the one read still running: the
/// only wait, at quit, for one depth image.
struct ThumbnailThread {
  QThreadPool* pool;
  QObject* receiver;  // where a read posts its thumbnail: a child of the pool, gone after the pool's wait
};
const ThumbnailThread& thumbnailThread() {
  static const ThumbnailThread t = [] {
    auto* pool = new QThreadPool(QCoreApplication::instance());
    pool->setMaxThreadCount(1);
    return ThumbnailThread{pool, new QObject(pool)};
  }();
  return t;
}
}  // namespace

TimelineStrip::TimelineStrip(QWidget* parent)
    : QWidget(parent), readDepth_([](const io::RecordingReader& r, int i) { return r.readDepth(i); }) {
  setMinimumHeight(64);
  setMouseTracking(false);
  setToolTip(tr("Timeline: click or drag to move through the recording"));
  setAttribute(Qt::WA_OpaquePaintEvent);
}

// A read still running keeps its reader and finds the strip gone when its thumbnail arrives.
TimelineStrip::~TimelineStrip() = default;

void TimelineStrip::setDepthRead(DepthRead read) { readDepth_ = std::move(read); }

void TimelineStrip::setRecording(std::shared_ptr<const io::RecordingReader> reader) {
  ++generation_;  // a thumbnail being read now is of the recording before: dropped when it comes
  reader_ = std::move(reader);
  frames_ = reader_ ? reader_->frameCount() : 0;
  current_ = -1;
  thumbs_.clear();
  pending_.clear();
  queue_.clear();
  readingFrame_ = -1;
  lanes_.clear();
  requestThumbnails();
  update();
}

void TimelineStrip::setCurrentFrame(int index) {
  if (index == current_) return;
  current_ = index;
  update();
}

int TimelineStrip::slotCount() const {
  if (!reader_ || frames_ == 0) return 0;
  const CameraModel& c = reader_->rig().tof;
  const int h = std::clamp(height() - kAxisHeight - 2 * kMargin, 8, kMaxThumbHeight);
  const int w = std::max(8, static_cast<int>(std::lround(h * static_cast<double>(c.width()) / c.height())));
  return std::clamp((width() - 2 * kMargin) / (w + 2), 1, frames_);
}

QRect TimelineStrip::thumbRect(int slot) const {
  const int n = slotCount();
  const double w = (width() - 2.0 * kMargin) / n;
  return QRect(static_cast<int>(kMargin + slot * w) + 1, kMargin, static_cast<int>(w) - 2,
               std::min(kMaxThumbHeight, height() - kAxisHeight - 2 * kMargin));
}

QVector<int> TimelineStrip::thumbnailFrames() const {
  QVector<int> out;
  const int n = slotCount();
  for (int s = 0; s < n; ++s) out.push_back(n == 1 ? 0 : static_cast<int>(std::lround(s * (frames_ - 1.0) / (n - 1))));
  return out;
}

int TimelineStrip::frameAt(int x) const {
  if (frames_ <= 1) return 0;
  const double t = (x - kMargin) / std::max(1.0, width() - 2.0 * kMargin);
  return std::clamp(static_cast<int>(std::lround(t * (frames_ - 1))), 0, frames_ - 1);
}

void TimelineStrip::setLanes(const QVector<Lane>& lanes) {
  lanes_ = lanes;
  update();
}

int TimelineStrip::xOf(int frame) const {
  if (frames_ <= 1) return kMargin;
  return kMargin + static_cast<int>(std::lround(frame * (width() - 2.0 * kMargin) / (frames_ - 1)));
}

QSize TimelineStrip::thumbnailSize() const {
  // A few frames get slots wider than a frame: their thumbnails keep the frame's shape (they
  // were stretched to the slot, up to 5:1 with 4 frames, every object drawn flat).
  if (!reader_) return {};
  return QSize(reader_->rig().tof.width(), reader_->rig().tof.height()).scaled(thumbRect(0).size(), Qt::KeepAspectRatio);
}

void TimelineStrip::requestThumbnails() {
  if (!reader_) return;
  const QSize size = thumbnailSize();
  if (size.width() < 4 || size.height() < 4) return;
  const QVector<int> wanted = thumbnailFrames();
  if (thumbs_.size() > 4 * wanted.size()) {  // resizing back and forth must not pile thumbnails up
    const QSet<int> keep(wanted.begin(), wanted.end());
    for (auto it = thumbs_.begin(); it != thumbs_.end();) it = keep.contains(it.key()) ? std::next(it) : thumbs_.erase(it);
  }
  // Frames wanted at an earlier width and not read yet give way to the ones wanted now.
  queue_.clear();
  pending_.clear();
  if (readingFrame_ >= 0) pending_.insert(readingFrame_);
  for (int f : wanted) {
    if (thumbs_.contains(f) || pending_.contains(f)) continue;
    pending_.insert(f);
    queue_.push_back(f);
  }
  startNextThumbnail();
}

void TimelineStrip::startNextThumbnail() {
  // One read of this strip at a time on the thumbnail thread: the queue stays here, where a
  // switch of recording empties it without asking the thread.
  if (reading_ || queue_.isEmpty() || !reader_) return;
  const QSize size = thumbnailSize();
  if (size.width() < 4 || size.height() < 4) return;
  const int f = queue_.takeFirst();
  reading_ = true;
  readingFrame_ = f;
  QPointer<TimelineStrip> self(this);
  QObject* receiver = thumbnailThread().receiver;
  startOn(thumbnailThread().pool, [self, receiver, reader = reader_, read = readDepth_, f, size, generation = generation_] {
    QImage img;
    try {
      const cv::Mat depth = read(*reader, f);
      cv::Mat small;
      cv::resize(imaging::renderDepth(depth, imaging::percentileWindow(depth)), small, cv::Size(size.width(), size.height()), 0, 0,
                 cv::INTER_AREA);
      img = toQImage(small);
    } catch (const std::exception&) {
      img = QImage(size, QImage::Format_RGB32);
      img.fill(QColor(120, 30, 30));  // a frame that cannot be read shows red
    }
    postTo(receiver, [self, f, img, generation] { if (self) self->thumbnailDone(f, img, generation); });
  });
}

void TimelineStrip::thumbnailDone(int frame, const QImage& image, int generation) {
  reading_ = false;
  if (generation == generation_) {  // else of a recording shown before: dropped
    readingFrame_ = -1;
    pending_.remove(frame);
    thumbs_.insert(frame, image);
    update();
  }
  startNextThumbnail();
}

void TimelineStrip::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), palette().window());
  if (!reader_ || frames_ == 0) {
    p.drawText(rect(), Qt::AlignCenter, tr("No recording"));
    return;
  }
  const QVector<int> frames = thumbnailFrames();
  for (int s = 0; s < frames.size(); ++s) {
    const QRect r = thumbRect(s);
    const auto it = thumbs_.constFind(frames[s]);
    if (it != thumbs_.constEnd()) {  // at the frame's shape, in the middle of its slot
      const QSizeF shown = QSizeF(it->size()).scaled(QSizeF(r.size()), Qt::KeepAspectRatio);
      p.drawImage(QRectF(r.x() + 0.5 * (r.width() - shown.width()), r.y() + 0.5 * (r.height() - shown.height()), shown.width(),
                         shown.height()),
                  *it);
    } else {
      p.fillRect(r, QColor(60, 60, 60));
    }
  }
  // Time axis: the first frame's time is 0.
  const double t0 = reader_->indexEntry(0).tofTimestampNs * 1e-9;
  const double span = reader_->indexEntry(frames_ - 1).tofTimestampNs * 1e-9 - t0;
  p.setPen(palette().text().color());
  const int y = thumbRect(0).bottom() + 15;
  const int labels = std::max(2, width() / 120);
  for (int k = 0; k < labels; ++k) {
    const int f = static_cast<int>(std::lround(k * (frames_ - 1.0) / (labels - 1)));
    const double t = reader_->indexEntry(f).tofTimestampNs * 1e-9 - t0;
    const QString text = span >= 600 ? QString("%1:%2").arg(static_cast<int>(t) / 60).arg(static_cast<int>(t) % 60, 2, 10, QChar('0'))
                                     : QString::number(t, 'f', span < 10 ? 2 : 1) + " s";
    const int x = std::clamp(xOf(f) - 20, 0, width() - 50);
    p.drawText(x, y, text);
  }
  if (!lanes_.isEmpty()) {
    // Up to 12 bars of 3 pixels over the thumbnails' lower part; more tracks share the last one.
    const QRect band = thumbRect(0);
    const int rows = std::min<int>(lanes_.size(), 12);
    const int bottom = band.bottom() - 1;
    for (int l = 0; l < lanes_.size(); ++l) {
      const Lane& lane = lanes_[l];
      const int top = bottom - 4 * (std::min(l, rows - 1) + 1) + 1;
      for (int f = 0; f < lane.state.size() && f < frames_;) {
        const char st = lane.state[f];
        int g = f + 1;
        while (g < lane.state.size() && g < frames_ && lane.state[g] == st) ++g;
        if (st != 0) {
          const int x0 = xOf(f), x1 = std::max(x0 + 2, g >= frames_ ? xOf(frames_ - 1) : xOf(g));
          if (st == 1)
            p.fillRect(QRect(x0, top, x1 - x0, 3), lane.colour);
          else
            p.fillRect(QRect(x0, top + 1, x1 - x0, 1), lane.colour);
        }
        f = g;
      }
    }
  }
  if (current_ >= 0) {
    const int x = xOf(current_);
    p.setPen(QPen(QColor(255, 200, 0), 2));
    p.drawLine(x, 0, x, thumbRect(0).bottom() + 2);
  }
}

void TimelineStrip::mousePressEvent(QMouseEvent* e) {
  if (e->button() != Qt::LeftButton || frames_ == 0) return;
  scrubbing_ = true;
  Q_EMIT scrubbingChanged(true);
  Q_EMIT frameRequested(frameAt(e->pos().x()));
}

void TimelineStrip::mouseMoveEvent(QMouseEvent* e) {
  if (scrubbing_) Q_EMIT frameRequested(frameAt(e->pos().x()));
}

void TimelineStrip::mouseReleaseEvent(QMouseEvent* e) {
  if (!scrubbing_) return;
  scrubbing_ = false;
  Q_EMIT scrubbingChanged(false);
  Q_EMIT frameRequested(frameAt(e->pos().x()));
}

void TimelineStrip::resizeEvent(QResizeEvent*) { requestThumbnails(); }

}  // namespace tof::widgets
