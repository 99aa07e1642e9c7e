// The ToF depth check on a synthetic checkerboard recording whose ToF camera has a known
// distance error: the board planes from the colour camera reveal it, the fitted correction
// matches it, and a recording whose calibration carries the correction reads corrected depth.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>

#include "core/calib/depth_check.h"
#include "core/error/errors.h"
#include "core/io/recording.h"
#include "core/synth/generator.h"
#include "core/synth/synthetic_rig.h"
#include "tests/support/test_support.h"

namespace tof::calib {
namespace {

TEST(DepthCheck, FindsAndCorrectsADistanceDependentToFError) {
  test::TempDir dir;
  synth::SynthSettings s;
  s.kind = synth::SceneKind::Checkerboard;
  s.frames = 12;
  s.seed = 4;
  // Reads 25 mm - 20 mm/m x range too long: +11 mm at 0.7 m, -1 mm at 1.3 m.
  s.tof.systematicError = {0.025, -0.020};
  synth::writeSyntheticRecording(s, dir.str("boards"));
  const Rig rig = synth::syntheticRig();
  const DepthCheckResult r = checkToFDepth(dir.str("boards"), rig, {s.board.innerCols, s.board.innerRows, s.board.square}, 2);
  std::printf("%d views, %ld samples: mean %+.2f mm, RMS %.2f mm before; %+.2f mm, RMS %.2f mm after\n", r.views, r.samples,
              1000 * r.meanBefore, 1000 * r.rmsBefore, 1000 * r.meanAfter, 1000 * r.rmsAfter);
  for (const auto& b : r.bins)
    std::printf("  %.2f m: %+.2f mm (RMS %.2f mm, %ld samples)\n", b.distance, 1000 * b.meanOffset, 1000 * b.rms, b.samples);
  EXPECT_GE(r.views, 8);
  EXPECT_LT(r.rmsAfter, 0.8 * r.rmsBefore);
  EXPECT_LT(std::abs(r.meanAfter), 0.0005);
  // The fitted correction follows the true error (in depth, near the image centre) to 1.5 mm.
  for (double z = 0.75; z <= 1.25; z += 0.1) {
    double c = 0, zk = 1;
    for (double k : r.correction) c += k * zk, zk *= z;
    EXPECT_NEAR(c, 0.025 - 0.020 * z, 0.0015) << "at " << z << " m";
  }
  // Near distances read long, far ones short, as the true error says.
  ASSERT_GE(r.bins.size(), 3u);
  EXPECT_GT(r.bins.front().meanOffset, r.bins.back().meanOffset + 0.004);
  // Heatmap: covered pixels have finite mean residuals.
  EXPECT_GT(cv::countNonZero(r.meanResidual == r.meanResidual), 2000);

  // With the correction in its calibration the recording reads corrected depth.
  Rig corrected = rig;
  corrected.tofDepthCorrection = r.correction;
  writeRig(corrected, dir.str("boards/calibration.json"));
  const DepthCheckResult again = checkToFDepth(dir.str("boards"), corrected, {s.board.innerCols, s.board.innerRows, s.board.square}, 2);
  // The check judges the raw sensor (undoing the correction to first order: within 0.5 mm).
  EXPECT_NEAR(again.rmsBefore, r.rmsBefore, 5e-4);
  EXPECT_EQ(io::RecordingReader(dir.str("boards")).rig().tofDepthCorrection, r.correction);
}

TEST(DepthCheck, NeedsBoardsTheColourCameraCanSee) {
  test::TempDir dir;
  synth::SynthSettings s;
  s.kind = synth::SceneKind::ObjectMix;
  s.frames = 2;
  synth::writeSyntheticRecording(s, dir.str("objects"));
  try {
    checkToFDepth(dir.str("objects"), synth::syntheticRig(), {9, 6, 0.04});
    FAIL() << "no error";
  } catch (const CalibrationError& e) {
    EXPECT_NE(std::string(e.what()).find("found the board in 0 views"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tof::calib
