// tabletop-objects scenes (issue 20, item 6): eleven categories with per-object instance truth,
// and three lighting levels that change the colour images and nothing else.
#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <opencv2/core.hpp>
#include <set>

#include "core/error/errors.h"
#include "core/io/recording.h"
#include "core/synth/generator.h"
#include "core/synth/instance_truth.h"
#include "core/synth/synthetic_rig.h"
#include "tests/support/test_support.h"

namespace tof::synth {
namespace {

SynthSettings tabletop(int lighting) {
  SynthSettings s;
  s.kind = SceneKind::TabletopObjects;
  s.seed = 3;
  s.lighting = lighting;
  return s;
}

/// Byte-for-byte equality of two images (NaN depths included, which cv::norm cannot compare).
bool sameBytes(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type() || !a.isContinuous() || !b.isContinuous()) return false;
  return std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

TEST(TabletopObjects, LightingChangesTheColourImagesOnly) {
  const Renderer r(syntheticRig(), tabletop(1).tof);
  const int frame = 5;
  const io::Frame day = renderFrame(r, tabletop(1), frame);
  const cv::Mat dayInstances = renderInstances(makeScene(tabletop(1), frame), r.rig().tof);
  std::map<int, io::Frame> other;
  for (int level : {2, 3}) {
    const io::Frame& f = other[level] = renderFrame(r, tabletop(level), frame);
    EXPECT_TRUE(sameBytes(day.depth, f.depth)) << "depth changed with lighting " << level;
    EXPECT_TRUE(sameBytes(day.amplitude, f.amplitude)) << "amplitude changed with lighting " << level;
    EXPECT_TRUE(sameBytes(day.confidence, f.confidence));
    EXPECT_TRUE(sameBytes(day.groundTruth, f.groundTruth));
    EXPECT_TRUE(sameBytes(dayInstances, renderInstances(makeScene(tabletop(level), frame), r.rig().tof)));
    ASSERT_EQ(f.colour.size(), day.colour.size());
    for (size_t c = 0; c < f.colour.size(); ++c) {
      // Mean absolute difference per channel value: a change anyone would see.
      const double meanDiff = cv::norm(day.colour[c], f.colour[c], cv::NORM_L1) / (day.colour[c].total() * 3.0);
      EXPECT_GT(meanDiff, 15.0) << "colour camera " << c << " barely changed with lighting " << level;
    }
  }
  // Dim light is darker than daylight; the night's tungsten lamp is warmer (more red than blue).
  EXPECT_LT(cv::mean(other[2].colour[0])[1], 0.5 * cv::mean(day.colour[0])[1]);
  const cv::Scalar n = cv::mean(other[3].colour[0]), d = cv::mean(day.colour[0]);
  EXPECT_GT(n[2] / n[0], 1.3 * d[2] / d[0]) << "BGR means night " << n << ", day " << d;
}

TEST(TabletopObjects, LightingOneIsTheRigsUsualLight) {
  // Level 1 is what every other scene kind has always rendered with.
  const Lighting day = lightingLevel(1), usual;
  EXPECT_EQ(day.ambient, usual.ambient);
  EXPECT_EQ(day.key, usual.key);
  EXPECT_EQ(day.keyDirection, usual.keyDirection);
  EXPECT_EQ(day.colourNoise, usual.colourNoise);
  SynthSettings mix;
  const Renderer r(syntheticRig(), mix.tof);
  SynthSettings mixDay = mix;
  mixDay.lighting = 1;
  EXPECT_TRUE(sameBytes(renderFrame(r, mix, 2).colour[0], renderFrame(r, mixDay, 2).colour[0]));
}

TEST(TabletopObjects, ElevenCategoriesWithDistinctInstanceMasks) {
  const SynthSettings s = tabletop(1);
  const Renderer r(syntheticRig(), s.tof);
  std::set<std::string> seen;
  std::set<std::pair<std::string, int>> instances;
  const int frames = 15;  // 45 slots: every category x instance at least once
  for (int i = 0; i < frames; ++i) {
    const Scene scene = makeScene(s, i);
    const std::vector<TruthInstance> truth = truthInstances(scene);
    ASSERT_EQ(truth.size(), static_cast<size_t>(kTabletopObjectsPerFrame)) << "frame " << i;
    const cv::Mat ids = renderInstances(scene, r.rig().tof);
    const cv::Mat labels = r.renderToF(scene, 1).labels;  // the ground truth renderFrame writes (0 only off the room)
    std::set<std::string> inFrame;
    for (size_t k = 0; k < truth.size(); ++k) {
      const TruthInstance& t = truth[k];
      EXPECT_EQ(t.id, k + 1);
      Category expected;
      int expectedInstance = 0;
      tabletopObjectsSlot(kTabletopObjectsPerFrame * i + static_cast<int>(k), expected, expectedInstance);
      EXPECT_EQ(t.className, categoryName(expected));
      EXPECT_EQ(t.instance, expectedInstance);
      EXPECT_TRUE(inFrame.insert(t.className).second) << "two " << t.className << "s in frame " << i;
      const cv::Mat mask = ids == t.id;
      const int pixels = cv::countNonZero(mask);
      EXPECT_GT(pixels, 30) << t.className << " hardly visible in frame " << i;
      // The instance mask is the class's pixels: at least 95% of it carries the object's class.
      EXPECT_GE(cv::countNonZero(mask & (labels == t.classId)), 0.95 * pixels) << t.className << " frame " << i;
      seen.insert(t.className);
      instances.insert({t.className, t.instance});
    }
    // Every object pixel of the ground truth belongs to some instance, and the room to none.
    EXPECT_EQ(cv::countNonZero((ids == 0) & (labels != kBackgroundClass) & (labels != 0)), 0) << "frame " << i;
  }
  EXPECT_EQ(seen.size(), static_cast<size_t>(kTabletopCategoryCount));
  EXPECT_EQ(instances.size(), static_cast<size_t>(kTabletopCategoryCount * kInstancesPerCategory));
  EXPECT_EQ(synthRecordingInfo(s).classes.size(), static_cast<size_t>(kTabletopCategoryCount + 1));
}

TEST(TabletopObjects, RecordingCarriesItsInstanceTruth) {
  test::TempDir dir;
  SynthSettings s = tabletop(2);
  s.frames = 2;
  writeSyntheticRecording(s, dir.str("rec"));
  ASSERT_TRUE(hasInstanceTruth(dir.str("rec")));
  const io::RecordingReader reader(dir.str("rec"));
  EXPECT_NE(reader.info().description.find("scene kind tabletop-objects"), std::string::npos);
  EXPECT_NE(reader.info().description.find("lighting 2"), std::string::npos);
  const auto index = readInstanceIndex(dir.str("rec"));
  ASSERT_EQ(index.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    const Scene scene = makeScene(s, i);
    const auto expected = truthInstances(scene);
    ASSERT_EQ(index[static_cast<size_t>(i)].size(), expected.size());
    for (size_t k = 0; k < expected.size(); ++k) {
      EXPECT_EQ(index[static_cast<size_t>(i)][k].id, expected[k].id);
      EXPECT_EQ(index[static_cast<size_t>(i)][k].className, expected[k].className);
      EXPECT_EQ(index[static_cast<size_t>(i)][k].instance, expected[k].instance);
    }
    const cv::Mat mask = readInstanceMask(dir.str("rec"), i, reader.rig().tof.width(), reader.rig().tof.height());
    EXPECT_TRUE(sameBytes(mask, renderInstances(scene, reader.rig().tof)));
  }
  // Other kinds write none.
  SynthSettings mix;
  mix.frames = 1;
  writeSyntheticRecording(mix, dir.str("mix"));
  EXPECT_FALSE(hasInstanceTruth(dir.str("mix")));
}

TEST(TabletopObjects, BadLightingLevelsAreRefusedByName) {
  for (int level : {0, 4, -1}) {
    SynthSettings s = tabletop(1);
    s.lighting = level;
    try {
      s.validate();
      ADD_FAILURE() << "lighting " << level << " accepted";
    } catch (const InvalidArgumentError& e) {
      EXPECT_NE(std::string(e.what()).find("lighting level " + std::to_string(level)), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("1 (daylight)"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(parseLightingLevel("dim"), 2);
  EXPECT_EQ(parseLightingLevel("3"), 3);
  EXPECT_THROW(parseLightingLevel("bright"), InvalidArgumentError);
  EXPECT_THROW(parseLightingLevel("2.5"), InvalidArgumentError);
  test::TempDir dir;
  SynthSettings s = tabletop(5);
  s.frames = 1;
  EXPECT_THROW(writeSyntheticRecording(s, dir.str("x")), InvalidArgumentError);
  EXPECT_FALSE(std::filesystem::exists(dir.str("x")));
}

}  // namespace
}  // namespace tof::synth
