#pragma once
// The Objects workspace's learning mode (seed 001's object learning): the user names an object,
// presses Learn and clicks it once in the 2D view; from then on every frame shown adds a view of
// it, found by following the segmented object from frame to frame (the one nearest where it was)
// or, when segmentation does not see it (held up in a hand), by motion attention between the
// frame before and this one. Each view is kept in the project (objects/views.json and a mask,
// core/objects/collected_views) the moment it is taken, shown as a thumbnail that can be
// rejected, and a random forest is learnt again in the background from every view kept; with two
// classes or more it names the objects the workspace finds.
#include <QImage>
#include <QObject>
#include <QPoint>
#include <QString>
#include <QVector>
#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

namespace tof::objects {
struct CollectedView;
struct SegmentedObject;
}

namespace tof::widgets {
class ObjectsPanel;
class TaskScheduler;
}  // namespace tof::widgets

namespace tof::workbench {

struct WorkbenchState;
class FrameDisplay;
class ObjectsController;

class ObjectLearningController : public QObject {
  Q_OBJECT

 public:
  ObjectLearningController(WorkbenchState& state, FrameDisplay* display, widgets::ObjectsPanel* panel, ObjectsController* objects,
                           widgets::TaskScheduler* tasks, QObject* parent);
  ~ObjectLearningController() override;

  /// A project was opened (or none): its collected views are read and learnt from.
  void projectShown();
  /// The 2D view was clicked at `viewPixel`: while learning waits for it, the object there is
  /// marked and its first view taken. False when nothing was marked.
  bool mark(QPoint viewPixel);
  /// The objects of frame `index` were found: the marked object's view of it is taken.
  void frameRecognised(int index, bool ok);
  int viewCount() const;
  bool isLearning() const { return learning_; }
  bool isRetraining() const { return retraining_ || retrainAgain_; }

 Q_SIGNALS:
  /// A view was added or rejected (and saved); `count` views are kept now.
  void viewsChanged(int count);
  /// Learning from the views ended (`ok` false: fewer than two classes, or it failed).
  void learnt(bool ok);
  void message(const QString& text, int timeoutMs);

 private:
  void setLearning(bool on);
  void collect(const cv::Mat& mask, const cv::Mat& thumbnail, const Eigen::Vector3f& centroid, const std::string& source);
  void reject(int index);
  /// Says so when the model in use confidently calls the object being learnt something else.
  void warnIfKnownAsOther(const objects::SegmentedObject& o);
  void retrain();
  void showViews();
  std::string projectFolder() const;

  WorkbenchState& s_;
  FrameDisplay* display_;
  widgets::ObjectsPanel* panel_;
  ObjectsController* objects_;
  widgets::TaskScheduler* tasks_;
  bool learning_ = false;
  bool marked_ = false;       // the object to learn was clicked
  std::string className_;
  Eigen::Vector3f centroid_ = Eigen::Vector3f::Zero();  // where the object was last seen
  int lastFrame_ = -1;        // the frame whose view was taken last
  std::string lastRecording_;
  std::vector<objects::CollectedView> views_;
  QVector<QImage> thumbnails_;
  bool retraining_ = false, retrainAgain_ = false;
};

}  // namespace tof::workbench
