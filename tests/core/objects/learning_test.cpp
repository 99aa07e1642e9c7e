// What the Objects workspace's learning mode builds on: seed 001's motion attention
// (core/objects/motion_attention.h) on synthetic object-track frames (one object sliding across
// the table, rendered here with its instance truth) and the collected views kept in a project
// (core/objects/collected_views.h).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>

#include "core/error/errors.h"
#include "core/io/recording.h"
#include "core/objects/collected_views.h"
#include "core/objects/motion_attention.h"
#include "core/synth/generator.h"
#include "core/synth/instance_truth.h"
#include "core/synth/renderer.h"
#include "core/synth/synthetic_rig.h"
#include "tests/support/test_support.h"

namespace tof::objects {
namespace {

struct Sliding {
  Rig rig = synth::syntheticRig();
  synth::SynthSettings settings;
  std::unique_ptr<synth::Renderer> renderer;
  Sliding() {
    settings.kind = synth::SceneKind::ObjectTrack;
    settings.trackObjects = 1;
    settings.frames = 20;
    settings.seed = 6;
    renderer = std::make_unique<synth::Renderer>(rig);
  }
  io::Frame frame(int i) const { return synth::renderFrame(*renderer, settings, i); }
  cv::Mat truth(int i) const { return synth::renderInstances(synth::makeScene(settings, i), rig.tof) > 0; }
};

double iou(const cv::Mat& a, const cv::Mat& b) {
  const double uni = cv::countNonZero(a | b);
  return uni > 0 ? cv::countNonZero(a & b) / uni : 0.0;
}

TEST(MotionAttention, FindsTheObjectThatMoved) {
  const Sliding s;
  int checked = 0;
  for (int i : {4, 8, 12}) {
    const MotionRegion r = motionAttention(s.frame(i - 2), s.frame(i), s.rig);
    ASSERT_TRUE(r.found()) << "frame " << i << ": " << r.note;
    const cv::Mat truth = s.truth(i);
    // The refined region is the object where it is now, not where it was: measured 71-73 % of it
    // on the object and IoU 0.40-0.55 with the object's truth mask (the object's shaded side
    // fails the colour test, a strip of the table in front of it passes the depth test). The
    // bounds leave room for noise and fail when the region is the place it left (0 % on it).
    const double onObject = static_cast<double>(cv::countNonZero(r.mask & truth)) / r.pixels;
    EXPECT_GT(onObject, 0.6) << "frame " << i;
    EXPECT_GT(iou(r.mask, truth), 0.3) << "frame " << i;
    ++checked;
  }
  EXPECT_EQ(checked, 3);
}

TEST(MotionAttention, NothingMovedBetweenAFrameAndItself) {
  const Sliding s;
  const io::Frame f = s.frame(5);
  const MotionRegion r = motionAttention(f, f, s.rig);
  EXPECT_FALSE(r.found());
  EXPECT_EQ(r.note, "nothing moved");
}

TEST(MotionAttention, RefusesFramesOfDifferentSizesAndBadSettings) {
  const Sliding s;
  io::Frame a = s.frame(0), b = s.frame(1);
  b.depth = cv::Mat(10, 10, CV_32F, cv::Scalar(1.0f));
  EXPECT_THROW(motionAttention(a, b, s.rig), InvalidArgumentError);
  MotionSettings bad;
  bad.depthChange = 0;
  try {
    motionAttention(a, a, s.rig, bad);
    FAIL() << "a zero depth change was taken";
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("depthChange"), std::string::npos) << e.what();
  }
}

TEST(CollectedViews, AddedReadRemovedAndLoaded) {
  const test::TempDir tmp;
  // A project folder holding one recording (id "rec"): two views of frame 3's object.
  synth::SynthSettings st;
  st.kind = synth::SceneKind::ObjectTrack;
  st.trackObjects = 1;
  st.frames = 6;
  const std::string recording = tmp.str("rec");
  synth::writeSyntheticRecording(st, recording);
  const std::string project = tmp.str("project");
  const io::RecordingReader reader(recording);
  const Sliding s;
  EXPECT_TRUE(readCollectedViews(project).empty());
  const cv::Mat m3 = synth::renderInstances(synth::makeScene(st, 3), reader.rig().tof) > 0;
  const cv::Mat m4 = synth::renderInstances(synth::makeScene(st, 4), reader.rig().tof) > 0;
  addCollectedView(project, {"cup", "rec", 3, "marked", ""}, m3);
  auto views = addCollectedView(project, {"cup", "rec", 4, "followed", ""}, m4);
  ASSERT_EQ(views.size(), 2u);
  EXPECT_EQ(views[0].mask, "000001.png");
  EXPECT_EQ(views[1].mask, "000002.png");
  EXPECT_EQ(readCollectedViews(project).size(), 2u);
  EXPECT_EQ(cv::countNonZero(readCollectedMask(project, views[1]) != m4), 0) << "the mask comes back as written";
  std::string note;
  const auto objects = loadCollectedViews(
      project, views, [&](const std::string&, int f) { return reader.readFrame(f); }, [&](const std::string&) { return reader.rig(); }, {},
      &note);
  ASSERT_EQ(objects.size(), 2u) << note;
  EXPECT_EQ(objects[0].className, "cup");
  EXPECT_EQ(objects[0].object.pixelCount, cv::countNonZero(m3 & (reader.readFrame(3).depth > 0)));
  EXPECT_EQ(objects[1].frame, 4);
  // Removing the first: the list shrinks, its mask goes, the next view keeps its file.
  views = removeCollectedView(project, 0);
  ASSERT_EQ(views.size(), 1u);
  EXPECT_FALSE(std::filesystem::exists(project + "/objects/views/000001.png"));
  EXPECT_EQ(views[0].mask, "000002.png");
  // A new view never takes an old number.
  views = addCollectedView(project, {"bowl", "rec", 5, "motion", ""}, m4);
  EXPECT_EQ(views.back().mask, "000003.png");
  // A view whose frame cannot be read is left out and said.
  views.push_back({"cup", "gone", 1, "marked", "000002.png"});
  const auto some = loadCollectedViews(
      project, views,
      [&](const std::string& id, int f) {
        if (id == "gone") throw FileNotFoundError("gone/recording.json");
        return reader.readFrame(f);
      },
      [&](const std::string&) { return reader.rig(); }, {}, &note);
  EXPECT_EQ(some.size(), 2u);
  EXPECT_NE(note.find("1 view(s) left out"), std::string::npos) << note;
}

TEST(CollectedViews, BadInputIsRefusedNamingTheFile) {
  const test::TempDir tmp;
  const std::string project = tmp.str("p");
  EXPECT_THROW(addCollectedView(project, {"", "rec", 0, "marked", ""}, cv::Mat(4, 4, CV_8UC1, cv::Scalar(255))), InvalidArgumentError);
  EXPECT_THROW(addCollectedView(project, {"cup", "rec", 0, "marked", ""}, cv::Mat::zeros(4, 4, CV_8UC1)), InvalidArgumentError);
  EXPECT_FALSE(std::filesystem::exists(project + "/objects/views.json")) << "nothing written for a refused view";
  std::filesystem::create_directories(project + "/objects");
  std::ofstream(project + "/objects/views.json") << "{\"format\": \"tofworkbench.object-views\", \"version\": 1, \"views\": [{\"class\": ";
  try {
    readCollectedViews(project);
    FAIL() << "a cut-off views.json was read";
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find("views.json"), std::string::npos) << e.what();
  }
  std::ofstream(project + "/objects/views.json") << "{\"format\": \"tofworkbench.object-views\", \"version\": 9, \"views\": []}";
  EXPECT_THROW(readCollectedViews(project), UnsupportedFormatError);
}

}  // namespace
}  // namespace tof::objects
