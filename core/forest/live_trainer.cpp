#include "core/forest/live_trainer.h"

#include <algorithm>
#include <chrono>
#include <opencv2/core.hpp>
#include <utility>

#include "core/error/errors.h"
#include "core/features/recording_features.h"
#include "core/forest/training_budget.h"
#include "core/io/recording.h"

namespace tof::forest {

LiveTrainer::LiveTrainer(std::string recording, const features::FeatureSpec& spec, const preprocess::PreprocessSettings& preprocess,
                         ReaderFactory openReader)
    : recording_(std::move(recording)),
      spec_(spec),
      preprocess_(preprocess),
      openReader_(std::move(openReader)),
      cache_(std::make_unique<features::FeatureCache>(spec)) {}

LiveTrainer::~LiveTrainer() = default;

bool LiveTrainer::serves(const std::string& recording, const Rig& rig, const features::FeatureSpec& spec,
                         const preprocess::PreprocessSettings& preprocess) const {
  // Before the first training nothing was read: any rig the recording has then is served.
  return recording == recording_ && (!reader_ || reader_->rig() == rig) && cache_->serves(spec) && preprocess == preprocess_;
}

const io::RecordingReader& LiveTrainer::reader() {
  if (!reader_) reader_ = openReader_ ? openReader_(recording_) : std::make_unique<io::RecordingReader>(recording_);
  return *reader_;
}

LiveTraining LiveTrainer::train(const std::map<int, cv::Mat>& labelled, const labels::ClassTable& classes, const ForestSettings& settings,
                                int shownFrame, bool live, long budget, const JobControl& job, const LiveTrainingMessages& messages) {
  const auto t0 = std::chrono::steady_clock::now();
  LiveTraining out;
  const io::RecordingReader& reader = this->reader();
  auto seen = [this](int frame) { return std::find(frameOrder_.begin(), frameOrder_.end(), frame) != frameOrder_.end(); };
  std::vector<int> fresh;
  for (const auto& [frame, l] : labelled)
    if (!seen(frame) && cv::countNonZero(l) > 0) fresh.push_back(frame);
  // One frame at a time, in frame order: each is reported before its preparation (a 640x480
  // frame's features take a second or more), and a cancel keeps the frames already done.
  const JobControl quiet{{}, job.cancel};  // prepareRecording's own "preparing frames" would replace the message
  const int n = static_cast<int>(fresh.size());
  for (int k = 0; k < n; ++k) {
    const int frame = fresh[static_cast<size_t>(k)];
    job.report(k, n, messages.preparing ? messages.preparing(frame, k + 1, n)
                                        : "preparing the features of frame " + std::to_string(frame) + " (" + std::to_string(k + 1) +
                                              " of " + std::to_string(n) + ")");
    features::PreparedFrames p = features::prepareRecording(reader, {frame}, spec_, preprocess_, quiet);
    frames_.push_back(std::move(p.features.front()));
    frameOrder_.push_back(frame);
    ++out.preparedFrames;
  }
  const JobControl forestJob{job.progress ? ProgressSink([&job, &messages](long d, long t, const std::string& what) {
                               job.report(d, t, messages.training.empty() ? what : messages.training);
                             })
                                          : ProgressSink(),
                             job.cancel};
  // Every frame seen so far, in its order: the cache's keys are positions in this list.
  std::vector<cv::Mat> aligned;
  aligned.reserve(frameOrder_.size());
  for (int frame : frameOrder_) {
    const auto it = labelled.find(frame);
    aligned.push_back(it != labelled.end() ? it->second : cv::Mat::zeros(reader.rig().tof.height(), reader.rig().tof.width(), CV_16UC1));
  }
  if (live) {
    // Live mode retrains after every stroke: on large frames on a coarser grid beyond its budget
    // (training_budget.h), so that a stroke costs about what it does at 176x144.
    ThinnedLabels thin = thinLabelsToBudget(aligned, spec_.subsampling, budget);
    aligned = std::move(thin.labels);
    if (thin.after < thin.before) out.labelledOnGrid = thin.before;
  }
  out.model = std::make_shared<PixelModel>(trainPixelModel(frames_, aligned, classes, spec_, preprocess_, settings, forestJob, cache_.get()));
  const auto at = std::find(frameOrder_.begin(), frameOrder_.end(), shownFrame);
  try {  // a frame that cannot be prepared (no depth, no colour) must not cost the model
    // The shown frame's features where they are (not copied: at 640x480 they are tens of MB).
    features::FrameFeatures unlabelled;
    if (at == frameOrder_.end()) unlabelled = features::prepareFrame(reader.readFrame(shownFrame), reader.rig(), spec_, preprocess_, job);
    const features::FrameFeatures& shown = at != frameOrder_.end() ? frames_[static_cast<size_t>(at - frameOrder_.begin())] : unlabelled;
    out.prediction = predictFrame(*out.model, shown);
  } catch (const InvalidArgumentError&) {
    out.prediction = {};
  }
  out.ms = 1000 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace tof::forest
