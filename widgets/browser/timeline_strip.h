#pragma once
// The timeline: thumbnails spread over the whole recording, a time axis and a cursor on the
// shown frame. Click or drag anywhere to scrub; thumbnails (depth only) load in the
// background, only for the frames the strip has room to show, so a recording of any length
// costs a handful of decoded depth images.
#include <QColor>
#include <QHash>
#include <QVector>
#include <QImage>
#include <QWidget>
#include <memory>

class QThreadPool;

namespace tof::io {
class RecordingReader;
}

namespace tof::widgets {

class TimelineStrip : public QWidget {
  Q_OBJECT

 public:
  explicit TimelineStrip(QWidget* parent = nullptr);
  ~TimelineStrip() override;

  /// The reader must outlive the strip's use of it (until the next setRecording).
  void setRecording(const io::RecordingReader* reader);
  void setCurrentFrame(int index);
  bool isScrubbing() const { return scrubbing_; }
  /// Frames whose thumbnails the strip shows at its current width (for tests).
  QVector<int> thumbnailFrames() const;
  int loadedThumbnails() const { return thumbs_.size(); }
  QSize sizeHint() const override { return {800, 96}; }

  /// Bars along the bottom of the thumbnails, one per track of the Objects workspace: where in
  /// the recording its object is seen (a bar in its colour) and lost (a thin line). `state` per
  /// frame: 0 not there, 1 seen, 2 lost. Empty: none; setRecording clears them.
  struct Lane {
    QColor colour;
    QVector<char> state;
  };
  void setLanes(const QVector<Lane>& lanes);
  int laneCount() const { return lanes_.size(); }

 Q_SIGNALS:
  void frameRequested(int index);
  /// True while the mouse drags along the strip.
  void scrubbingChanged(bool scrubbing);

 protected:
  void paintEvent(QPaintEvent* e) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void resizeEvent(QResizeEvent* e) override;

 private:
  int frameAt(int x) const;
  int xOf(int frame) const;
  QRect thumbRect(int slot) const;
  int slotCount() const;
  void requestThumbnails();

  const io::RecordingReader* reader_ = nullptr;
  int frames_ = 0, current_ = -1;
  bool scrubbing_ = false;
  QHash<int, QImage> thumbs_;
  QVector<Lane> lanes_;
  QSet<int> pending_;
  std::unique_ptr<QThreadPool> pool_;
  std::shared_ptr<int> generation_;  // bumped on every setRecording: late thumbnails are dropped
};

}  // namespace tof::widgets
