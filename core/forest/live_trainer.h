#pragma once
// Retraining after every edit (the workbench's Train and Live mode): the features of every frame
// labelled so far are prepared once and kept, in the order the frames were first labelled (the
// feature cache's keys refer to that order), with the feature cache, so that a stroke costs the
// new pixels' node functions and the forest, not the frames' geometry again.
//
// Training data is built the one way tofcli's is: frames through features::prepareRecording (what
// features::prepareLabelled reads inputs with), labels aligned to those frames, then
// forest::trainPixelModel. The cache only saves work: a model equals the one trained without it.
//
// The recording is opened once (at the first training) and read through that reader across
// retrainings; a trainer serves one recording with one rig: after the recording's calibration
// is replaced (applyRigToRecording) serves() says no, and the caller makes a new trainer, which
// opens the recording again and prepares every frame with the new rig.
//
// Thread-safety: none inside. One train() at a time, and no other call while it runs; a caller
// that trains on a worker thread (the workbench's one-job-at-a-time foreground lane) hands the
// trainer over to that job and touches it again only after the job has ended.
#include <functional>
#include <map>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "core/features/feature_cache.h"
#include "core/features/frame_features.h"
#include "core/forest/pixel_forest.h"
#include "core/labels/class_table.h"
#include "core/task/progress.h"

namespace tof::io {
class RecordingReader;
}  // namespace tof::io
namespace tof {
struct Rig;
}  // namespace tof

namespace tof::forest {

/// What one retraining gives.
struct LiveTraining {
  std::shared_ptr<PixelModel> model;
  PixelPrediction prediction;  ///< of the shown frame; empty where that frame cannot be prepared (no depth, no colour)
  double ms = 0;               ///< preparing, training and predicting
  long labelledOnGrid = 0;     ///< live: the grid's labelled pixels before the budget thinned them (0: nothing was thinned)
  int preparedFrames = 0;      ///< labelled frames whose features this call prepared (frames seen before: none)
};

/// What a retraining reports through its JobControl's progress (the caller's words, e.g.
/// translated); empty members report in core's own words.
struct LiveTrainingMessages {
  std::function<std::string(int frame, int k, int n)> preparing;  ///< before the k-th (1-based) of n new frames
  std::string training;                                           ///< while the forest grows
};

class LiveTrainer {
 public:
  /// How the trainer opens its recording (tests count the openings); empty: a RecordingReader.
  using ReaderFactory = std::function<std::unique_ptr<io::RecordingReader>(const std::string& folder)>;

  /// Training data of the recording in folder `recording`, for `spec` and `preprocess`. Reads
  /// nothing yet: the recording is opened (through `openReader`) by the first train().
  LiveTrainer(std::string recording, const features::FeatureSpec& spec, const preprocess::PreprocessSettings& preprocess,
              ReaderFactory openReader = {});
  ~LiveTrainer();
  LiveTrainer(const LiveTrainer&) = delete;
  LiveTrainer& operator=(const LiveTrainer&) = delete;

  /// True if this trainer's reader, frames and cache can be reused for these (same recording
  /// with the same rig as its reader read, a spec the cache serves, same preprocessing);
  /// otherwise make a new trainer. `rig` is the recording's as the caller's reader has it now.
  bool serves(const std::string& recording, const Rig& rig, const features::FeatureSpec& spec,
              const preprocess::PreprocessSettings& preprocess) const;

  /// Trains on `labelled` (frame index -> CV_16UC1 label image of the ToF grid, 0 unlabelled; an
  /// image without any label counts as not labelled): prepares the frames not seen before, aligns
  /// the labels to every frame seen so far (frames no longer labelled train on nothing, keeping the
  /// cache's keys), with `live` thins them to `budget` pixels of the subsampling grid
  /// (thinLabelsToBudget), trains with the cache, and predicts frame `shownFrame` (its features
  /// are kept if it is labelled, prepared for the prediction only otherwise).
  /// Throws what trainPixelModel and preparation throw (InvalidArgumentError for unusable labels,
  /// CancelledError through `job`); the trainer stays usable after any of them: frames prepared
  /// before the failure are kept, and the cache forgets what it did not finish.
  LiveTraining train(const std::map<int, cv::Mat>& labelled, const labels::ClassTable& classes, const ForestSettings& settings,
                     int shownFrame, bool live, long budget, const JobControl& job = {}, const LiveTrainingMessages& messages = {});

  const std::string& recording() const { return recording_; }
  const features::FeatureSpec& spec() const { return spec_; }
  const preprocess::PreprocessSettings& preprocess() const { return preprocess_; }
  /// The frames prepared so far, in the order they were first labelled.
  const std::vector<int>& frameOrder() const { return frameOrder_; }
  /// Frames prepared for training over this trainer's life (each frame once).
  int framesPrepared() const { return static_cast<int>(frames_.size()); }
  size_t cachedPixels() const { return cache_->cachedPixels(); }

 private:
  const io::RecordingReader& reader();  ///< opened at the first call, then kept

  std::string recording_;
  features::FeatureSpec spec_;
  preprocess::PreprocessSettings preprocess_;
  ReaderFactory openReader_;
  std::unique_ptr<const io::RecordingReader> reader_;  ///< null until the first train()
  std::vector<int> frameOrder_;
  std::vector<features::FrameFeatures> frames_;  ///< frames_[k] is frame frameOrder_[k]
  std::unique_ptr<features::FeatureCache> cache_;
};

}  // namespace tof::forest
