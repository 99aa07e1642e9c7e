// The real-frame experiment on two objects of the UW RGB-D Object dataset's full frames
// (../shared/data/washington_rgbd_samples/rgbd-uncropped-dataset/{apple,ball}): the machinery and
// that the forest learns real objects from real Kinect frames. The committed table comes from the
// full run (`tofcli experiment real`, docs/experiments/real.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/error/errors.h"
#include "core/experiments/real_experiment.h"
#include "tests/support/test_support.h"

namespace fs = std::filesystem;

namespace tof::experiments {
namespace {

TEST(RealExperiment, TwoRealObjectsAreLearntFromSomeViewsAndFoundInOthers) {
  const std::string shared = test::sharedDataDir();
  const fs::path uw = fs::path(shared) / "washington_rgbd_samples" / "rgbd-uncropped-dataset";
  if (shared.empty() || !fs::is_directory(uw / "apple") || !fs::is_directory(uw / "ball"))
    GTEST_SKIP() << "needs ../shared/data/washington_rgbd_samples/rgbd-uncropped-dataset/{apple,ball} (absent here)";
  test::TempDir dir;  // two of the four objects, by link: a short run
  for (const char* object : {"apple", "ball"}) fs::create_directory_symlink(uw / object, dir.path() / object);
  RealExperimentSettings s;
  s.folder = dir.str();
  s.presets = {"texture-depth-0.1"};
  s.poolSize = 200;
  s.forest.candidateFeatures = 100;
  s.subsampling = 4;
  const RealExperimentReport r = runRealExperiment(s);
  EXPECT_EQ(r.width, 640);
  EXPECT_EQ(r.height, 480);
  EXPECT_EQ(r.classes, (std::vector<std::string>{"background", "apple", "ball"}));
  EXPECT_EQ(r.trainViews.size(), 3u);  // apple 1 of 2, ball 2 of 3
  EXPECT_EQ(r.testViews, (std::vector<std::string>{"apple_1_1_2_depth.png", "ball_1_1_3_depth.png"}));
  ASSERT_EQ(r.rows.size(), 1u);
  const RealExperimentRow& row = r.rows[0];
  std::printf("real frames, apple + ball: global %.3f, class average %.3f, w/o bg %.3f / %.3f, IoU %.2f %.2f %.2f\n",
              row.withBackground.global, row.withBackground.average, row.withoutBackground.global, row.withoutBackground.average,
              row.iou.at(0), row.iou.at(1), row.iou.at(2));
  // Measured on this pair: 0.999 global, 0.955 class average with background, 1.00 without;
  // IoU 1.00 / 0.92 / 0.90 (background, apple, ball). Guessing among three classes gives 1/3;
  // the limits leave room for other seeds and pools, not for a forest that cannot tell them apart.
  EXPECT_GT(row.withBackground.global, 0.95);
  EXPECT_GT(row.withBackground.average, 0.8);
  EXPECT_GT(row.withoutBackground.average, 0.8);
  ASSERT_EQ(row.iou.size(), 3u);
  for (double iou : row.iou) EXPECT_TRUE(std::isfinite(iou) && iou > 0.6 && iou <= 1.0) << iou;
  const std::string md = r.markdown(s, "tofcli experiment real");
  EXPECT_NE(md.find("| texture-depth-0.1 |"), std::string::npos);
  EXPECT_NE(md.find("IoU ball"), std::string::npos);
}

TEST(RealExperiment, MissingOrWrongFolderIsRefusedBeforeWork) {
  test::TempDir dir;
  RealExperimentSettings s;
  s.folder = dir.str("absent");
  EXPECT_THROW(runRealExperiment(s), FileNotFoundError);
  s.folder = dir.str();
  EXPECT_THROW(runRealExperiment(s), BadInputError);  // no object folders
  s.presets = {"no-such-preset"};
  EXPECT_THROW(runRealExperiment(s), InvalidArgumentError);
}

}  // namespace
}  // namespace tof::experiments
