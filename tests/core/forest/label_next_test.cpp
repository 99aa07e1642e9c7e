// "Label next" on a synthetic object-mix recording (core/synth, ground truth): a forest trained
// on two frames is unsure where it is wrong, the ranking is ordered, and it can be cancelled.
#include <gtest/gtest.h>

#include <algorithm>

#include "core/error/errors.h"
#include "core/features/recording_features.h"
#include "core/forest/label_next.h"
#include "core/forest/pixel_forest.h"
#include "core/io/recording.h"
#include "core/synth/generator.h"
#include "tests/support/test_support.h"

namespace tof::forest {
namespace {

TEST(LabelNext, UncertainFramesAreTheOnesTheForestGetsWrong) {
  test::TempDir dir;
  synth::SynthSettings s;
  s.kind = synth::SceneKind::ObjectMix;
  s.frames = 8;
  s.seed = 4;
  synth::writeSyntheticRecording(s, dir.str("rec"));
  const io::RecordingReader reader(dir.str("rec"));
  const features::FeatureSpec spec = features::presetSpec("texture-depth-0.1");
  const features::PreparedFrames train = features::prepareRecording(reader, {0, 1}, spec, preprocess::PreprocessSettings{});
  ForestSettings fs;
  fs.trees = 4;
  fs.maxDepth = 10;
  fs.candidateFeatures = 150;
  const PixelModel model = trainPixelModel(train.features, train.groundTruth, reader.info().classes, spec, preprocess::PreprocessSettings{}, fs);

  const std::vector<FrameUncertainty> ranked = rankFramesForLabelling(model, reader);
  ASSERT_EQ(ranked.size(), 8u);
  for (size_t k = 1; k < ranked.size(); ++k) EXPECT_GE(ranked[k - 1].meanEntropyBits, ranked[k].meanEntropyBits);
  // Where the forest is unsure it is also wrong: the frames ranked in the more uncertain half
  // have more misclassified pixels (against the ground truth) than those in the surer half.
  auto errorRate = [&](int frame) {
    const io::Frame f = reader.readFrame(frame);
    const PixelPrediction p = predictFrame(model, features::prepareFrame(f, reader.rig(), spec, preprocess::PreprocessSettings{}));
    long wrong = 0, n = 0;
    for (int y = 0; y < f.groundTruth.rows; ++y)
      for (int x = 0; x < f.groundTruth.cols; ++x) {
        const auto t = f.groundTruth.at<std::uint16_t>(y, x), l = p.label.at<std::uint16_t>(y, x);
        if (!t || !l) continue;
        wrong += t != l;
        ++n;
      }
    return static_cast<double>(wrong) / static_cast<double>(std::max(1L, n));
  };
  double unsureHalf = 0, sureHalf = 0;
  for (size_t k = 0; k < ranked.size(); ++k) {
    const double e = errorRate(ranked[k].frame);
    std::printf("  frame %d: %.3f bits, %.1f %% wrong\n", ranked[k].frame, ranked[k].meanEntropyBits, 100 * e);
    (k < ranked.size() / 2 ? unsureHalf : sureHalf) += e / (ranked.size() / 2);
  }
  EXPECT_GT(unsureHalf, sureHalf);
  for (const auto& u : ranked) {
    EXPECT_GE(u.worstRegionBits, u.meanEntropyBits);
    EXPECT_EQ(u.worstRegion & cv::Rect(0, 0, 176, 144), u.worstRegion);
    EXPECT_GT(u.classified, 1000);
  }
  std::printf("label next: most unsure frame %d (%.3f bits), surest %d (%.3f bits)\n", ranked.front().frame,
              ranked.front().meanEntropyBits, ranked.back().frame, ranked.back().meanEntropyBits);

  // At most three frames, spread over the recording: 0, 4 (rounded from 3.5), 7.
  const auto three = rankFramesForLabelling(model, reader, {}, 3);
  std::vector<int> f;
  for (const auto& u : three) f.push_back(u.frame);
  std::sort(f.begin(), f.end());
  EXPECT_EQ(f, (std::vector<int>{0, 4, 7}));

  CancelToken cancel;
  cancel.cancel();
  EXPECT_THROW(rankFramesForLabelling(model, reader, {}, 200, 16, JobControl{nullptr, &cancel}), CancelledError);
}

}  // namespace
}  // namespace tof::forest
