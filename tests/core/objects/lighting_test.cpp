// The second seed's claim on the synthetic tabletop-objects scenes (issue 20, item 6): learned
// under lighting 1, depth descriptors recognise the same objects as well under lighting 3 while
// a colour descriptor falls apart; segmentObjects against the scenes' instance masks; and the
// tabletop-objects recordings as labelled views.
#include <gtest/gtest.h>

#include <map>
#include <opencv2/core.hpp>
#include <set>

#include "core/serial/atomic_file.h"
#include "core/objects/instance_views.h"
#include "core/objects/labelled_views.h"
#include "core/objects/detection_match.h"
#include "core/objects/train_test.h"
#include "core/error/errors.h"
#include "core/synth/generator.h"
#include "core/synth/instance_truth.h"
#include "core/synth/synthetic_rig.h"
#include "tests/support/test_support.h"

namespace tof::objects {
namespace {

using K = DescriptorKind;

synth::SynthSettings tabletop(std::uint64_t seed, int lighting) {
  synth::SynthSettings s;
  s.kind = synth::SceneKind::TabletopObjects;
  s.seed = seed;
  s.lighting = lighting;
  return s;
}

/// Every object of frames [0, frames) as a labelled view (its instance mask), at each lighting
/// level asked for: depth rendered once a frame, colour camera 0 once a level.
std::map<int, std::vector<LabelledObject>> views(std::uint64_t seed, int frames, const std::vector<int>& levels) {
  const Rig rig = synth::syntheticRig();
  const synth::Renderer renderer(rig, synth::SynthSettings{}.tof);
  std::map<int, std::vector<LabelledObject>> out;
  for (int i = 0; i < frames; ++i) {
    const synth::Scene scene = synth::makeScene(tabletop(seed, 1), i);
    const std::uint64_t noiseSeed = seed * 1000 + static_cast<std::uint64_t>(i);
    const synth::ToFImages tof = renderer.renderToF(scene, noiseSeed);
    const cv::Mat instances = synth::renderInstances(scene, rig.tof);
    for (int level : levels) {
      io::Frame f;
      f.depth = tof.depth;
      f.amplitude = tof.amplitude;
      f.colour.push_back(renderer.renderColour(synth::makeScene(tabletop(seed, level), i), 0, noiseSeed));
      for (const auto& t : synth::truthInstances(scene)) {
        const cv::Mat mask = instances == t.id;
        if (cv::countNonZero(mask) < 50) continue;
        LabelledObject v;
        v.object = objectFromTruthMask(f, rig, mask, SegmentationSettings{});
        if (v.object.pixelCount == 0) continue;
        v.className = t.className;
        v.instance = t.className + "_" + std::to_string(t.instance + 1);
        v.view = "frame " + std::to_string(i) + " object " + std::to_string(t.id);
        out[level].push_back(std::move(v));
      }
    }
  }
  return out;
}

TEST(ObjectsUnderLighting, DepthDescriptorsHoldWhileColourDrops) {
  // Learned on 30 frames (90 views, every instance about twice) at lighting 1; tested on 15
  // other frames (other camera poses, places and yaws) at lighting 1 and 3.
  const auto train = views(21, 30, {1});
  const auto test = views(22, 15, {1, 3});
  const std::vector<K> kinds = {K::HistogramOfDepth, K::ShapeDistribution, K::ScalableColour};
  const ObjectDatabase trainDb = describeObjects(train.at(1), kinds, DescriptorSettings{}, nullptr, 1);
  CrossvalSettings s;
  s.sets = parseDescriptorSets("3D=hod,sd;SCD=scd");
  s.classifiers = {ObjectClassifierKind::Knn};
  std::map<int, CrossvalResult> r;
  for (int level : {1, 3}) {
    const ObjectDatabase testDb = describeObjects(test.at(level), kinds, trainDb.settings, &trainDb.codebook, 1);
    ASSERT_GE(testDb.entries.size(), 40u);
    r[level] = trainTestEvaluate(trainDb, testDb, s);
  }
  const double depth1 = r[1].cell(0, 0).accuracy, depth3 = r[3].cell(0, 0).accuracy;
  const double colour1 = r[1].cell(1, 0).accuracy, colour3 = r[3].cell(1, 0).accuracy;
  std::printf("k-NN, learned at light 1 (%zu views): 3D %.3f / %.3f, SCD %.3f / %.3f at light 1 / 3 (%d test views)\n",
              trainDb.entries.size(), depth1, depth3, colour1, colour3, r[1].cell(0, 0).total);
  // 11 classes: chance is 0.09. The depth images are the same at every level, so the depth
  // descriptors' accuracy is not just close but equal.
  EXPECT_GE(depth1, 0.7);
  EXPECT_EQ(r[1].cell(0, 0).correct, r[3].cell(0, 0).correct);
  // Colour recognises the seen instances in daylight and loses them under the tungsten lamp.
  EXPECT_GE(colour1, 0.8);
  EXPECT_LE(colour3, 0.4);
  EXPECT_GE(colour1 - colour3, 0.4);
}

TEST(ObjectsUnderLighting, SegmentationFindsTheInstances) {
  // Plane grid (the default) on 12 frames, 36 objects, against the instance masks at mask IoU 0.5
  // (docs/experiments/objects.md: 0.99 / 0.98 over 220 frames).
  const Rig rig = synth::syntheticRig();
  const synth::Renderer renderer(rig, synth::SynthSettings{}.tof);
  SegmentationSettings settings;
  settings.colourCrops = false;
  MatchCount m;
  for (int i = 0; i < 12; ++i) {
    const synth::Scene scene = synth::makeScene(tabletop(31, 1), i);
    io::Frame f;
    const synth::ToFImages tof = renderer.renderToF(scene, 77 + static_cast<std::uint64_t>(i));
    f.depth = tof.depth;
    f.amplitude = tof.amplitude;
    m += matchMasks(segmentObjects(f, rig, settings).labels, synth::renderInstances(scene, rig.tof), 0.5, 50);
  }
  std::printf("plane grid on 12 tabletop-objects frames: %d true, %d detected, %d matched\n", m.truths, m.detections, m.matched);
  EXPECT_GE(m.truths, 33);
  EXPECT_GE(m.precision(), 0.9);
  EXPECT_GE(m.recall(), 0.9);
}

TEST(ObjectsUnderLighting, TabletopRecordingsAreLabelledViews) {
  test::TempDir dir;
  synth::SynthSettings s = tabletop(5, 3);
  s.frames = 3;
  synth::writeSyntheticRecording(s, dir.str("rec"));
  std::string note;
  const auto truthViews = loadLabelledViews(dir.str("rec"), {}, {}, &note);
  ASSERT_GE(truthViews.size(), 8u) << note;  // 9 objects, one may be hardly in view
  std::set<std::string> classes;
  for (const auto& v : truthViews) {
    classes.insert(v.className);
    EXPECT_EQ(v.instance.rfind(v.className + "_", 0), 0u) << v.instance;
    EXPECT_GE(v.frame, 0);
    EXPECT_GT(v.object.pixelCount, 0);
  }
  EXPECT_GE(classes.size(), 8u);
  // The segmented objects lying on the masks: the same objects (plane grid finds them all here).
  LabelledViewsOptions o;
  o.objects = ViewObjects::Segment;
  const auto segmented = loadLabelledViews(dir.str("rec"), o, {}, &note);
  EXPECT_GE(segmented.size() + 1, truthViews.size()) << note;
  // A broken instance index is named.
  serial::writeFileAtomic(dir.str("rec") + "/instances.json", "{\"format\": \"tofworkbench.synthetic-instances\", \"version\": 1}");
  try {
    loadLabelledViews(dir.str("rec"), {}, {}, nullptr);
    ADD_FAILURE() << "a broken instances.json was read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("instances.json"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tof::objects
