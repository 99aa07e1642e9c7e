#pragma once
// The timeline: thumbnails spread over the whole recording, a time axis and a cursor on the
// shown frame. Click or drag anywhere to scrub; thumbnails (depth only) load in the
// background, only for the frames the strip has room to show, so a recording of any length
// costs a handful of decoded depth images. The GUI thread never waits for a thumbnail: a job
// holds the reader it reads through, and a thumbnail of a recording no longer shown (or of a
// strip that is gone) is dropped when it arrives.
#include <QColor>
#include <QHash>
#include <QImage>
#include <QSet>
#include <QVector>
#include <QWidget>
#include <functional>
#include <memory>

namespace cv {
class Mat;
}
namespace tof::io {
class RecordingReader;
}

namespace tof::widgets {

class TimelineStrip : public QWidget {
  Q_OBJECT

 public:
  explicit TimelineStrip(QWidget* parent = nullptr);
  ~TimelineStrip() override;

  /// Shows `reader`'s recording (null: none). Returns at once: a thumbnail still being read from
  /// the recording before keeps that reader alive until it ends, and is then dropped.
  void setRecording(std::shared_ptr<const io::RecordingReader> reader);
  /// How a thumbnail job reads a frame's depth, on the thumbnail thread; the default is
  /// RecordingReader::readDepth. For tests: a read that holds on, or fails.
  using DepthRead = std::function<cv::Mat(const io::RecordingReader&, int)>;
  void setDepthRead(DepthRead read);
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
  QSize thumbnailSize() const;  // a frame's shape, fitting a slot
  void startNextThumbnail();
  void thumbnailDone(int frame, const QImage& image, int generation);

  std::shared_ptr<const io::RecordingReader> reader_;
  DepthRead readDepth_;
  int frames_ = 0, current_ = -1;
  bool scrubbing_ = false;
  QHash<int, QImage> thumbs_;
  QVector<Lane> lanes_;
  QSet<int> pending_;      // wanted and not loaded: queued or being read
  QVector<int> queue_;     // pending and not handed to the thumbnail thread yet
  bool reading_ = false;   // a read of this strip is on the thumbnail thread (perhaps of a recording before)
  int readingFrame_ = -1;  // its frame, if it is of the recording shown
  int generation_ = 0;  // counts setRecording: a thumbnail of an earlier one is dropped
};

}  // namespace tof::widgets
