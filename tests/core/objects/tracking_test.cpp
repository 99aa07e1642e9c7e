// Object tracking (core/objects/tracking.h, issue 23 item 3) on synthetic object-track scenes,
// frames rendered in memory with their truth (each object's visible-surface centroid from exact
// pixel-centre rays): the track follows its object within 2 cm on 95 % of the frames it is well in
// view; an object leaving the view ends its track lost; touching objects; an empty table.
// TrackingReal runs on ../shared/data/washington_rgbd_samples/rgbd-scenes/table/table_1 (skipped
// when absent). CamShift itself is checked against OpenCV's cv::CamShift.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>
#include <random>

#include "core/error/errors.h"
#include "core/importers/import_plan.h"
#include "core/objects/camshift.h"
#include "core/objects/tracking.h"
#include "core/synth/generator.h"
#include "core/synth/instance_truth.h"
#include "core/synth/synthetic_rig.h"
#include "tests/support/test_support.h"

namespace tof::objects {
namespace {

struct TrackScene {
  Rig rig;
  std::vector<io::Frame> frames;
  std::vector<std::vector<synth::TruthInstance>> truth;
};

TrackScene render(int width, int frames, int objects, bool leaving, bool merging, std::uint64_t seed = 1) {
  synth::SynthSettings s;
  s.kind = synth::SceneKind::ObjectTrack;
  s.frames = frames, s.seed = seed, s.trackObjects = objects, s.trackLeaving = leaving, s.trackMerging = merging;
  s.tofWidth = width, s.tofHeight = width == 640 ? 480 : 144;
  s.validate();
  TrackScene t;
  t.rig = synth::synthRecordingInfo(s).rig;
  const synth::Renderer renderer(t.rig, s.tof);
  for (int i = 0; i < frames; ++i) {
    t.frames.push_back(synth::renderFrame(renderer, s, i));
    const synth::Scene scene = synth::makeScene(s, i);
    cv::Mat hits;
    const cv::Mat mask = synth::renderInstances(scene, t.rig.tof, &hits);
    t.truth.push_back(synth::truthInstancesWithPoses(scene, mask, hits));
  }
  return t;
}

TrackingRun track(const TrackScene& t, const TrackerSettings& ts = {}) {
  return trackRecording([&](int i) { return t.frames[static_cast<size_t>(i)]; }, static_cast<int>(t.frames.size()), t.rig, nullptr,
                        SegmentationSettings{}, ts);
}

/// Per truth object: the frames it is well in view (at least `minPixels` ToF pixels see it) and
/// those where the track that started on it has a measured centroid within 2 cm of its truth.
struct Coverage {
  int visible = 0, within = 0;
  double worst = 0;
};
std::map<int, Coverage> coverage(const TrackScene& t, const TrackingRun& run, int minPixels) {
  std::map<int, int> trackOf;  // truth id -> the track started on it (nearest at frame 0)
  for (const TrackedObject& r : run.frames[0].tracks) {
    int best = -1;
    double bestD = 1e9;
    for (const auto& o : t.truth[0])
      if (o.pixels > 0 && (o.centroid.cast<float>() - r.centroid).norm() < bestD) bestD = (o.centroid.cast<float>() - r.centroid).norm(), best = o.id;
    if (best > 0) trackOf[best] = r.id;
  }
  std::map<int, Coverage> out;
  for (size_t f = 0; f < run.frames.size(); ++f)
    for (const auto& o : t.truth[f]) {
      if (o.pixels < minPixels) continue;
      Coverage& c = out[o.id];
      ++c.visible;
      for (const TrackedObject& r : run.frames[f].tracks)
        if (trackOf.count(o.id) && r.id == trackOf[o.id] && r.measured) {
          const double e = (r.centroid.cast<double>() - o.centroid).norm();
          c.worst = std::max(c.worst, e);
          c.within += e <= 0.02;
        }
    }
  return out;
}

TEST(CamShift, SameWindowAndBoxAsOpenCv) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    cv::Mat prob = cv::Mat::zeros(144, 176, CV_32FC1);
    std::uniform_real_distribution<float> u(0, 1);
    const cv::Point2f c(20 + 136 * u(rng), 20 + 104 * u(rng));
    cv::ellipse(prob, cv::RotatedRect(c, cv::Size2f(10 + 30 * u(rng), 8 + 20 * u(rng)), 180 * u(rng)), cv::Scalar(0.8f), cv::FILLED);
    for (int i = 0; i < 200; ++i) prob.at<float>(static_cast<int>(143 * u(rng)), static_cast<int>(175 * u(rng))) = u(rng);
    const cv::Rect start(static_cast<int>(c.x) - 12 + static_cast<int>(8 * u(rng)), static_cast<int>(c.y) - 10, 20, 18);
    cv::Rect ours = start, theirs = start;
    const cv::RotatedRect a = camShiftWindow(prob, ours, 10, 1.0);
    const cv::RotatedRect b = cv::CamShift(prob, theirs, cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 10, 1));
    EXPECT_EQ(ours, theirs) << "trial " << trial;
    EXPECT_NEAR(a.center.x, b.center.x, 1e-4);
    EXPECT_NEAR(a.center.y, b.center.y, 1e-4);
    EXPECT_NEAR(a.size.width, b.size.width, 1e-3);
    EXPECT_NEAR(a.size.height, b.size.height, 1e-3);
    EXPECT_NEAR(a.angle, b.angle, 1e-3);
  }
}

TEST(Tracking, FollowsMovingObjectsAt176x144AndEndsTheOneLeavingLost) {
  const TrackScene t = render(176, 60, 3, true, false);
  const TrackingRun run = track(t);
  ASSERT_EQ(run.frames.size(), 60u);
  ASSERT_EQ(run.frames[0].tracks.size(), 3u) << (run.frames[0].events.empty() ? "" : run.frames[0].events[0]);
  for (const auto& [id, c] : coverage(t, run, 60)) {
    ASSERT_GT(c.visible, 0);
    EXPECT_GE(c.within, 0.95 * c.visible) << "truth object " << id << ": " << c.within << " of " << c.visible
                                           << " frames within 2 cm (worst " << c.worst << " m)";
  }
  // The leaving object (the third) is out of view by the end: its track's last row is lost and it ended.
  ASSERT_EQ(t.truth.back()[2].pixels, 0);
  int lastSeen = -1;
  for (size_t f = 0; f < t.truth.size(); ++f)
    if (t.truth[f][2].pixels > 0) lastSeen = static_cast<int>(f);
  EXPECT_GE(run.summary.ended, 1);
  bool endedLost = false;
  for (size_t f = 1; f < run.frames.size(); ++f) {
    const auto& now = run.frames[f].tracks;
    for (const TrackedObject& r : run.frames[f - 1].tracks)
      if (std::none_of(now.begin(), now.end(), [&](const TrackedObject& x) { return x.id == r.id; })) {
        EXPECT_EQ(r.state, TrackState::Lost) << "track " << r.id << " ended without being lost first";
        EXPECT_GT(static_cast<int>(f), lastSeen) << "track " << r.id << " ended while its object was in view";
        endedLost = true;
      }
  }
  EXPECT_TRUE(endedLost);
  for (const auto& f : run.frames)
    for (const auto& r : f.tracks)
      if (r.measured) {
        EXPECT_TRUE(r.centroid.allFinite() && r.axes.allFinite());
      }
}

TEST(Tracking, FollowsMovingObjectsAt640x480) {
  const TrackScene t = render(640, 24, 2, false, false, 3);
  const TrackingRun run = track(t);
  ASSERT_EQ(run.frames[0].tracks.size(), 2u);
  for (const auto& [id, c] : coverage(t, run, 200))
    EXPECT_GE(c.within, 0.95 * c.visible) << "truth object " << id << ": " << c.within << " of " << c.visible << " (worst " << c.worst << " m)";
  // Axes: orthonormal, right-handed, signs kept from frame to frame (no flips).
  for (size_t f = 1; f < run.frames.size(); ++f)
    for (const TrackedObject& r : run.frames[f].tracks) {
      if (!r.measured) continue;
      EXPECT_NEAR((r.axes.transpose() * r.axes - Eigen::Matrix3f::Identity()).norm(), 0, 1e-4);
      EXPECT_NEAR(r.axes.determinant(), 1, 1e-4);
      for (const TrackedObject& p : run.frames[f - 1].tracks)
        if (p.id == r.id && p.measured) {
          EXPECT_GE(r.axes.col(0).dot(p.axes.col(0)), 0.0f);
        }
    }
}

TEST(Tracking, TouchingObjectsKeepTheirTracks) {
  const TrackScene t = render(176, 40, 2, false, true);
  const TrackingRun run = track(t);
  ASSERT_EQ(run.frames[0].tracks.size(), 2u);
  for (const auto& [id, c] : coverage(t, run, 60))
    EXPECT_GE(c.within, 0.9 * c.visible) << "truth object " << id << ": " << c.within << " of " << c.visible << " (worst " << c.worst << " m)";
  // The pair touches at mid-recording (segmentation sees one object there): the tracks say they
  // merged, and parted again, and each frame in between flags both.
  int mergedAt = -1, partedAt = -1;
  for (const auto& f : run.frames)
    for (const auto& e : f.events) {
      if (e.find("merged") != std::string::npos && mergedAt < 0) mergedAt = f.frame;
      if (e.find("parted") != std::string::npos && mergedAt >= 0 && partedAt < 0) partedAt = f.frame;
    }
  ASSERT_GE(mergedAt, 0) << "no merge reported";
  EXPECT_GT(partedAt, mergedAt) << "no parting reported after the merge";
  for (int f = mergedAt; f < partedAt; ++f)
    for (const auto& r : run.frames[static_cast<size_t>(f)].tracks) EXPECT_TRUE(r.merged) << "frame " << f << " track " << r.id;
}

TEST(Tracking, EmptyTableGivesNoTrackAndSaysSo) {
  const TrackScene t = render(176, 12, 0, false, false);
  const TrackingRun run = track(t);
  EXPECT_EQ(run.summary.tracks, 0);
  for (const auto& f : run.frames) EXPECT_TRUE(f.tracks.empty());
  ASSERT_FALSE(run.frames[0].events.empty());
  EXPECT_NE(run.frames[0].events[0].find("no object on the table"), std::string::npos) << run.frames[0].events[0];
  EXPECT_NE(run.note.find("no object on the table"), std::string::npos) << run.note;
  EXPECT_GE(run.summary.detections, 2) << "it keeps looking (every idleRedetectEvery frames)";
  const std::string csv = tracksToCsv(run);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1) << "header only";
}

TEST(Tracking, CsvHasAColumnPerFieldAndEmptyPoseWhenLost) {
  const TrackScene t = render(176, 20, 1, true, false);
  const TrackingRun run = track(t);
  const std::string csv = tracksToCsv(run);
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("frame,time,id,class,confidence,box_x,box_y,box_w,box_h,centroid_x,centroid_y,centroid_z,axis0_x", 0), 0u);
  size_t rows = 0, expected = 0;
  for (const auto& f : run.frames) expected += f.tracks.size();
  while (std::getline(in, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 23) << line;
    if (line.find(",lost,") != std::string::npos) {
      EXPECT_NE(line.find(",,,,,,,,,,,,,,,,lost"), std::string::npos) << line;
    }
  }
  EXPECT_EQ(rows, expected);
  EXPECT_NE(tracksToJson(run).find("\"tofworkbench.object-tracks\""), std::string::npos);
}

TEST(Tracking, BadSettingsAndFramesAreNamed) {
  TrackerSettings s;
  s.lostMass = 2;
  try {
    ObjectTracker tracker(s, SegmentationSettings{});
    FAIL() << "a lost mass of 2 was accepted";
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("lostMass"), std::string::npos) << e.what();
  }
  const TrackScene t = render(176, 2, 1, false, false);
  ObjectTracker tracker(TrackerSettings{}, SegmentationSettings{});
  tracker.start(t.frames[0], t.rig);
  io::Frame wrong = t.frames[1];
  cv::resize(t.frames[1].depth, wrong.depth, cv::Size(88, 72), 0, 0, cv::INTER_NEAREST);
  EXPECT_THROW(tracker.update(wrong, t.rig), InvalidArgumentError);
  EXPECT_NO_THROW(tracker.update(t.frames[1], t.rig));  // and it keeps working
}

TEST(TrackingReal, UwTableSceneRunsAndReportsWhatHappened) {
  std::string folder;
  TOF_REQUIRE_SHARED_DATA("washington_rgbd_samples/rgbd-scenes/table/table_1", folder);
  importers::ImportOptions o;
  o.format = "washington";
  o.maxFrames = 30;
  const importers::ImportPlan plan = importers::planImport(folder, o);
  const TrackingRun run = trackRecording([&](int i) { return importers::loadImportedFrame(plan, i); }, static_cast<int>(plan.frames.size()),
                                         plan.info.rig, nullptr, SegmentationSettings{}, TrackerSettings{});
  ASSERT_EQ(run.frames.size(), plan.frames.size());
  EXPECT_GT(run.summary.tracks, 0) << "segmentation finds the table's objects in frame 0";
  // The camera moves past static objects: tracks are lost and found again, and every loss is told.
  int lostEvents = 0;
  for (const auto& f : run.frames)
    for (const auto& e : f.events) lostEvents += e.find(" lost: ") != std::string::npos;
  EXPECT_EQ(lostEvents, run.summary.lost);
  for (const auto& f : run.frames)
    for (const auto& r : f.tracks)
      if (r.measured) {
        EXPECT_TRUE(r.centroid.allFinite() && r.centroid.z() > 0.3f && r.centroid.z() < 5.0f);
      }
}

}  // namespace
}  // namespace tof::objects
