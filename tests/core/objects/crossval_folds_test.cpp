// Cross-validation folds of the object classifiers that keep the test side unseen: folds by frame
// range (contiguous frame blocks, an optional gap) and the dense SIFT codebook trained per fold on
// the training views only (core/objects/object_crossval.h). Synthetic views made here (no data
// file), except ObjectsCrossvalReal, which reads UW RGB-D Scenes table_1 in
// ../shared/data/washington_rgbd_samples/rgbd-scenes/table/{table_1, table_1.mat} (skipped when absent).
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <set>

#include "core/error/errors.h"
#include "core/objects/codebook.h"
#include "core/objects/labelled_views.h"
#include "core/objects/object_crossval.h"
#include "tests/core/objects/descriptor_fixtures.h"
#include "tests/support/test_support.h"

namespace tof::objects {
namespace {

using K = DescriptorKind;

/// Entries of two classes from two sequences: "s" frames 0..99, "t" frames 0..49 (two views a
/// frame in "t"), classes alternating by frame.
ObjectDatabase framedDatabase() {
  ObjectDatabase db;
  db.classes = {"a", "b"};
  db.kinds = {K::HuMoments};
  auto add = [&](const std::string& seq, int frame) {
    ObjectEntry e;
    e.classIndex = frame % 2;
    e.instance = db.classes[static_cast<size_t>(e.classIndex)] + "_1";
    e.view = seq + " frame " + std::to_string(frame);
    e.sequence = seq;
    e.frame = frame;
    e.parts = {std::vector<float>(7, static_cast<float>(e.classIndex))};
    e.available = {1};
    db.entries.push_back(e);
  };
  for (int f = 0; f < 100; ++f) add("s", f);
  for (int f = 0; f < 50; ++f) add("t", f), add("t", f);
  return db;
}

TEST(ObjectsCrossvalFrameRange, FoldsAreContiguousFrameBlocks) {
  EXPECT_EQ(parseFoldGrouping("frame-range"), FoldGrouping::FrameRange);
  EXPECT_EQ(foldGroupingName(FoldGrouping::FrameRange), "frame-range");
  const ObjectDatabase db = framedDatabase();
  const FoldPlan plan = assignFolds(db, 10, FoldGrouping::FrameRange, 1);
  EXPECT_EQ(plan.folds, 10);
  EXPECT_EQ(plan.groups, 20);  // 10 blocks in each of the two sequences
  EXPECT_EQ(plan.foldOf, assignFolds(db, 10, FoldGrouping::FrameRange, 99).foldOf) << "frame blocks do not depend on the seed";
  // Per sequence and fold: the frames form one unbroken run, and the folds follow the frames.
  std::map<std::pair<std::string, int>, std::set<int>> framesOf;
  std::map<std::string, int> lastFold;
  for (size_t i = 0; i < db.entries.size(); ++i) {
    const auto& e = db.entries[i];
    framesOf[{e.sequence, plan.foldOf[i]}].insert(e.frame);
    EXPECT_GE(plan.foldOf[i], lastFold[e.sequence]) << e.view;
    lastFold[e.sequence] = plan.foldOf[i];
  }
  ASSERT_EQ(framesOf.size(), 20u);
  for (const auto& [key, frames] : framesOf) {
    EXPECT_EQ(*frames.rbegin() - *frames.begin() + 1, static_cast<int>(frames.size())) << key.first << " fold " << key.second;
    EXPECT_EQ(frames.size(), key.first == "s" ? 10u : 5u);
  }
  // Both views of a frame of "t" sit in one fold.
  for (size_t i = 100; i + 1 < db.entries.size(); i += 2) EXPECT_EQ(plan.foldOf[i], plan.foldOf[i + 1]);
}

TEST(ObjectsCrossvalFrameRange, GapLeavesTheBlocksNeighboursOutOfTraining) {
  const ObjectDatabase db = framedDatabase();
  CrossvalSettings s;
  s.grouping = FoldGrouping::FrameRange;
  s.sets = parseDescriptorSets("HU=hu");
  const FoldPlan plan = assignFolds(db, 10, s.grouping, 1);
  // Fold 3: frames 30..39 of "s", 15..19 of "t".
  EXPECT_EQ(trainingRows(db, plan, 3, s).size(), db.entries.size() - 10 - 10);
  s.frameGap = 2;
  const auto rows = trainingRows(db, plan, 3, s);
  EXPECT_EQ(rows.size(), db.entries.size() - (10 + 4) - (10 + 8));
  for (int r : rows) {
    const auto& e = db.entries[static_cast<size_t>(r)];
    const bool outside = e.sequence == "s" ? e.frame < 28 || e.frame > 41 : e.frame < 13 || e.frame > 21;
    EXPECT_TRUE(outside) << e.view;
  }
  // The first fold has no left neighbour: only the right side goes.
  EXPECT_EQ(trainingRows(db, plan, 0, s).size(), db.entries.size() - (10 + 2) - (10 + 4));
  // A gap means nothing for the other groupings.
  CrossvalSettings byInstance = s;
  byInstance.grouping = FoldGrouping::Instance;
  const FoldPlan other = assignFolds(db, 2, FoldGrouping::Instance, 1);
  int outside = 0;
  for (int f : other.foldOf) outside += f != 0;
  EXPECT_EQ(static_cast<int>(trainingRows(db, other, 0, byInstance).size()), outside);

  const CrossvalResult r = crossValidate(db, s);
  EXPECT_EQ(r.cells.front().total, static_cast<int>(db.entries.size()));
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes.back().find("within 2 frame"), std::string::npos);
}

TEST(ObjectsCrossvalFrameRange, ViewsWithoutFramesAreRefusedByName) {
  ObjectDatabase db = framedDatabase();
  db.entries[7].frame = -1;
  try {
    assignFolds(db, 10, FoldGrouping::FrameRange, 1);
    FAIL() << "a view without a frame was put in a frame block";
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("s frame 7"), std::string::npos) << e.what();
  }
  CrossvalSettings s;
  s.grouping = FoldGrouping::FrameRange;
  s.sets = parseDescriptorSets("HU=hu");
  s.frameGap = -1;
  EXPECT_THROW(crossValidate(framedDatabase(), s), InvalidArgumentError);
}

/// Twelve textured squares (640 x 480, 20 cm at 1 m, colour on the depth grid), frames 0..11 of
/// one sequence, classes "noise" (random grey) and "stripes" (bars of a varying period)
/// alternating by frame; each view textured differently.
std::vector<LabelledObject> texturedViews() {
  const test::Pinhole cam;
  const cv::Mat depth = test::renderSquare(cam, 0.2, 1.0);
  const cv::Mat mask = test::validMask(depth);
  std::vector<LabelledObject> views;
  std::mt19937 rng(5);
  for (int frame = 0; frame < 12; ++frame) {
    cv::Mat colour(depth.size(), CV_8UC3);
    const bool noise = frame % 2 == 0;
    if (noise) {
      cv::Mat grey(depth.size(), CV_8U);
      cv::randu(grey, 0, 256);
      cv::cvtColor(grey, colour, cv::COLOR_GRAY2BGR);
    } else {
      const int period = 6 + frame;
      for (int y = 0; y < colour.rows; ++y)
        for (int x = 0; x < colour.cols; ++x) colour.at<cv::Vec3b>(y, x) = (x / period) % 2 ? cv::Vec3b(230, 230, 230) : cv::Vec3b(20, 20, 20);
    }
    LabelledObject v;
    v.object = test::objectFromDepth(depth, mask, cam, colour);
    v.className = noise ? "noise" : "stripes";
    v.instance = v.className + "_1";
    v.view = "frame " + std::to_string(frame);
    v.sequence = "textures";
    v.frame = frame;
    views.push_back(std::move(v));
  }
  return views;
}

// The leakage this guards against: a codebook trained on every view (test views included) before
// the folds. Each fold's codebook must be exactly the one trained on that fold's training views,
// and each view's words exactly what describe() gives with that codebook (what a model trained on
// those views would compute at prediction).
TEST(ObjectsCrossvalDenseSift, CodebookPerFoldIsTrainedOnTheTrainingViewsOnly) {
  const auto views = texturedViews();
  DescriptorSettings ds;
  ds.codebookWords = 8;
  CrossvalSettings s;
  s.folds = 3;
  s.grouping = FoldGrouping::FrameRange;
  s.seed = 4;
  s.sets = parseDescriptorSets("2D=hs,dsift;DSIFT=dsift");
  const ObjectDatabase base = describeObjects(views, {K::HueSaturation}, ds, nullptr, s.seed);
  const FoldPlan plan = assignFolds(base, s.folds, s.grouping, s.seed);
  const auto perFold = denseSiftFoldDatabases(views, base, plan, ds, s);
  ASSERT_EQ(perFold.size(), 3u);
  std::vector<cv::Mat> all;
  for (const auto& v : views) all.push_back(denseSiftDescriptors(v.object, ds));
  for (const auto& m : all) ASSERT_GT(m.rows, 20);
  const Codebook everyView = trainCodebook(all, 8, s.seed, {});
  for (int f = 0; f < 3; ++f) {
    SCOPED_TRACE("fold " + std::to_string(f));
    std::vector<cv::Mat> training;
    for (int r : trainingRows(base, plan, f, s)) training.push_back(all[static_cast<size_t>(r)]);
    EXPECT_EQ(training.size(), 8u);
    const Codebook expected = trainCodebook(training, 8, s.seed, {});
    const Codebook& got = perFold[static_cast<size_t>(f)].codebook;
    ASSERT_EQ(got.size(), 8);
    EXPECT_EQ(cv::norm(got.words, expected.words, cv::NORM_INF), 0.0);
    EXPECT_GT(cv::norm(got.words, everyView.words, cv::NORM_INF), 0.0) << "the fold's codebook is the one of every view";
    EXPECT_EQ(got.trainedOn, expected.trainedOn);
    const int sift = perFold[static_cast<size_t>(f)].kindIndex(K::DenseSift);
    ASSERT_GE(sift, 0);
    DescriptorSettings words = ds;
    words.codebookWords = got.size();
    for (size_t i = 0; i < views.size(); ++i)
      EXPECT_EQ(perFold[static_cast<size_t>(f)].entries[i].parts[static_cast<size_t>(sift)], describe(views[i].object, K::DenseSift, words, &got))
          << views[i].view;
  }
  const CrossvalResult r = crossValidateViews(views, ds, s);
  ASSERT_EQ(r.cells.size(), 4u);
  for (const auto& c : r.cells) EXPECT_EQ(c.total, 12);
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes.front().find("codebook per fold"), std::string::npos) << r.notes.front();
  EXPECT_NE(formatCrossvalTable(r).find("codebook per fold"), std::string::npos);
  // Same seed, same table.
  const CrossvalResult again = crossValidateViews(views, ds, s);
  for (size_t c = 0; c < r.cells.size(); ++c) EXPECT_EQ(r.cells[c].correct, again.cells[c].correct);
}

// UW RGB-D Scenes table_1: every frame segmented, the detections whose box matches a labelled box
// (IoU >= 0.5) are the views, folds are ten contiguous frame blocks. Measured with the default
// segmentation: 684 views of 740 boxes; 3D (HOD + SD) k-NN 95.9 %, forest 96.9 %.
TEST(ObjectsCrossvalReal, Table1DetectedObjectsFoldsByFrameRange) {
  std::string folder, mat;
  TOF_REQUIRE_SHARED_DATA("washington_rgbd_samples/rgbd-scenes/table/table_1", folder);
  TOF_REQUIRE_SHARED_DATA("washington_rgbd_samples/rgbd-scenes/table/table_1.mat", mat);
  EXPECT_TRUE(std::filesystem::equivalent(sceneBoxesFile(folder), mat));
  LabelledViewsOptions o;
  EXPECT_THROW(loadLabelledViews(folder, o), InvalidArgumentError) << "table_1 has boxes, not masks: truth objects are refused";
  o.objects = ViewObjects::Segment;
  o.segmentation.colourCrops = false;
  std::string note;
  const auto views = loadLabelledViews(folder, o, {}, &note);
  std::printf("table_1: %zu views; %s\n", views.size(), note.c_str());
  EXPECT_NE(note.find("740 labelled boxes"), std::string::npos) << note;
  EXPECT_GE(views.size(), 650u);
  EXPECT_LE(views.size(), 740u);
  std::set<std::string> classes;
  int lastFrame = 0;
  for (const auto& v : views) {
    classes.insert(v.className);
    EXPECT_GE(v.frame, lastFrame);
    lastFrame = v.frame;
    EXPECT_GT(v.object.pixelCount, 0);
  }
  EXPECT_EQ(classes.size(), 6u);
  EXPECT_EQ(lastFrame, 124);
  CrossvalSettings s;
  s.grouping = FoldGrouping::FrameRange;
  s.sets = parseDescriptorSets("3D=hod,sd");
  const CrossvalResult r = crossValidateViews(views, DescriptorSettings{}, s);
  EXPECT_EQ(r.plan.folds, 10);
  for (const auto& c : r.cells) {
    std::printf("table_1 3D %s: %d of %d (%.1f %%)\n", objectClassifierName(c.classifier).c_str(), c.correct, c.total, 100 * c.accuracy);
    EXPECT_EQ(c.total, static_cast<int>(views.size()));
    EXPECT_GE(c.accuracy, 0.85);
  }
}

}  // namespace
}  // namespace tof::objects

namespace tof::objects {
namespace {

// A measurement, not a check (run with --gtest_also_run_disabled_tests): the DSIFT rows of table_1
// by frame range with one codebook trained on every view before the folds (the leakage this file
// guards against) beside a codebook per fold. Data: the table_1 files above.
TEST(ObjectsCrossvalReal, DISABLED_Table1CodebookOnceVersusPerFold) {
  std::string folder;
  TOF_REQUIRE_SHARED_DATA("washington_rgbd_samples/rgbd-scenes/table/table_1", folder);
  LabelledViewsOptions o;
  o.objects = ViewObjects::Segment;
  const auto views = loadLabelledViews(folder, o);
  CrossvalSettings s;
  s.grouping = FoldGrouping::FrameRange;
  s.sets = parseDescriptorSets("DSIFT=dsift;2D=hs,dsift;ALL001=hod,sd,hs,dsift");
  const CrossvalResult perFold = crossValidateViews(views, DescriptorSettings{}, s);
  const ObjectDatabase once = describeObjects(views, kindsOfSets(s.sets), DescriptorSettings{}, nullptr, s.seed);
  const CrossvalResult leaky = crossValidate(once, s);
  for (size_t c = 0; c < perFold.cells.size(); ++c)
    std::printf("%-7s %-6s codebook once %6.2f %%, per fold %6.2f %%\n", perFold.cells[c].set.c_str(),
                objectClassifierName(perFold.cells[c].classifier).c_str(), 100 * leaky.cells[c].accuracy, 100 * perFold.cells[c].accuracy);
}

}  // namespace
}  // namespace tof::objects
