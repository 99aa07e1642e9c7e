#pragma once
// Which descriptors seed 001's k-NN kept and which it dropped as unreliable (issue 23 item 4):
// over a recording's objects (every frame segmented, every object classified) or over any list
// of predictions, per descriptor kind of the model: how often it was kept (ObjectPrediction::used)
// and dropped (::dropped), its mean reliability R_f (::reliability), and per frame how many of
// the frame's objects dropped it.
#include <string>
#include <vector>

#include "core/io/recording.h"
#include "core/objects/object_classifier.h"
#include "core/objects/segmentation.h"

namespace tof::objects {

struct FeatureReliability {
  std::vector<DescriptorKind> kinds;    ///< the model's, in its order
  std::vector<int> kept, dropped;       ///< per kind: predictions that kept / dropped it
  std::vector<double> meanReliability;  ///< per kind: mean R_f over the predictions
  int predictions = 0;
  struct Frame {
    int index = 0;
    int objects = 0;
    std::vector<int> dropped;  ///< per kind: the frame's objects that dropped it
  };
  std::vector<Frame> frames;  ///< recording: one per frame, in order
  std::string note;           ///< e.g. frames without objects

  explicit FeatureReliability(std::vector<DescriptorKind> modelKinds = {});
  /// Counts one k-NN prediction (its used / dropped / reliability are by the model's kinds).
  void add(const ObjectPrediction& p);
};

/// Every frame of `reader` segmented with `settings`, every object classified by `knn` (a k-NN:
/// InvalidArgumentError naming the classifier otherwise, since a forest drops nothing).
/// Segmentation's refusals name the recording and frame. Progress per frame; cancellable.
FeatureReliability featureReliability(const ObjectClassifier& knn, const io::RecordingReader& reader, const SegmentationSettings& settings,
                                      const JobControl& job = {});

}  // namespace tof::objects
