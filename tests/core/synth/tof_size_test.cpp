// Synthetic recordings at real sensors' depth resolutions (SynthSettings::tofWidth/tofHeight):
// the frames come at that size with ground truth, the rig's ToF camera is written and read back,
// and sizes the rig does not have are refused naming the option.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <string>

#include "core/error/errors.h"
#include "core/io/recording.h"
#include "core/synth/generator.h"
#include "core/synth/synthetic_rig.h"
#include "tests/support/test_support.h"

namespace tof::synth {
namespace {

TEST(SynthTofSize, Recording640x480HasFramesOfThatSizeWithGroundTruthAndItsRig) {
  test::TempDir dir;
  SynthSettings s;
  s.kind = SceneKind::ObjectMix;
  s.frames = 2;
  s.seed = 7;
  s.tofWidth = 640;
  s.tofHeight = 480;
  writeSyntheticRecording(s, dir.str("rec"));
  const io::RecordingReader reader(dir.str("rec"));
  ASSERT_EQ(reader.frameCount(), 2);
  const CameraModel expected = tofCameraOfSize(syntheticRig(), 640, 480);
  const CameraModel& tof = reader.rig().tof;
  EXPECT_EQ(tof.width(), 640);
  EXPECT_EQ(tof.height(), 480);
  EXPECT_DOUBLE_EQ(tof.intrinsics().fx, expected.intrinsics().fx);
  EXPECT_DOUBLE_EQ(tof.intrinsics().fy, expected.intrinsics().fy);
  EXPECT_DOUBLE_EQ(tof.intrinsics().cx, expected.intrinsics().cx);
  EXPECT_DOUBLE_EQ(tof.intrinsics().cy, expected.intrinsics().cy);
  EXPECT_TRUE(tof.distortion().isZero());
  EXPECT_EQ(reader.rig().colour.size(), 2u);
  for (int i = 0; i < reader.frameCount(); ++i) {
    const io::Frame f = reader.readFrame(i);
    EXPECT_EQ(f.depth.cols, 640);
    EXPECT_EQ(f.depth.rows, 480);
    EXPECT_EQ(f.amplitude.size(), f.depth.size());
    ASSERT_EQ(f.groundTruth.size(), f.depth.size());
    // Ground truth everywhere, objects among it, and most pixels with a depth.
    EXPECT_EQ(cv::countNonZero(f.groundTruth == 0), 0);
    EXPECT_GT(cv::countNonZero(f.groundTruth > kBackgroundClass), 640 * 480 / 200);
    EXPECT_GT(cv::countNonZero(f.depth > 0), 640 * 480 / 2);
  }
}

TEST(SynthTofSize, CameraOfSize) {
  const Rig rig = syntheticRig();
  const CameraModel small = tofCameraOfSize(rig, 176, 144);
  EXPECT_EQ(small.width(), 176);
  EXPECT_DOUBLE_EQ(small.intrinsics().fx, rig.tof.intrinsics().fx);
  const CameraModel vga = tofCameraOfSize(rig, 640, 480), hd = tofCameraOfSize(rig, 1280, 720);
  EXPECT_DOUBLE_EQ(vga.intrinsics().fx, rig.colour[0].camera.intrinsics().fx);
  EXPECT_EQ(hd.width(), 1280);
  EXPECT_EQ(hd.height(), 720);
  EXPECT_DOUBLE_EQ(hd.intrinsics().fx, 2 * vga.intrinsics().fx);
  EXPECT_DOUBLE_EQ(hd.intrinsics().cx, 640);
  EXPECT_THROW(tofCameraOfSize(rig, 640, 360), InvalidArgumentError);
}

TEST(SynthTofSize, UnsupportedSizeIsRefusedNamingTheOption) {
  test::TempDir dir;
  SynthSettings s;
  s.frames = 1;
  s.tofWidth = 320;
  s.tofHeight = 240;
  try {
    writeSyntheticRecording(s, dir.str("rec"));
    FAIL() << "320x240 was accepted";
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("--tof-size"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("640x480"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(test::listFiles(dir.path()).empty());
}

}  // namespace
}  // namespace tof::synth
