// The rig calibration file: round trip, rigs compared, and what a reader says about broken files.
#include <gtest/gtest.h>

#include <fstream>

#include "core/camera/rig.h"
#include "core/error/errors.h"
#include "core/synth/synthetic_rig.h"
#include "tests/support/test_support.h"

namespace tof {
namespace {

void writeText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(RigFile, RoundTripKeepsEveryParameter) {
  test::TempDir dir;
  const Rig rig = synth::syntheticRig();
  writeRig(rig, dir.str("rig.json"));
  const Rig back = readRig(dir.str("rig.json"));
  ASSERT_EQ(back.colour.size(), rig.colour.size());
  auto same = [](const CameraModel& a, const CameraModel& b) {
    EXPECT_EQ(a.name(), b.name());
    EXPECT_EQ(a.width(), b.width());
    EXPECT_EQ(a.height(), b.height());
    EXPECT_EQ(a.intrinsics().fx, b.intrinsics().fx);
    EXPECT_EQ(a.intrinsics().cy, b.intrinsics().cy);
    EXPECT_EQ(a.distortion().coeffs, b.distortion().coeffs);
  };
  same(back.tof, rig.tof);
  for (size_t i = 0; i < rig.colour.size(); ++i) {
    same(back.colour[i].camera, rig.colour[i].camera);
    EXPECT_TRUE(back.colour[i].colourFromTof.isApprox(rig.colour[i].colourFromTof, 1e-15));
  }
  // Nothing but the file itself: the temporary file of the atomic write is gone.
  EXPECT_EQ(test::listFiles(dir.path()), std::vector<std::string>{"rig.json"});
}

TEST(RigFile, RigsAreEqualOnlyWithEveryParameterEqual) {
  test::TempDir dir;
  const Rig rig = synth::syntheticRig();
  writeRig(rig, dir.str("rig.json"));
  EXPECT_TRUE(readRig(dir.str("rig.json")) == readRig(dir.str("rig.json")));  // two readers of one file
  Rig other = rig;
  EXPECT_TRUE(other == rig);
  const Intrinsics& k = rig.tof.intrinsics();
  other.tof = CameraModel(rig.tof.name(), rig.tof.width(), rig.tof.height(), {k.fx + 1e-9, k.fy, k.cx, k.cy}, rig.tof.distortion());
  EXPECT_TRUE(other != rig);
  ASSERT_FALSE(rig.colour.empty());
  other = rig;
  other.colour[0].colourFromTof.translation().x() += 0.001;
  EXPECT_TRUE(other != rig);
  other = rig;
  other.colour[0].camera = CameraModel("renamed", rig.colour[0].camera.width(), rig.colour[0].camera.height(),
                                       rig.colour[0].camera.intrinsics(), rig.colour[0].camera.distortion());
  EXPECT_TRUE(other != rig);
  other = rig;
  other.tofDepthCorrection.push_back(0.01);
  EXPECT_TRUE(other != rig);
}

TEST(RigFile, NewerVersionIsRefusedWithItsVersion) {
  test::TempDir dir;
  writeText(dir.str("rig.json"), R"({"format": "tofworkbench.rig", "version": 7, "tof": {}})");
  try {
    readRig(dir.str("rig.json"));
    FAIL() << "a version-7 rig was accepted";
  } catch (const UnsupportedFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("rig.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("version 7"), std::string::npos) << e.what();
  }
}

TEST(RigFile, BrokenJsonNamesTheLine) {
  test::TempDir dir;
  writeText(dir.str("rig.json"), "{\n  \"format\": \"tofworkbench.rig\",\n  \"version\": 1,\n  oops\n}");
  try {
    readRig(dir.str("rig.json"));
    FAIL();
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 4"), std::string::npos) << e.what();
  }
}

TEST(RigFile, NonRotationPoseIsRejected) {
  test::TempDir dir;
  Rig rig = synth::syntheticRig();
  writeRig(rig, dir.str("rig.json"));
  std::string text = test::fileBytes(dir.path() / "rig.json");
  // Scale the first rotation entry: no longer orthonormal.
  const auto at = text.find("\"rotation\": [");
  ASSERT_NE(at, std::string::npos);
  const auto num = text.find_first_of("-0123456789", at + 13);
  text.insert(num, "3");
  writeText(dir.str("rig.json"), text);
  EXPECT_THROW(readRig(dir.str("rig.json")), BadInputError);
}

}  // namespace
}  // namespace tof
