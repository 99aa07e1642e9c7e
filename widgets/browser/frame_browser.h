#pragma once
// Frame browser: a list of a recording's frames (index and timestamps, from the index only,
// so it scales to long recordings) and a slider, kept in step.
#include <QWidget>

class QListView;
class QSlider;
class QLabel;

namespace tof::io {
class RecordingReader;
}

namespace tof::widgets {

class FrameListModel;

class FrameBrowser : public QWidget {
  Q_OBJECT

 public:
  explicit FrameBrowser(QWidget* parent = nullptr);
  ~FrameBrowser() override;

  /// The reader must outlive the browser's use of it (until the next setRecording).
  void setRecording(const io::RecordingReader* reader);
  int currentFrame() const { return current_; }
  /// True while the slider is being dragged.
  bool isScrubbing() const;
  int frameCount() const;

 public Q_SLOTS:
  void setCurrentFrame(int index);
  void next();
  void previous();
  void first();
  void last();

 Q_SIGNALS:
  void currentFrameChanged(int index);
  void scrubbingChanged(bool scrubbing);

 private:
  FrameListModel* model_;
  QListView* list_;
  QSlider* slider_;
  QLabel* label_;
  QLabel* details_;  // the current frame's stream timestamps
  int current_ = -1;
  const io::RecordingReader* reader_ = nullptr;
};

}  // namespace tof::widgets
