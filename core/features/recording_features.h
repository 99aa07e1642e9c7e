#pragma once
// Frames of a recording prepared for the per-pixel forest, in parallel, with their ground truth.
#include <vector>

#include "core/features/frame_features.h"
#include "core/io/recording.h"
#include "core/labels/class_table.h"

#include <string>

namespace tof::features {

struct PreparedFrames {
  std::vector<int> index;              ///< frame numbers in the recording
  std::vector<FrameFeatures> features;
  std::vector<cv::Mat> groundTruth;    ///< CV_16UC1 per frame (empty Mat where the frame has none)
};

/// Labelled frames from one input for training or evaluation.
struct LabelledFrames {
  std::vector<FrameFeatures> features;
  std::vector<cv::Mat> labels;         ///< CV_16UC1 class ids, 0 unlabelled
  labels::ClassTable classes;
  std::vector<std::string> sources;    ///< "recording-folder frames 0-9", one per recording used
};

/// Reads and prepares `frames` (all frames if empty) of `reader`. Throws InvalidArgumentError for
/// a frame number outside the recording; CancelledError if cancelled. All cores.
PreparedFrames prepareRecording(const io::RecordingReader& reader, const std::vector<int>& frames, const FeatureSpec& spec,
                                const preprocess::PreprocessSettings& preprocess, const JobControl& job = {});

/// `input` is a recording folder (labels: its ground truth; every chosen frame must have one) or
/// a project folder (labels: the painted ones; frames without any painted label are skipped,
/// `frames` then selects within each recording). Throws InvalidArgumentError saying what is
/// missing.
LabelledFrames prepareLabelled(const std::string& input, const std::vector<int>& frames, const FeatureSpec& spec,
                               const preprocess::PreprocessSettings& preprocess, const JobControl& job = {});

/// True if `input` is a project folder (it has project.json); otherwise inputs are recordings.
bool isProjectInput(const std::string& input);
/// How many frames prepareLabelled reads from `input`, without reading any: a recording's chosen
/// frames, a project's painted frames (label files: one erased to nothing counts here, though
/// prepareLabelled skips it).
int countLabelledFrames(const std::string& input, const std::vector<int>& frames = {});

/// Moves every n-th frame (the n-th, 2n-th, ...: index % n == n - 1) of `data` out into the returned
/// frames (same classes and sources): `tofcli train --holdout-every` and sweeps hold out this way.
/// Throws InvalidArgumentError for n < 1 or when no frame would be left to train on.
LabelledFrames holdOutEveryNth(LabelledFrames& data, int n);

/// The frames of a project's recordings that have ground truth and no painted labels (no label
/// file: as Tools > Evaluate Models chooses them), by recording folder; `frames` selects within
/// each recording as prepareLabelled does. A recording folder (not a project) has none: all its
/// ground-truth frames are training data. Reads manifests and label folders only.
struct HeldOutFrames {
  std::vector<std::string> recordings;   ///< recording folders
  std::vector<std::vector<int>> frames;  ///< per recording
  int count() const;
};
HeldOutFrames unpaintedGroundTruthFrames(const std::string& input, const std::vector<int>& frames = {});

/// Prepares `held` (frames whose ground truth is empty are skipped) as evaluation data with the
/// classes of `classes`. CancelledError if cancelled.
LabelledFrames prepareHeldOut(const HeldOutFrames& held, const labels::ClassTable& classes, const FeatureSpec& spec,
                              const preprocess::PreprocessSettings& preprocess, const JobControl& job = {});

/// Appends `more` to `all`; the class tables must agree on every id they share.
void appendLabelled(LabelledFrames& all, LabelledFrames&& more);

/// The class table of an input as prepareLabelled reads it (a project's, or a recording's),
/// without reading any frame.
labels::ClassTable classesOfInput(const std::string& input);

/// Throws InvalidArgumentError for a name in `names` that `classes` lacks (listing the names it
/// has), a name given twice, or fewer than two names.
void checkClassList(const labels::ClassTable& classes, const std::vector<std::string>& names);

/// Keeps the classes named in `names`, in that order (the model's class order), and makes every
/// other label unlabelled. Throws InvalidArgumentError before anything changes for a name not in
/// the class table (listing the names it has), for fewer than two names, and, with
/// `requireExamples`, for a class without a labelled pixel of valid depth on the subsampling
/// grid of `subsampling`: there would be nothing to learn it from.
void restrictToClasses(LabelledFrames& data, const std::vector<std::string>& names, int subsampling, bool requireExamples);

/// "0-9,15" style description of frame numbers.
std::string describeFrames(const std::vector<int>& frames);

}  // namespace tof::features
