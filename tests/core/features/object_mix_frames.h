#pragma once
// Frames of the synthetic rig's object-mix scene (seed 3, ten frames, with ground truth), rendered
// once per test process: the features tests and the pixel forest tests train and predict on them.
#include <opencv2/core.hpp>
#include <vector>

#include "core/camera/rig.h"
#include "core/features/frame_features.h"
#include "core/forest/forest.h"
#include "core/io/frame.h"

namespace tof::test {

struct ObjectMix {
  Rig rig;
  std::vector<io::Frame> frames;
};

/// The rig and its ten frames.
const ObjectMix& objectMix();
/// Frames [begin, end) prepared for `spec` with the default preprocessing.
std::vector<features::FrameFeatures> prepareObjectMix(const features::FeatureSpec& spec, int begin, int end);
/// The ground-truth label images of frames [begin, end).
std::vector<cv::Mat> objectMixTruth(int begin, int end);
/// A small forest that learns these frames in seconds.
forest::ForestSettings quickForest();

}  // namespace tof::test
