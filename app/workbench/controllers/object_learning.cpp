#include "app/workbench/controllers/object_learning.h"

#include <QStringList>
#include <map>
#include <memory>
#include <set>
#include <opencv2/imgproc.hpp>

#include "app/workbench/controllers/frame_display.h"
#include "app/workbench/controllers/objects_controller.h"
#include "app/workbench/workbench_state.h"
#include "core/error/errors.h"
#include "core/imaging/colour_map.h"
#include "core/io/recording.h"
#include "core/objects/collected_views.h"
#include "core/objects/frame_recognition.h"
#include "core/objects/labelled_views.h"
#include "core/objects/motion_attention.h"
#include "core/objects/object_model_file.h"
#include "core/project/project.h"
#include "widgets/common/core_error_text.h"
#include "widgets/common/image_convert.h"
#include "widgets/common/task_scheduler.h"
#include "widgets/objects/objects_panel.h"

namespace tof::workbench {
namespace {

using Lane = widgets::TaskScheduler::Lane;

/// How far (metres) the marked object may move between two frames shown and still be followed.
constexpr float kFollowStep = 0.10f;

/// The descriptor kinds learnt: every kind but dense SIFT (its codebook needs more views than a
/// learning session has at its start) and the shape measures (16 ms an object on UW RGB-D Object
/// frames, against 3 ms for all the others together: with them a 640x480 frame of ten objects
/// takes 235 ms to name, without them 37 ms). The random forest on them classified 84.8 % of a
/// synthetic object-views set (112 views, 10 folds by instance), the k-NN 64.3 %, and every kind
/// with either 80.4 % and 76.8 % (docs/experiments/objects.md, "Learning in the workbench").
const std::vector<objects::DescriptorKind>& learntKinds() {
  static const std::vector<objects::DescriptorKind> kinds = objects::parseDescriptorKinds("hod,sd,hs,scd,cld,ehd,hu,shape");
  return kinds;
}

/// The object's colour crop under its mask (else its depth), 56 pixels on its longer side.
cv::Mat thumbnailOf(const objects::SegmentedObject& o, const cv::Mat& depth) {
  cv::Mat picture;
  if (!o.colourCrop.empty() && o.colourMask.size() == o.colourCrop.size()) {
    picture = cv::Mat(o.colourCrop.size(), CV_8UC3, cv::Scalar(40, 40, 40));
    o.colourCrop.copyTo(picture, o.colourMask);
  } else if (!o.mask.empty() && !depth.empty()) {
    const cv::Mat d = depth(o.box);
    picture = imaging::renderDepth(d, imaging::percentileWindow(d));
    picture.setTo(cv::Scalar(40, 40, 40), o.mask == 0);
  }
  if (picture.empty()) return picture;
  const double scale = 56.0 / std::max(picture.cols, picture.rows);
  cv::resize(picture, picture, cv::Size(), scale, scale, cv::INTER_AREA);
  return picture;
}

cv::Mat fullMask(const objects::SegmentedObject& o, cv::Size size) {
  cv::Mat m = cv::Mat::zeros(size, CV_8UC1);
  o.mask.copyTo(m(o.box));
  return m;
}

}  // namespace

ObjectLearningController::ObjectLearningController(WorkbenchState& state, FrameDisplay* display, widgets::ObjectsPanel* panel,
                                                   ObjectsController* objects, widgets::TaskScheduler* tasks, QObject* parent)
    : QObject(parent), s_(state), display_(display), panel_(panel), objects_(objects), tasks_(tasks) {
  connect(panel_, &widgets::ObjectsPanel::learnToggled, this, &ObjectLearningController::setLearning);
  connect(panel_, &widgets::ObjectsPanel::rejectViewRequested, this, &ObjectLearningController::reject);
}

ObjectLearningController::~ObjectLearningController() = default;

int ObjectLearningController::viewCount() const { return static_cast<int>(views_.size()); }

std::string ObjectLearningController::projectFolder() const { return s_.project ? s_.project->folder : std::string(); }

void ObjectLearningController::projectShown() {
  setLearning(false);
  views_.clear();
  thumbnails_.clear();
  if (s_.project) {
    try {
      views_ = objects::readCollectedViews(projectFolder());
    } catch (const Error& e) {
      Q_EMIT message(tr("The project's collected object views cannot be read: %1").arg(widgets::coreErrorText(e)), 10000);
    }
  }
  thumbnails_.resize(static_cast<int>(views_.size()));  // drawn when learning from them reads their frames
  showViews();
  if (!views_.empty()) retrain();
}

void ObjectLearningController::setLearning(bool on) {
  if (on && !s_.project) {
    panel_->setLearning(false);
    panel_->setLearningText(tr("Learning keeps the views it collects in a project: make one (File > New Project) or open one."));
    return;
  }
  if (on && panel_->learnClass().isEmpty()) {
    panel_->setLearning(false);
    panel_->setLearningText(tr("Name the object first (or pick a class the model knows)."));
    return;
  }
  learning_ = on;
  marked_ = false;
  panel_->setLearning(on);
  if (on) {
    className_ = panel_->learnClass().toStdString();
    panel_->setLearningText(tr("Click the %1 in the 2D view.").arg(panel_->learnClass()));
  } else if (!views_.empty()) {
    panel_->setLearningText(tr("%n view(s) collected. Press Learn to collect more.", "", viewCount()));
  }
}

bool ObjectLearningController::mark(QPoint viewPixel) {
  if (!learning_) return false;
  const objects::FrameRecognition* r = s_.shownObjects();
  const cv::Point p = display_->tofPixelUnder(viewPixel);
  if (!r || p.x < 0) return false;
  for (const objects::SegmentedObject& o : r->found.objects) {
    if (!o.box.contains(p) || !o.mask.at<uchar>(p - o.box.tl())) continue;
    marked_ = true;
    collect(fullMask(o, s_.frame->depth.size()), thumbnailOf(o, s_.frame->depth), o.centroid, "marked");
    warnIfKnownAsOther(o);
    return true;
  }
  panel_->setLearningText(tr("No object was found there: click inside one of the outlines."));
  return false;
}

void ObjectLearningController::frameRecognised(int index, bool ok) {
  if (!learning_ || !marked_ || !ok || !s_.frame) return;
  if (index == lastFrame_ && s_.recordingId() == lastRecording_) return;  // this frame's view is taken
  const objects::FrameRecognition* r = s_.shownObjects();
  if (!r) return;
  // Following: the segmented object nearest where the marked one was.
  const objects::SegmentedObject* best = nullptr;
  float bestDistance = kFollowStep;
  for (const objects::SegmentedObject& o : r->found.objects) {
    const float d = (o.centroid - centroid_).norm();
    if (d < bestDistance) best = &o, bestDistance = d;
  }
  if (best) {
    collect(fullMask(*best, s_.frame->depth.size()), thumbnailOf(*best, s_.frame->depth), best->centroid, "followed");
    warnIfKnownAsOther(*best);
    return;
  }
  // Not on the table where it was: by its motion since the frame before (held up, carried).
  if (index < 1 || tasks_->isBusy(Lane::Learning)) return;
  auto frame = s_.frame;
  const std::string folder = s_.recording->folder();
  const Rig rig = s_.recording->rig();
  struct Out {
    objects::MotionRegion region;
    objects::SegmentedObject object;
  };
  auto out = std::make_shared<Out>();
  tasks_->run(
      Lane::Learning, tr("Looking for the moving object"),
      [frame, folder, rig, index, out](const JobControl&) {
        const io::RecordingReader reader(folder);
        out->region = objects::motionAttention(reader.readFrame(index - 1), *frame, rig);
        if (out->region.found()) out->object = objects::objectFromTruthMask(*frame, rig, out->region.mask, {});
      },
      [this, out, frame, index](const widgets::TaskResult& res) {
        if (!res.ok() || frame != s_.frame || !learning_) return;  // moved on meanwhile
        if (!out->region.found() || out->object.pixelCount == 0) {
          panel_->setLearningText(tr("Frame %1: the %2 is neither where it was nor moving (%3).")
                                      .arg(index)
                                      .arg(QString::fromStdString(className_))
                                      .arg(QString::fromStdString(out->region.note.empty() ? "no depth under it" : out->region.note)));
          return;
        }
        collect(out->region.mask, thumbnailOf(out->object, frame->depth), out->object.centroid, "motion");
      });
}

void ObjectLearningController::collect(const cv::Mat& mask, const cv::Mat& thumbnail, const Eigen::Vector3f& centroid,
                                       const std::string& source) {
  objects::CollectedView view{className_, s_.recordingId(), s_.shownFrame, source, ""};
  try {
    views_ = objects::addCollectedView(projectFolder(), view, mask);  // kept the moment it is taken
  } catch (const Error& e) {
    panel_->setLearningText(tr("The view could not be kept: %1").arg(widgets::coreErrorText(e)));
    return;
  }
  thumbnails_.push_back(thumbnail.empty() ? QImage() : widgets::toQImage(thumbnail).copy());
  centroid_ = centroid;
  lastFrame_ = s_.shownFrame;
  lastRecording_ = s_.recordingId();
  panel_->setLearningText(tr("Learning the %1: %n view(s) collected; step through the frames to collect more.", "", viewCount())
                              .arg(QString::fromStdString(className_)));
  showViews();
  Q_EMIT viewsChanged(viewCount());
  retrain();
}

void ObjectLearningController::warnIfKnownAsOther(const objects::SegmentedObject& o) {
  // The model in use already knows it, confidently, under another name: most likely the same
  // object learnt twice. Said, not refused: two classes may look alike on purpose.
  if (o.className.empty() || o.className == className_ || o.confidence < 0.8f) return;
  panel_->setLearningText(tr("Learning the %1 (%n view(s)), but the model takes it for a %2 (%3 %): if it is the same object, "
                             "learn it under one name and reject these views.", "", viewCount())
                              .arg(QString::fromStdString(className_), QString::fromStdString(o.className))
                              .arg(100.0 * o.confidence, 0, 'f', 0));
}

void ObjectLearningController::reject(int index) {
  if (index < 0 || index >= viewCount()) return;
  try {
    views_ = objects::removeCollectedView(projectFolder(), index);
  } catch (const Error& e) {
    panel_->setLearningText(tr("The view could not be removed: %1").arg(widgets::coreErrorText(e)));
    return;
  }
  thumbnails_.remove(index);
  showViews();
  Q_EMIT viewsChanged(viewCount());
  retrain();
}

void ObjectLearningController::showViews() {
  QStringList tips;
  for (const objects::CollectedView& v : views_)
    tips << tr("%1, %2 frame %3 (%4)").arg(QString::fromStdString(v.className), QString::fromStdString(v.recording)).arg(v.frame).arg(QString::fromStdString(v.source));
  QVector<QImage> shown = thumbnails_;
  for (QImage& t : shown)
    if (t.isNull()) {
      t = QImage(56, 56, QImage::Format_RGB888);
      t.fill(QColor(60, 60, 60));
    }
  panel_->setViews(shown, tips);
  std::set<std::string> names;
  for (const objects::CollectedView& v : views_) names.insert(v.className);
  if (objects_->model())
    for (const std::string& c : objects_->model()->classifier.classes()) names.insert(c);
  QStringList known;
  for (const std::string& n : names) known << QString::fromStdString(n);
  panel_->setKnownClasses(known);
}

void ObjectLearningController::retrain() {
  if (!s_.project) return;
  if (tasks_->isBusy(Lane::Learning)) {
    retrainAgain_ = true;
    return;
  }
  retrainAgain_ = false;
  std::set<std::string> classes;
  for (const objects::CollectedView& v : views_) classes.insert(v.className);
  // Recordings by id, as the project names them now.
  std::map<std::string, std::string> folders;
  for (const project::ProjectRecording& r : s_.project->recordings) folders[r.id] = s_.project->recordingPath(r);
  const std::string project = projectFolder();
  const auto views = views_;
  struct Out {
    std::shared_ptr<objects::ObjectModel> model;
    std::vector<cv::Mat> thumbnails;
    std::string note;
  };
  auto out = std::make_shared<Out>();
  const bool train = classes.size() >= 2;
  retraining_ = true;
  tasks_->run(
      Lane::Learning, tr("Learning the objects"),
      [project, views, folders, train, out](const JobControl& job) {
        std::map<std::string, std::unique_ptr<io::RecordingReader>> readers;
        auto reader = [&](const std::string& id) -> const io::RecordingReader& {
          auto& r = readers[id];
          if (!r) {
            const auto f = folders.find(id);
            if (f == folders.end()) throw FileNotFoundError("recording '" + id + "' (not in the project)");
            r = std::make_unique<io::RecordingReader>(f->second);
          }
          return *r;
        };
        const auto objects = objects::loadCollectedViews(
            project, views, [&](const std::string& id, int f) { return reader(id).readFrame(f); },
            [&](const std::string& id) { return reader(id).rig(); }, {}, &out->note);
        // A thumbnail per view, from its object (views left out keep none).
        out->thumbnails.resize(views.size());
        for (size_t i = 0; i < views.size(); ++i)
          for (const objects::LabelledObject& o : objects)
            if (o.sequence == views[i].recording && o.frame == views[i].frame && o.className == views[i].className) {
              // The colour crop is the object's own; only without one is the frame read again, for its depth.
              out->thumbnails[i] = thumbnailOf(o.object, o.object.colourCrop.empty() ? reader(o.sequence).readFrame(o.frame).depth : cv::Mat());
              break;
            }
        if (!train) return;
        job.checkCancelled();
        auto model = std::make_shared<objects::ObjectModel>();
        model->classifier = objects::ObjectClassifier::trainForest(objects::describeObjects(objects, learntKinds(), {}, nullptr, 1, job),
                                                                   objects::defaultObjectForestSettings(), job);
        model->provenance.software = "tofworkbench (learning mode)";
        model->provenance.sources = {project + "/objects/views.json"};
        model->provenance.instances = static_cast<int>(objects.size());
        out->model = model;
      },
      [this, out, views, train, classes](const widgets::TaskResult& r) {
        retraining_ = false;
        if (r.ok() && views.size() == views_.size()) {  // the same views (none added or rejected meanwhile)
          for (size_t i = 0; i < out->thumbnails.size(); ++i)
            if (!out->thumbnails[i].empty()) thumbnails_[static_cast<int>(i)] = widgets::toQImage(out->thumbnails[i]).copy();
          showViews();
        }
        if (retrainAgain_) {
          retrain();
          return;
        }
        if (!r.ok()) {
          panel_->setLearningText(tr("Learning from the views failed: %1").arg(r.message));
          Q_EMIT learnt(false);
          return;
        }
        if (!train) {
          if (!views.empty())
            panel_->setLearningText(tr("%n view(s) of one object: learn a second one to tell them apart.", "", static_cast<int>(views.size())));
          Q_EMIT learnt(false);
          return;
        }
        objects_->setLearntModel(out->model, tr("from the views collected in this project"));
        if (!out->note.empty()) Q_EMIT message(QString::fromStdString(out->note), 10000);
        Q_EMIT learnt(true);
      });
}

}  // namespace tof::workbench
