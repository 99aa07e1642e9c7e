#pragma once
// The Objects workspace (Tools > Objects): the shown frame's whole objects found (seeds 001 and
// 002: the table plane, the points above it, split into objects) and named by an object model
// from `tofcli objects train`, in the background on the scheduler's objects lane, again whenever
// the frame or a segmentation setting changes. The result goes into the workbench's state
// (WorkbenchState::objects), which the frame display draws and the panel lists.
#include <QObject>
#include <QString>
#include <functional>
#include <memory>

namespace tof::objects {
struct ObjectModel;
}

namespace tof::widgets {
class ObjectsPanel;
class TaskScheduler;
class TimelineStrip;
}  // namespace tof::widgets

namespace tof::workbench {

struct WorkbenchState;
class FrameDisplay;

class ObjectsController : public QObject {
  Q_OBJECT

 public:
  ObjectsController(WorkbenchState& state, FrameDisplay* display, widgets::ObjectsPanel* panel, widgets::TimelineStrip* timeline,
                    widgets::TaskScheduler* tasks, std::function<bool()> objectsOpen, QObject* parent);
  ~ObjectsController() override;

  /// The frame shown changed (or the panel opened, or a setting changed): its objects again,
  /// once the one running now (if any) has stopped.
  void recognise();
  /// The panel was closed: the running job stops and the views drop what they drew.
  void closed();
  /// Recognition of the shown frame is running or waiting for the one running to stop.
  bool isRecognising() const;

  /// Reads an object model (tofcli objects train) in the background; modelLoaded follows. False
  /// (and the panel says why) if it could not start.
  bool loadModel(const QString& path);
  void clearModel();
  /// The model learnt from the views collected (learning mode) is the one in use from now on;
  /// `description` says where it came from.
  void setLearntModel(std::shared_ptr<const objects::ObjectModel> model, const QString& description);
  /// Writes the model in use (objects_model_file) atomically. False, with a message, if there is
  /// none or the file cannot be written.
  bool saveModel(const QString& path);
  const objects::ObjectModel* model() const { return model_.get(); }
  QString modelPath() const { return modelPath_; }

  /// Tracks every object of the recording shown from its first frame to its last (seed 002:
  /// CamShift on colour and depth, re-detection by segmentation and the model), in the
  /// background with progress and cancel; tracked follows. False (with a message) if it could
  /// not start.
  bool trackRecording();
  bool isTracking() const { return tracking_; }
  /// The tracks as CSV (.csv) or JSON (any other name), written atomically. False, with a
  /// message, when there are none for the recording shown or the file cannot be written.
  bool exportTracks(const QString& path);

 Q_SIGNALS:
  /// The objects of frame `index` are in the state (or it failed: `ok` false, the panel says why).
  void recognised(int index, bool ok);
  void modelLoaded(bool ok);
  /// Tracking the recording ended (`ok` false: cancelled or failed, the panel says why).
  void tracked(bool ok);
  void message(const QString& text, int timeoutMs);
  void failed(const QString& title, const QString& message);

 private:
  void start();
  void showResult();
  /// The timeline's bars for the tracks of the recording shown (set again after it was cleared).
  void showTracksOnTimeline();

  WorkbenchState& s_;
  FrameDisplay* display_;
  widgets::ObjectsPanel* panel_;
  widgets::TimelineStrip* timeline_;
  widgets::TaskScheduler* tasks_;
  std::function<bool()> open_;
  bool tracking_ = false;
  std::shared_ptr<const objects::ObjectModel> model_;
  QString modelPath_;
  bool pending_ = false;  // asked for while a job runs: starts when it ends
  int version_ = 0;       // settings and model: a result made with older ones is dropped
  int shownVersion_ = -1; // the version the state's result was made with
};

}  // namespace tof::workbench
