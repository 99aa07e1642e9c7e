#include "app/workbench/controllers/training_controller.h"

#include <QCoreApplication>
#include <QDateTime>
#include <QPointer>
#include <QTimer>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <utility>
#include <opencv2/core.hpp>

#include "app/workbench/controllers/frame_display.h"
#include "app/workbench/controllers/labelling_controller.h"
#include "app/workbench/software_version.h"
#include "app/workbench/workbench_state.h"
#include "core/error/errors.h"
#include "core/evaluation/metrics.h"
#include "core/features/frame_features.h"
#include "core/forest/label_next.h"
#include "core/forest/live_trainer.h"
#include "core/forest/model_info.h"
#include "core/forest/model_file.h"
#include "core/forest/pixel_forest.h"
#include "core/io/recording.h"
#include "core/preprocess/preprocess.h"
#include "core/project/project.h"
#include "core/session/project_session.h"
#include "widgets/common/core_error_text.h"
#include "widgets/common/task_scheduler.h"
#include "widgets/evaluation/evaluation_panel.h"
#include "widgets/labelling/label_panel.h"
#include "widgets/preprocess/preprocess_panel.h"

namespace tof::workbench {
namespace {

QString fromStd(const std::string& s) { return QString::fromStdString(s); }
using Lane = widgets::TaskScheduler::Lane;

/// Live mode's budget of labelled pixels on the classification grid (about 40,000 painted pixels
/// at the default subsampling of 2: more than the SR4000's frames get in a session of strokes).
constexpr long kLiveTrainingPixels = 10000;

}  // namespace

TrainingController::TrainingController(WorkbenchState& state, Parts parts, std::function<bool()> labellingOpen, QObject* parent)
    : QObject(parent),
      s_(state),
      display_(parts.display),
      labelling_(parts.labelling),
      labelPanel_(parts.labelPanel),
      preprocess_(parts.preprocess),
      tasks_(parts.tasks),
      labellingOpen_(std::move(labellingOpen)) {
  liveTimer_ = new QTimer(this);
  liveTimer_->setSingleShot(true);
  liveTimer_->setInterval(60);  // debounce: a burst of strokes trains once
  connect(liveTimer_, &QTimer::timeout, this, [this] {
    liveRun_ = true;
    train();
  });
  rankTimer_ = new QTimer(this);
  rankTimer_->setSingleShot(true);
  rankTimer_->setInterval(800);  // after Live mode's burst of trainings, not during it
  connect(rankTimer_, &QTimer::timeout, this, &TrainingController::rankFramesForLabelling);
  connect(labelPanel_, &widgets::LabelPanel::trainRequested, this, &TrainingController::train);
  connect(labelPanel_, &widgets::LabelPanel::historyChosen, this, &TrainingController::restoreModel);
  connect(labelPanel_, &widgets::LabelPanel::liveToggled, this, &TrainingController::liveToggled);
  connect(tasks_, &widgets::TaskScheduler::finished, this, [this](Lane lane) {
    if (lane != Lane::Foreground) return;
    // A training asked for while any job ran (a prediction, the demo, another training) starts
    // now, after that job's own result has been handled.
    if (pendingTrain_)
      QTimer::singleShot(0, this, [this] {
        if (!pendingTrain_ || tasks_->isBusy(Lane::Foreground)) return;
        pendingTrain_ = false;
        train();
      });
  });
}

TrainingController::~TrainingController() = default;

void TrainingController::labelsEdited() {
  if (labelPanel_->liveTraining()) liveTimer_->start();
}

void TrainingController::liveToggled(bool on) {
  if (on) liveTimer_->start();
}

void TrainingController::frameShown(int index) {
  if (s_.forest.model && labellingOpen_() && !(s_.forest.recording == s_.recordingIndex && s_.forest.frame == index))
    predictShownFrame();
}

void TrainingController::releaseRecording() {
  // The trainer's reader and frames belong to the recording (and rig) shown until now; a training
  // still running keeps its own reference until it ends.
  trainer_.reset();
  clearPrediction();
  explainFeatures_.reset();
  explainModel_.reset();
  tasks_->cancel(Lane::Ranking);
  labelPanel_->setLabelNext({}, 0, tr("Label next: train a forest to rank this recording's frames."));
}

void TrainingController::classesChanged() {
  // A model that predicts a class the project no longer has would show it under a wrong name.
  QString why;
  if (s_.forest.model && !modelFitsClasses(*s_.forest.model, &why)) {
    labelPanel_->setStatus(why);
    s_.forest.model.reset();
    Q_EMIT modelChanged();
    clearPrediction();
  }
}

void TrainingController::clearHistory() {
  s_.forest.model.reset();
  Q_EMIT modelChanged();
  historyIndex_ = -1;
  showHistory();
}

QStringList TrainingController::historyLabels() const {
  QStringList names;
  for (const auto& e : history().entries()) names << labelOf(e);
  return names;
}

void TrainingController::clearPrediction() { s_.forest.clear(); }

bool TrainingController::modelFitsClasses(const forest::PixelModel& m, QString* why) const {
  if (!s_.project) return false;
  for (const labels::ClassInfo& c : m.classes.classes()) {
    const labels::ClassInfo* now = s_.project->classes.find(c.id);
    if (!now || now->name != c.name) {
      if (why) *why = tr("The forest was trained with class '%1', which has changed; train again.").arg(fromStd(c.name));
      return false;
    }
  }
  return true;
}

void TrainingController::evaluateModels(widgets::EvaluationPanel* panel, int a, int b) {
  const int n = history().size();
  if (!s_.project || !s_.recording || a < 0 || a >= n || b >= n) {
    panel->showMessage(tr("Choose models of the project's history (train one first)."));
    Q_EMIT evaluated(false);
    return;
  }
  if (!s_.recording->info().hasGroundTruth) {
    panel->showMessage(tr("This recording has no ground truth to evaluate on; choose one that has."));
    Q_EMIT evaluated(false);
    return;
  }
  if (tasks_->isBusy(Lane::Foreground)) {
    panel->showMessage(tr("Busy: evaluate again when the running job has finished."));
    Q_EMIT evaluated(false);
    return;
  }
  // Frames with ground truth that nobody painted: the models were not trained on them.
  std::vector<int> frames;
  for (int i = 0; i < s_.recording->frameCount(); ++i)
    if (!labelling_->hasPaintedLabels(i))
      frames.push_back(i);
  if (frames.empty()) {
    panel->showMessage(tr("Every frame carries painted labels: no frame is left that the models were not trained on."));
    Q_EMIT evaluated(false);
    return;
  }
  struct Job {
    std::string file;
    std::shared_ptr<const forest::PixelModel> model;
  };
  std::vector<Job> jobs = {{history().entry(a).file, history().entry(a).model}};
  if (b >= 0 && b != a) jobs.push_back({history().entry(b).file, history().entry(b).model});
  const std::string folder = s_.recording->folder();
  auto results = std::make_shared<std::vector<evaluation::ConfusionMatrix>>();
  tasks_->run(
      Lane::Foreground, tr("Evaluating models"),
      [jobs, folder, frames, results](const JobControl& job) {
        const io::RecordingReader reader(folder);
        for (size_t m = 0; m < jobs.size(); ++m) {
          const auto model = jobs[m].model ? jobs[m].model : std::make_shared<const forest::PixelModel>(forest::readPixelModel(jobs[m].file));
          evaluation::ConfusionMatrix cm(model->classes);
          for (size_t k = 0; k < frames.size(); ++k) {
            job.checkCancelled();
            job.report(static_cast<long>(m * frames.size() + k), static_cast<long>(jobs.size() * frames.size()), "evaluating");
            const io::Frame f = reader.readFrame(frames[k]);
            cm.add(f.groundTruth, forest::predictFrame(*model, features::prepareFrame(f, reader.rig(), forest::predictionSpec(*model), model->preprocess, job)).label);
          }
          results->push_back(std::move(cm));
        }
      },
      [this, panel, results, frames](const widgets::TaskResult& r) {
        if (!r.ok()) {
          panel->showMessage(tr("Evaluation failed: %1").arg(r.message));
          Q_EMIT evaluated(false);
          return;
        }
        panel->showResults(results->at(0), results->size() > 1 ? &results->at(1) : nullptr,
                                 tr("On %n ground-truth frame(s) without painted labels (%1 pixels).", nullptr, static_cast<int>(frames.size()))
                                     .arg(results->at(0).total()));
        Q_EMIT evaluated(true);
      });
}

forest::ModelHistory& TrainingController::history() { return s_.session ? s_.session->models() : noProject_; }

const forest::ModelHistory& TrainingController::history() const { return s_.session ? s_.session->models() : noProject_; }

void TrainingController::loadHistory() {
  historyIndex_ = -1;
  s_.forest.model.reset();
  Q_EMIT modelChanged();
  showHistory();
}

QString TrainingController::labelOf(const forest::ModelHistory::Entry& e) const {
  if (!std::isfinite(e.trainMs) || !e.model) return fromStd(e.name);  // found on disk: its file's name
  const forest::PixelModel& m = *e.model;
  return tr("%1: %2 pixels, %3 classes, %4 ms%5")
      .arg(QDateTime::fromMSecsSinceEpoch(e.trainedMs).toLocalTime().toString("HH:mm:ss"))
      .arg(m.provenance.trainingPixels)
      .arg(m.classCount())
      .arg(e.trainMs, 0, 'f', 0)
      .arg((std::isfinite(m.provenance.oobAccuracy) ? tr(", out-of-bag %1 %").arg(100 * m.provenance.oobAccuracy, 0, 'f', 1) : QString()) +
           (e.live ? tr(" (live)") : QString()));
}

void TrainingController::explainPixel(QPoint tofPixel) {
  const auto model = s_.forest.model;
  if (!labelPanel_->explainPixel() || !labellingOpen_()) return;
  if (!model || !s_.recording || tofPixel.x() < 0) {
    labelPanel_->setDecisionPath({});
    explainPending_ = QPoint(-1, -1);
    return;
  }
  if (explainFeatures_ && explainModel_ == model && explainRecording_ == s_.recordingIndex && explainFrame_ == s_.shownFrame) {
    showDecisionPath(tofPixel);
    return;
  }
  explainPending_ = tofPixel;
  if (tasks_->isBusy(Lane::Explain)) return;  // the frame being prepared: its end explains the newest pixel
  labelPanel_->setDecisionPath(tr("Preparing the frame for the decision path..."));
  explainFeatures_.reset();
  const std::string folder = s_.recording->folder();
  const int frame = s_.shownFrame, recording = s_.recordingIndex;
  auto out = std::make_shared<std::shared_ptr<const features::FrameFeatures>>();
  tasks_->run(
      Lane::Explain, tr("Preparing the decision path"),
      [model, folder, frame, out](const JobControl& job) {
        const io::RecordingReader reader(folder);
        *out = std::make_shared<const features::FrameFeatures>(
            features::prepareFrame(reader.readFrame(frame), reader.rig(), forest::predictionSpec(*model), model->preprocess, job));
      },
      [this, model, frame, recording, out](const widgets::TaskResult& r) {
        if (r.status == widgets::TaskResult::Status::Failed) {
          labelPanel_->setDecisionPath(tr("The decision path could not be made: %1").arg(r.message));
          return;
        }
        if (r.status == widgets::TaskResult::Status::Done && *out) {
          explainFeatures_ = *out;
          explainModel_ = model;
          explainFrame_ = frame;
          explainRecording_ = recording;
        }
        // Explains the newest pixel: at once if the frame prepared is still the one shown, else
        // after preparing the one shown now.
        if (explainPending_.x() >= 0) explainPixel(explainPending_);
      },
      true);
}

void TrainingController::showDecisionPath(QPoint p) {
  const forest::PixelModel& m = *explainModel_;
  forest::DecisionPath d;
  try {
    d = forest::decisionPath(m, *explainFeatures_, p.x(), p.y());
  } catch (const std::exception& e) {
    labelPanel_->setDecisionPath(widgets::coreErrorText(e));
    return;
  }
  QString text = d.x == p.x() && d.y == p.y() ? tr("pixel (%1, %2)").arg(d.x).arg(d.y)
                                              : tr("pixel (%1, %2), classified at (%3, %4)").arg(p.x()).arg(p.y()).arg(d.x).arg(d.y);
  if (!d.classified) {
    labelPanel_->setDecisionPath(text + tr(": not classified (no valid depth there)"));
    return;
  }
  const auto& classes = m.classes.classes();
  auto best = [&](const std::vector<float>& dist) {
    size_t k = 0;
    for (size_t c = 1; c < dist.size(); ++c)
      if (dist[c] > dist[k]) k = c;
    return k < classes.size() && k < dist.size() ? QString("%1 %2").arg(fromStd(classes[k].name)).arg(dist[k], 0, 'f', 2) : QString("?");
  };
  text += tr(": %1 (mean of %n tree(s))", nullptr, static_cast<int>(d.trees.size())).arg(best(d.posterior));
  for (size_t t = 0; t < d.trees.size(); ++t) {
    const forest::TreePath& tree = d.trees[t];
    text += "\n" + tr("tree %1 -> %2, leaf at depth %3").arg(t + 1).arg(best(tree.leaf)).arg(tree.leafDepth);
    for (const forest::PathStep& step : tree.steps) {
      const QString value = std::isnan(step.value) ? tr("missing") : QString::number(step.value, 'g', 4);
      const QString test = std::isnan(step.value) ? tr("goes right") : QString(step.left ? "< %1" : ">= %1").arg(step.threshold, 0, 'g', 4);
      text += QString("\n  %1 %2 = %3 %4").arg(step.depth + 1, 2).arg(fromStd(step.description), value, test);
    }
  }
  labelPanel_->setDecisionPath(text);
}

int TrainingController::adoptModels(const std::vector<std::pair<std::string, std::shared_ptr<const forest::PixelModel>>>& models,
                                    const std::vector<double>& trainMs) {
  const std::string shown = historyIndex_ >= 0 && historyIndex_ < history().size() ? history().entry(historyIndex_).file : std::string();
  int joined = 0;
  for (size_t i = 0; i < models.size(); ++i)
    joined += history().adopt(models[i].first, models[i].second, i < trainMs.size() ? trainMs[i] : NAN) ? 1 : 0;
  if (!shown.empty()) historyIndex_ = history().indexOf(shown);
  showHistory();
  return joined;
}

double TrainingController::lastTrainingMs() const {
  double ms = NAN;
  std::int64_t newest = -1;
  for (const auto& e : history().entries())
    if (std::isfinite(e.trainMs) && e.trainedMs >= newest) newest = e.trainedMs, ms = e.trainMs;
  return ms;
}

void TrainingController::showHistory() { labelPanel_->setHistory(historyLabels(), historyIndex_); }

void TrainingController::addToHistory(std::shared_ptr<const forest::PixelModel> model, double ms, bool live) {
  if (!s_.session) return;
  // Live mode trains after every stroke: of its models only the newest ten stay on disk. The
  // session's writer is the writing lane: off the GUI thread, in order with the labels, finished
  // before closing; what failed comes back here on the GUI thread.
  QPointer<TrainingController> self(this);
  historyIndex_ = s_.session->addModel(std::move(model), ms, live, softwareVersion(), [self](std::exception_ptr problem) {
    if (!problem || !self) return;
    try {
      std::rethrow_exception(problem);
    } catch (const std::exception& e) {
      Q_EMIT self->message(tr("Model not kept in the project: %1").arg(QString::fromStdString(e.what())), 15000);
    }
  });
  showHistory();
}

bool TrainingController::restoreModel(int index) {
  if (index < 0 || index >= history().size()) return false;
  std::shared_ptr<const forest::PixelModel> model;
  try {
    model = history().model(index);  // an entry found on disk is read now (those of this session keep theirs)
  } catch (const Error& e) {
    Q_EMIT failed(tr("Restore model"), widgets::coreErrorText(e));
    showHistory();
    return false;
  }
  QString why;
  if (!modelFitsClasses(*model, &why)) {
    Q_EMIT failed(tr("Restore model"), why);
    showHistory();
    return false;
  }
  s_.forest.model = model;
  Q_EMIT modelChanged();
  historyIndex_ = index;
  showHistory();
  clearPrediction();
  labelPanel_->setStatus(tr("Restored %1").arg(labelOf(history().entry(index))));
  predictShownFrame();
  rankTimer_->start();
  return true;
}

bool TrainingController::isTraining() const { return tasks_->isBusy(Lane::Foreground) || pendingTrain_ || liveTimer_->isActive(); }

void TrainingController::rankFramesForLabelling() {
  if (!s_.forest.model || !s_.recording) return;
  if (tasks_->isBusy(Lane::Foreground) || liveTimer_->isActive() || pendingTrain_) {
    rankTimer_->start();  // training first: both cores go to it
    return;
  }
  if (tasks_->isBusy(Lane::Ranking)) {
    tasks_->cancel(Lane::Ranking);  // ranking for an older forest
    rankTimer_->start();
    return;
  }
  auto model = s_.forest.model;
  const std::string folder = s_.recording->folder();
  const int frames = s_.recording->frameCount();
  const io::RecordingReader* shown = s_.recording.get();
  auto ranked = std::make_shared<std::vector<forest::FrameUncertainty>>();
  labelPanel_->setLabelNext({}, frames, tr("Label next: ranking the frames..."));
  tasks_->run(
      Lane::Ranking, tr("Ranking frames"),
      [model, folder, ranked](const JobControl& job) {
        const io::RecordingReader reader(folder);
        *ranked = forest::rankFramesForLabelling(*model, reader, {}, 200, 16, job);
      },
      [this, ranked, frames, shown, model](const widgets::TaskResult& r) {
        using Status = widgets::TaskResult::Status;
        if (r.status == Status::Failed) labelPanel_->setLabelNext({}, 0, tr("Label next: %1").arg(r.message));
        if (r.status != Status::Done || s_.recording.get() != shown || model != s_.forest.model) return;  // for another forest
        labelPanel_->setLabelNext(*ranked, frames);
        Q_EMIT framesRanked();
      },
      true);
}

void TrainingController::train() {
  const bool live = std::exchange(liveRun_, false);
  tasks_->cancel(Lane::Ranking);  // a newer forest is coming
  if (!s_.project || !s_.recording) {
    labelPanel_->setStatus(tr("Open a project to train on its labels."));
    return;
  }
  if (tasks_->isBusy(Lane::Foreground)) {
    // One job at a time: a newer request replaces a running training (Live mode) or waits.
    pendingTrain_ = true;
    liveRun_ = live;
    if (labelPanel_->liveTraining()) tasks_->cancel(Lane::Foreground);
    return;
  }
  // Every labelled frame of the recording, labels copied now (the worker never sees s_.labels).
  std::map<int, cv::Mat> labelled;
  std::set<std::uint16_t> present;
  try {
    for (int i = 0; i < s_.recording->frameCount(); ++i) {
      // Frames never painted are skipped without reading (or caching) anything.
      if (!labelling_->hasPaintedLabels(i)) continue;
      const cv::Mat cached = labelling_->labelsOf(i);  // read from the project once, then from memory
      if (cv::countNonZero(cached) == 0) continue;
      const cv::Mat l = cached.clone();    // the worker's own copy
      const auto* v = reinterpret_cast<const std::uint16_t*>(l.data);
      for (size_t k = 0; k < l.total(); ++k)
        if (v[k] && present.size() < 2) present.insert(v[k]);
      labelled.emplace(i, l);
    }
  } catch (const Error& e) {
    labelPanel_->setStatus(tr("Cannot read the labels: %1").arg(widgets::coreErrorText(e)));
    return;
  }
  if (present.size() < 2) {
    labelPanel_->setStatus(tr("Paint at least two classes to train (%1 so far).").arg(present.size()));
    Q_EMIT trainingFinished(false);
    return;
  }
  const features::FeatureSpec spec = labelPanel_->featureSpec();
  const forest::ForestSettings settings = labelPanel_->forestSettings();
  const preprocess::PreprocessSettings pre = preprocess_->settings();
  const std::string folder = s_.recording->folder();
  // The reader, the frames' features and the cache carry over while recording, rig (a calibration
  // applied reopens the recording shown), features and preprocessing stay.
  if (!trainer_ || !trainer_->serves(folder, s_.recording->rig(), spec, pre))
    trainer_ = std::make_shared<forest::LiveTrainer>(folder, spec, pre);
  auto result = std::make_shared<forest::LiveTraining>();
  // The worker has the trainer to itself: the foreground lane runs one job at a time, and
  // trainer_ is replaced or used again only once this job has ended.
  auto trainer = trainer_;
  const labels::ClassTable classes = s_.project->classes;
  const int shown = s_.shownFrame, recordingIndex = s_.recordingIndex;
  forest::LiveTrainingMessages messages;
  // Say what takes the time: a new 640x480 frame's features take a second or more.
  messages.preparing = [](int frame, int k, int n) {
    return TrainingController::tr("Preparing the features of frame %1 (%2 of %3)...").arg(frame).arg(k).arg(n).toStdString();
  };
  messages.training = tr("Training the forest...").toStdString();
  labelPanel_->setTraining(true);
  tasks_->run(
      Lane::Foreground, tr("Training the forest"),
      [trainer, labelled = std::move(labelled), classes, settings, shown, result, live, messages](const JobControl& job) {
        *result = trainer->train(labelled, classes, settings, shown, live, kLiveTrainingPixels, job, messages);
      },
      [this, result, shown, recordingIndex, live](const widgets::TaskResult& r) {
        labelPanel_->setTraining(false);
        if (r.status == widgets::TaskResult::Status::Failed || r.status == widgets::TaskResult::Status::Cancelled) {
          if (pendingTrain_) return;  // cancelled for a newer request, which starts when the lane is free
          labelPanel_->setStatus(tr("Training failed: %1").arg(r.message));
          Q_EMIT trainingFinished(false);
          return;
        }
        // Another project, recording or class table since the job started: the model no longer belongs here.
        QString why;
        if (r.status == widgets::TaskResult::Status::Stale || !modelFitsClasses(*result->model, &why)) {
          labelPanel_->setStatus(tr("A training finished for data that has changed since; it was dropped. %1").arg(why));
          Q_EMIT trainingFinished(false);
          return;
        }
        s_.forest.model = result->model;
        Q_EMIT modelChanged();
        QString trained = tr("Trained on %1 pixels of %2 frame(s) in %3 ms; %4 classes.")
                              .arg(s_.forest.model->provenance.trainingPixels)
                              .arg(s_.forest.model->provenance.trainingFrames)
                              .arg(result->ms, 0, 'f', 0)
                              .arg(s_.forest.model->classCount());
        if (std::isfinite(s_.forest.model->provenance.oobAccuracy))
          trained += tr(" Out-of-bag accuracy %1 % (class average %2 %; optimistic: neighbouring pixels are alike).")
                         .arg(100 * s_.forest.model->provenance.oobAccuracy, 0, 'f', 1)
                         .arg(100 * s_.forest.model->provenance.oobClassAverage, 0, 'f', 1);
        if (result->labelledOnGrid > 0)
          trained += tr(" Live mode: %1 of the %2 labelled grid pixels (a coarser grid beyond %3; Train uses them all).")
                         .arg(s_.forest.model->provenance.trainingPixels)
                         .arg(result->labelledOnGrid)
                         .arg(kLiveTrainingPixels);
        labelPanel_->setStatus(trained);
        addToHistory(s_.forest.model, result->ms, live);
        showPrediction(result->prediction, recordingIndex, shown);
        rankTimer_->start();  // "label next" for the new forest, once training is quiet
        Q_EMIT trainingFinished(true);
      },
      true);
}

void TrainingController::showPrediction(const forest::PixelPrediction& p, int recording, int frame) {
  s_.forest.label = p.label;
  s_.forest.posterior = p.posterior;
  s_.forest.entropy = p.entropy;
  s_.forest.frame = frame;
  s_.forest.recording = recording;
  display_->refreshOverlay({}, true);
  if (display_->cloudShowsForest()) display_->refresh3D();  // a 3D render costs a frame or two on software GL: only when it changes
}

void TrainingController::predictShownFrame() {
  if (!s_.forest.model || !s_.recording || tasks_->isBusy(Lane::Foreground)) return;
  auto model = s_.forest.model;
  auto out = std::make_shared<forest::PixelPrediction>();
  const std::string folder = s_.recording->folder();
  const int frame = s_.shownFrame, recordingIndex = s_.recordingIndex;
  tasks_->run(
      Lane::Foreground, tr("Predicting"),
      [model, out, folder, frame](const JobControl& job) {
        const io::RecordingReader reader(folder);
        *out = forest::predictFrame(*model, features::prepareFrame(reader.readFrame(frame), reader.rig(), forest::predictionSpec(*model), model->preprocess, job));
      },
      [this, out, frame, recordingIndex, model](const widgets::TaskResult& r) {
        using Status = widgets::TaskResult::Status;
        if (r.status == Status::Failed || r.status == Status::Cancelled) {
          Q_EMIT message(tr("Prediction failed: %1").arg(r.message), 8000);
          return;
        }
        if (r.status == Status::Stale || model != s_.forest.model) {  // another model or project was chosen meanwhile
          if (s_.forest.model && labellingOpen_()) QTimer::singleShot(0, this, &TrainingController::predictShownFrame);
          return;
        }
        showPrediction(*out, recordingIndex, frame);
      },
      true);
}
}  // namespace tof::workbench
