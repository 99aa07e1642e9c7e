// Which image files belong to which camera (core/calib/image_sets.h): names, the
// split into a stereo pair or one camera, and OpenCV's sample pairs in ../shared/data.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "core/calib/image_sets.h"
#include "tests/support/test_support.h"

namespace tof::calib {
namespace {

using Files = std::vector<std::string>;

TEST(ImageSets, TheCameraIsTheNameWithoutItsNumber) {
  EXPECT_EQ(cameraOfImage("/data/left01.jpg"), "left");
  EXPECT_EQ(cameraOfImage("right14.png"), "right");
  EXPECT_EQ(cameraOfImage("cam_12.tiff"), "cam");
  EXPECT_EQ(cameraOfImage("ir-3.pgm"), "ir");
  EXPECT_EQ(cameraOfImage("board.v2.bmp"), "board.v");  // only the last extension goes, as before
  EXPECT_EQ(cameraOfImage("0001.png"), "");
}

TEST(ImageSets, TwoNamesOfAsManyFilesAreAStereoPairInNameOrder) {
  const Files files = {"/d/right10.jpg", "/d/left2.jpg", "/d/right2.jpg", "/d/left10.jpg", "/d/left1.jpg", "/d/right1.jpg"};
  const auto cameras = splitImagesByCamera(files);
  ASSERT_EQ(cameras.size(), 2u);
  EXPECT_EQ(cameras[0], (Files{"/d/left1.jpg", "/d/left2.jpg", "/d/left10.jpg"}));
  EXPECT_EQ(cameras[1], (Files{"/d/right1.jpg", "/d/right2.jpg", "/d/right10.jpg"}));
}

TEST(ImageSets, AnythingElseIsOneCameraInNaturalOrder) {
  // One name.
  EXPECT_EQ(splitImagesByCamera({"cam10.png", "cam9.png"}), (std::vector<Files>{{"cam9.png", "cam10.png"}}));
  // Two names, unequal counts: not a pair, so every file is one camera's.
  EXPECT_EQ(splitImagesByCamera({"right1.jpg", "left2.jpg", "left1.jpg"}),
            (std::vector<Files>{{"left1.jpg", "left2.jpg", "right1.jpg"}}));
  // Three names.
  EXPECT_EQ(splitImagesByCamera({"c1.png", "b1.png", "a1.png"}).size(), 1u);
  EXPECT_EQ(splitImagesByCamera({}), (std::vector<Files>{{}}));
}

TEST(ImageSets, OpenCVsSamplePairsSplitIntoLeftAndRightViewByView) {
  // ../shared/data/opencv_stereo_chessboard_9x6: left01..left14.jpg and right01..right14.jpg (no. 10 absent).
  std::string dir;
  TOF_REQUIRE_SHARED_DATA("opencv_stereo_chessboard_9x6/left01.jpg", dir);
  dir = std::filesystem::path(dir).parent_path().string();
  Files files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".jpg") files.push_back(e.path().string());
  const auto cameras = splitImagesByCamera(files);
  ASSERT_EQ(cameras.size(), 2u);
  ASSERT_EQ(cameras[0].size(), 13u);
  ASSERT_EQ(cameras[1].size(), 13u);
  for (size_t v = 0; v < 13; ++v) {
    const std::string left = std::filesystem::path(cameras[0][v]).filename().string();
    const std::string right = std::filesystem::path(cameras[1][v]).filename().string();
    EXPECT_EQ(left.substr(0, 4), "left");
    EXPECT_EQ("right" + left.substr(4), right) << "view " << v;
  }
  EXPECT_EQ(std::filesystem::path(cameras[0][9]).filename(), "left11.jpg");
}

}  // namespace
}  // namespace tof::calib
