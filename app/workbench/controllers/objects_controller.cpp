#include "app/workbench/controllers/objects_controller.h"

#include <QCoreApplication>
#include <QFileInfo>
#include <QSettings>
#include <QStringList>
#include <QTimer>
#include <algorithm>
#include <cmath>

#include "app/workbench/controllers/frame_display.h"
#include "app/workbench/workbench_state.h"
#include "core/error/errors.h"
#include "core/io/frame.h"
#include "core/io/recording.h"
#include "core/objects/frame_recognition.h"
#include "core/objects/object_model_file.h"
#include "core/objects/tracking.h"
#include "core/serial/atomic_file.h"
#include "widgets/browser/timeline_strip.h"
#include "widgets/common/core_error_text.h"
#include "widgets/common/task_scheduler.h"
#include "widgets/objects/objects_panel.h"

namespace tof::workbench {
namespace {

using Lane = widgets::TaskScheduler::Lane;

QString describeModel(const objects::ObjectModel& m) {
  const auto& c = m.classifier;
  QStringList classes;
  for (const std::string& name : c.classes()) classes << QString::fromStdString(name);
  return ObjectsController::tr("%1 of %2 views; %3 classes: %4; descriptors %5")
      .arg(c.kind() == objects::ObjectClassifierKind::Knn ? ObjectsController::tr("k-NN") : ObjectsController::tr("Random forest"))
      .arg(c.trainingEntries())
      .arg(classes.size())
      .arg(classes.join(", "))
      .arg(QString::fromStdString(objects::descriptorNames(c.kinds())));
}

/// Where the panel's segmentation settings are kept from one session to the next (the
/// workbench's QSettings): what a user set up for their table and camera stays set.
constexpr char kSettingsGroup[] = "objects/segmentation";

QSettings appSettings() { return QSettings("ToFWorkbench", "tofworkbench"); }

void storeSettings(const objects::SegmentationSettings& s) {
  QSettings q = appSettings();
  q.beginGroup(kSettingsGroup);
  q.setValue("components", QString::fromStdString(objects::componentMethodName(s.components)));
  q.setValue("plane", QString::fromStdString(objects::planeMethodName(s.plane)));
  q.setValue("band_min_m", s.bandMin);
  q.setValue("band_max_m", s.bandMax);
  q.setValue("tray_distance_m", s.trayDistance);
  q.setValue("cell_size_m", s.cellSize);
  q.setValue("neighbour_distance_m", s.neighbourDistance);
  q.setValue("max_object_size_m", s.maxObjectSize);
  q.setValue("min_points", s.minPoints);
}

/// The settings storeSettings kept, over the defaults. When one of them cannot be read, or
/// together they are not valid (a hand-edited file, another version's), none is used: the
/// defaults are returned and `refused` says which and why.
objects::SegmentationSettings restoredSettings(QString& refused) {
  objects::SegmentationSettings s;
  QSettings q = appSettings();
  q.beginGroup(kSettingsGroup);
  QStringList bad;
  auto number = [&](const char* key, double& field) {
    if (!q.contains(key)) return;
    bool ok = false;
    const double v = q.value(key).toDouble(&ok);
    if (ok && std::isfinite(v))
      field = v;
    else
      bad << QCoreApplication::translate("tof::workbench::ObjectsController", "%1 = '%2' is not a number")
                 .arg(key, q.value(key).toString());
  };
  try {
    if (q.contains("components")) s.components = objects::parseComponentMethod(q.value("components").toString().toStdString());
    if (q.contains("plane")) s.plane = objects::parsePlaneMethod(q.value("plane").toString().toStdString());
  } catch (const Error& e) {
    bad << widgets::coreErrorText(e);
  }
  number("band_min_m", s.bandMin);
  number("band_max_m", s.bandMax);
  number("tray_distance_m", s.trayDistance);
  number("cell_size_m", s.cellSize);
  number("neighbour_distance_m", s.neighbourDistance);
  number("max_object_size_m", s.maxObjectSize);
  if (q.contains("min_points")) {
    bool ok = false;
    const int v = q.value("min_points").toInt(&ok);
    if (ok)
      s.minPoints = v;
    else
      bad << QCoreApplication::translate("tof::workbench::ObjectsController", "%1 = '%2' is not a whole number")
                 .arg("min_points", q.value("min_points").toString());
  }
  if (bad.isEmpty()) {
    try {
      s.validate();
      return s;
    } catch (const Error& e) {
      bad << widgets::coreErrorText(e);
    }
  }
  refused = QCoreApplication::translate("tof::workbench::ObjectsController",
                                        "The Objects workspace's segmentation settings kept from the last session were not used "
                                        "(%1 in %2): the defaults are.")
                .arg(bad.join("; "), q.fileName());
  return {};
}

}  // namespace

ObjectsController::ObjectsController(WorkbenchState& state, FrameDisplay* display, widgets::ObjectsPanel* panel,
                                     widgets::TimelineStrip* timeline, widgets::TaskScheduler* tasks, std::function<bool()> objectsOpen,
                                     QObject* parent)
    : QObject(parent), s_(state), display_(display), panel_(panel), timeline_(timeline), tasks_(tasks), open_(std::move(objectsOpen)) {
  QString refused;
  panel_->setSettings(restoredSettings(refused));
  if (!refused.isEmpty()) QTimer::singleShot(0, this, [this, refused] { Q_EMIT message(refused, 20000); });
  connect(panel_, &widgets::ObjectsPanel::settingsChanged, this, [this] {
    storeSettings(panel_->settings());
    ++version_;
    recognise();
  });
  connect(panel_, &widgets::ObjectsPanel::clearModelRequested, this, &ObjectsController::clearModel);
  connect(panel_, &widgets::ObjectsPanel::trackRequested, this, &ObjectsController::trackRecording);
  connect(panel_, &widgets::ObjectsPanel::cancelTrackingRequested, this, [this] { tasks_->cancel(Lane::Foreground); });
  connect(panel_, &widgets::ObjectsPanel::showTracksChanged, this, [this] {
    s_.objects.showTracks = panel_->showTracks();
    timeline_->setLanes({});
    showTracksOnTimeline();
    display_->refreshObjects();
  });
}

ObjectsController::~ObjectsController() = default;

bool ObjectsController::isRecognising() const { return pending_ || tasks_->isBusy(Lane::Objects); }

void ObjectsController::recognise() {
  if (!open_()) return;
  showTracksOnTimeline();
  if (s_.shownObjects() && version_ == shownVersion_) {  // found already: drawn again (the panel was closed)
    showResult();
    display_->refreshObjects();
    return;
  }
  if (!s_.frame || !s_.recording) {
    s_.objects.clear();
    panel_->showMessage(tr("Open a recording: the objects of the frame shown are found here."));
    display_->refreshObjects();
    return;
  }
  if (tasks_->isBusy(Lane::Objects)) {
    pending_ = true;
    tasks_->cancel(Lane::Objects);  // it was for a frame or settings no longer shown
    return;
  }
  start();
}

void ObjectsController::start() {
  pending_ = false;
  const objects::SegmentationSettings settings = panel_->settings();
  try {
    settings.validate();
  } catch (const Error& e) {
    s_.objects.clear();  // what was found with the settings before is not what these would find
    panel_->showMessage(widgets::coreErrorText(e));
    display_->refreshObjects();
    return;
  }
  auto frame = s_.frame;
  const Rig rig = s_.recording->rig();
  auto model = model_;
  const int index = s_.shownFrame, version = version_;
  auto out = std::make_shared<objects::FrameRecognition>();
  panel_->setBusy(true);
  tasks_->run(
      Lane::Objects, tr("Finding objects"),
      [frame, rig, settings, model, out](const JobControl& job) {
        *out = objects::recogniseFrame(*frame, rig, settings, model ? &model->classifier : nullptr, job);
      },
      [this, out, frame, index, version](const widgets::TaskResult& r) {
        const bool current = frame == s_.frame && version == version_;
        panel_->setBusy(false);
        if (pending_ || !current) {  // the user moved on meanwhile: the frame shown now
          pending_ = false;
          recognise();
          return;
        }
        if (!r.ok()) {
          s_.objects.clear();
          panel_->showMessage(r.status == widgets::TaskResult::Status::Cancelled ? tr("Stopped.")
                                                                                   : tr("No objects: %1").arg(r.message));
          display_->refreshObjects();
          Q_EMIT recognised(index, false);
          return;
        }
        s_.objects.result = out;
        s_.objects.of = frame;
        s_.objects.frame = index;
        shownVersion_ = version;
        showResult();
        display_->refreshObjects();
        Q_EMIT recognised(index, true);
      });
}

void ObjectsController::showResult() {
  const objects::FrameRecognition* r = s_.shownObjects();
  if (!r) return;
  std::vector<widgets::ObjectsPanel::Row> rows;
  for (const objects::SegmentedObject& o : r->found.objects) {
    widgets::ObjectsPanel::Row row;
    row.id = o.id;
    row.className = QString::fromStdString(o.className);
    row.confidence = o.confidence;
    row.sizeMetres = 2 * o.halfExtent.maxCoeff();
    row.points = o.pixelCount;
    row.merged = o.merged;
    row.touchesBorder = o.touchesBorder;
    row.colour = widgets::objectColour(o.classId, o.id);
    rows.push_back(row);
  }
  QString summary;
  if (r->found.objects.empty())
    summary = tr("No objects in this frame: %1").arg(QString::fromStdString(r->found.note.empty() ? "nothing above the table" : r->found.note));
  else if (model_)
    summary = tr("%n object(s): found in %1 ms, named in %2 ms", "", static_cast<int>(rows.size()))
                  .arg(r->segmentMs, 0, 'f', 0)
                  .arg(r->classifyMs, 0, 'f', 0);
  else
    summary = tr("%n object(s) found in %1 ms. Load a model to name them.", "", static_cast<int>(rows.size())).arg(r->segmentMs, 0, 'f', 0);
  panel_->showObjects(rows, summary);
}

void ObjectsController::closed() {
  pending_ = false;
  tasks_->cancel(Lane::Objects);
  display_->refreshObjects();  // draws nothing while the panel is closed
  timeline_->setLanes({});
}

namespace {

QString trackingSummary(const objects::TrackingRun& run) {
  const objects::TrackSummary& s = run.summary;
  const int followed = std::max(1, s.frames - 1);
  QString text = ObjectsController::tr("%1 track(s) over %2 frame(s): lost %3 time(s), found again %4 time(s), %5 ended lost. "
                                       "Tracking %6 ms a frame; segmentation and recognition on %7 frame(s), %8 ms each.")
                     .arg(s.tracks)
                     .arg(s.frames)
                     .arg(s.lost)
                     .arg(s.redetections)
                     .arg(s.ended)
                     .arg(s.trackMs / followed, 0, 'f', 1)
                     .arg(s.detections)
                     .arg(s.detections > 0 ? s.detectMs / s.detections : 0.0, 0, 'f', 0);
  if (!run.note.empty()) text += "\n" + QString::fromStdString(run.note);
  return text;
}

}  // namespace

bool ObjectsController::trackRecording() {
  if (!s_.recording) {
    Q_EMIT failed(tr("Track recording"), tr("Open a recording first."));
    return false;
  }
  if (tasks_->isBusy(Lane::Foreground)) {
    Q_EMIT failed(tr("Track recording"), tr("Wait for the job running now (status bar) to end, or cancel it."));
    return false;
  }
  const objects::SegmentationSettings segmentation = panel_->settings();
  try {
    segmentation.validate();
  } catch (const Error& e) {
    Q_EMIT failed(tr("Track recording"), widgets::coreErrorText(e));
    return false;
  }
  const std::string folder = s_.recording->folder();
  std::shared_ptr<const objects::ObjectClassifier> classifier;
  if (model_) classifier = std::shared_ptr<const objects::ObjectClassifier>(model_, &model_->classifier);
  auto out = std::make_shared<objects::TrackingRun>();
  tracking_ = true;
  panel_->setTrackingBusy(true);
  tasks_->run(
      Lane::Foreground, tr("Tracking objects"),
      [folder, classifier, segmentation, out](const JobControl& job) {
        // A reader of its own: the recording shown may change while this runs.
        const io::RecordingReader reader(folder);
        objects::TrackerSettings settings;
        settings.colourCamera = segmentation.colourCamera;
        *out = objects::trackRecording([&reader](int i) { return reader.readFrame(i); }, reader.frameCount(), reader.rig(), classifier,
                                       segmentation, settings, job);
      },
      [this, out, folder](const widgets::TaskResult& r) {
        tracking_ = false;
        panel_->setTrackingBusy(false);
        if (!r.ok()) {
          panel_->setTracking(r.status == widgets::TaskResult::Status::Cancelled ? tr("Tracking stopped; the tracks before it are kept.")
                                                                                   : tr("Tracking failed: %1").arg(r.message),
                              s_.objects.tracks != nullptr);
          Q_EMIT tracked(false);
          return;
        }
        s_.objects.tracks = out;
        s_.objects.tracksOf = folder;
        panel_->setTracking(trackingSummary(*out), true);
        timeline_->setLanes({});
        showTracksOnTimeline();
        display_->refreshObjects();
        Q_EMIT message(tr("Tracked %1 object(s) over %2 frame(s)").arg(out->summary.tracks).arg(out->summary.frames), 8000);
        Q_EMIT tracked(true);
      });
  return true;
}

void ObjectsController::showTracksOnTimeline() {
  if (timeline_->laneCount() > 0 || !open_() || !s_.objects.showTracks || !s_.objects.tracks || !s_.recording ||
      s_.recording->folder() != s_.objects.tracksOf)
    return;
  const objects::TrackingRun& run = *s_.objects.tracks;
  std::vector<int> ids;  // in order of first appearance
  std::vector<int> classOf;
  for (const objects::FrameTracks& f : run.frames)
    for (const objects::TrackedObject& t : f.tracks)
      if (std::find(ids.begin(), ids.end(), t.id) == ids.end()) ids.push_back(t.id), classOf.push_back(t.classIndex);
  QVector<widgets::TimelineStrip::Lane> lanes(static_cast<int>(ids.size()));
  for (size_t k = 0; k < ids.size(); ++k) {
    lanes[static_cast<int>(k)].colour = widgets::objectColour(static_cast<std::uint16_t>(classOf[k] + 1), ids[k]);
    lanes[static_cast<int>(k)].state = QVector<char>(s_.recording->frameCount(), 0);
  }
  for (const objects::FrameTracks& f : run.frames)
    for (const objects::TrackedObject& t : f.tracks) {
      const auto k = static_cast<int>(std::find(ids.begin(), ids.end(), t.id) - ids.begin());
      if (f.frame >= 0 && f.frame < lanes[k].state.size()) lanes[k].state[f.frame] = t.state == objects::TrackState::Lost ? 2 : 1;
    }
  timeline_->setLanes(lanes);
}

bool ObjectsController::exportTracks(const QString& path) {
  if (!s_.objects.tracks || !s_.recording || s_.recording->folder() != s_.objects.tracksOf) {
    Q_EMIT failed(tr("Export tracks"), tr("Track the recording first (Objects panel, Track Recording)."));
    return false;
  }
  try {
    const bool csv = path.endsWith(".csv", Qt::CaseInsensitive);
    serial::writeFileAtomic(path.toStdString(), csv ? objects::tracksToCsv(*s_.objects.tracks) : objects::tracksToJson(*s_.objects.tracks));
    Q_EMIT message(tr("Wrote %1").arg(path), 8000);
    return true;
  } catch (const Error& e) {
    Q_EMIT failed(tr("Export tracks"), widgets::coreErrorText(e));
    return false;
  }
}

bool ObjectsController::loadModel(const QString& path) {
  if (tasks_->isBusy(Lane::Foreground)) {
    Q_EMIT failed(tr("Load object model"), tr("Wait for the job running now (status bar) to end, or cancel it."));
    return false;
  }
  auto out = std::make_shared<objects::ObjectModel>();
  const std::string file = path.toStdString();
  tasks_->run(
      Lane::Foreground, tr("Reading the object model"), [out, file](const JobControl&) { *out = objects::readObjectModel(file); },
      [this, out, path](const widgets::TaskResult& r) {
        if (!r.ok()) {
          Q_EMIT failed(tr("Load object model"), r.message);
          Q_EMIT modelLoaded(false);
          return;
        }
        model_ = out;
        modelPath_ = path;
        panel_->setModel(QFileInfo(path).fileName(), describeModel(*model_));
        Q_EMIT message(tr("Object model %1 loaded").arg(QFileInfo(path).fileName()), 5000);
        ++version_;
        recognise();
        Q_EMIT modelLoaded(true);
      });
  return true;
}

void ObjectsController::setLearntModel(std::shared_ptr<const objects::ObjectModel> model, const QString& description) {
  model_ = std::move(model);
  modelPath_.clear();
  panel_->setModel(tr("Learnt model"), description + "; " + describeModel(*model_));
  ++version_;
  recognise();
}

bool ObjectsController::saveModel(const QString& path) {
  if (!model_) {
    Q_EMIT failed(tr("Save object model"), tr("There is no model: load one, or learn objects first."));
    return false;
  }
  try {
    objects::writeObjectModel(*model_, path.toStdString());
    Q_EMIT message(tr("Wrote %1").arg(path), 8000);
    return true;
  } catch (const Error& e) {
    Q_EMIT failed(tr("Save object model"), widgets::coreErrorText(e));
    return false;
  }
}

void ObjectsController::clearModel() {
  model_.reset();
  modelPath_.clear();
  panel_->setModel({}, {});
  ++version_;
  recognise();
}

}  // namespace tof::workbench
