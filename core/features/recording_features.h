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
  ClassTable classes;
  std::vector<std::string> sources;    ///< "recording-folder frames 0-9", one per recording used
};

/// Reads and prepares `frames` (all frames if empty) of `reader`. Throws InvalidArgumentError for
/// a frame number outside the recording; CancelledError if cancelled. All cores.
PreparedFrames prepareRecording(const RecordingReader& reader, const std::vector<int>& frames, const FeatureSpec& spec,
                                const PreprocessSettings& preprocess, const JobControl& job = {});

/// `input` is a recording folder (labels: its ground truth; every chosen frame must have one) or
/// a project folder (labels: the painted ones; frames without any painted label are skipped,
/// `frames` then selects within each recording). Throws InvalidArgumentError saying what is
/// missing.
LabelledFrames prepareLabelled(const std::string& input, const std::vector<int>& frames, const FeatureSpec& spec,
                               const PreprocessSettings& preprocess, const JobControl& job = {});

/// Appends `more` to `all`; the class tables must agree on every id they share.
void appendLabelled(LabelledFrames& all, LabelledFrames&& more);

/// The class table of an input as prepareLabelled reads it (a project's, or a recording's),
/// without reading any frame.
ClassTable classesOfInput(const std::string& input);

/// Throws InvalidArgumentError for a name in `names` that `classes` lacks (listing the names it
/// has), a name given twice, or fewer than two names.
void checkClassList(const ClassTable& classes, const std::vector<std::string>& names);

/// Keeps the classes named in `names`, in that order (the model's class order), and makes every
/// other label unlabelled. Throws InvalidArgumentError before anything changes for a name not in
/// the class table (listing the names it has), for fewer than two names, and, with
/// `requireExamples`, for a class without a labelled pixel of valid depth on the subsampling
/// grid of `subsampling`: there would be nothing to learn it from.
void restrictToClasses(LabelledFrames& data, const std::vector<std::string>& names, int subsampling, bool requireExamples);

/// "0-9,15" style description of frame numbers.
std::string describeFrames(const std::vector<int>& frames);

}  // namespace tof::features
