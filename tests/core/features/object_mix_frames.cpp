#include "tests/core/features/object_mix_frames.h"

#include "core/preprocess/preprocess.h"
#include "core/synth/generator.h"
#include "core/synth/renderer.h"
#include "core/synth/synthetic_rig.h"

namespace tof::test {

const ObjectMix& objectMix() {
  static const ObjectMix d = [] {
    ObjectMix out;
    out.rig = synth::syntheticRig();
    synth::Renderer renderer(out.rig);
    synth::SynthSettings s;
    s.kind = synth::SceneKind::ObjectMix;
    s.seed = 3;
    for (int i = 0; i < 10; ++i) out.frames.push_back(synth::renderFrame(renderer, s, i));
    return out;
  }();
  return d;
}

std::vector<features::FrameFeatures> prepareObjectMix(const features::FeatureSpec& spec, int begin, int end) {
  std::vector<features::FrameFeatures> out;
  for (int i = begin; i < end; ++i)
    out.push_back(features::prepareFrame(objectMix().frames[static_cast<size_t>(i)], objectMix().rig, spec, preprocess::PreprocessSettings{}));
  return out;
}

std::vector<cv::Mat> objectMixTruth(int begin, int end) {
  std::vector<cv::Mat> out;
  for (int i = begin; i < end; ++i) out.push_back(objectMix().frames[static_cast<size_t>(i)].groundTruth);
  return out;
}

forest::ForestSettings quickForest() {
  forest::ForestSettings f;
  f.trees = 5;
  f.maxDepth = 12;
  f.sampleFraction = 0.5;
  f.candidateFeatures = 200;
  return f;
}

}  // namespace tof::test
