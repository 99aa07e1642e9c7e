// Calibrating the synthetic rig from its own checkerboard recording: the recovered intrinsics
// and poses against the ground truth the generator used.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>

#include "core/calib/calibration.h"
#include "core/error/errors.h"
#include "core/synth/generator.h"
#include "core/synth/synthetic_rig.h"
#include "tests/support/test_support.h"

namespace tof::calib {
namespace {

void expectIntrinsicsClose(const CameraModel& got, const CameraModel& truth, double ppTolerance = 1.0) {
  const auto &g = got.intrinsics(), &t = truth.intrinsics();
  std::printf("%-6s fx %.2f (truth %.2f, %+.3f %%)  fy %.2f (%.2f)  cx %.2f (%.2f)  cy %.2f (%.2f)\n", truth.name().c_str(), g.fx,
              t.fx, 100 * (g.fx - t.fx) / t.fx, g.fy, t.fy, g.cx, t.cx, g.cy, t.cy);
  EXPECT_NEAR(g.fx, t.fx, 0.005 * t.fx) << truth.name();
  EXPECT_NEAR(g.fy, t.fy, 0.005 * t.fy) << truth.name();
  EXPECT_NEAR(g.cx, t.cx, ppTolerance) << truth.name();
  EXPECT_NEAR(g.cy, t.cy, ppTolerance) << truth.name();
}

void checkToFIntrinsics(const RigCalibration* result_) {
  int found = 0;
  for (const auto& d : result_->tofDetections) found += d.found;
  std::printf("ToF: board found in %d of %zu amplitude images, RMS %.3f px\n", found, result_->tofDetections.size(),
              result_->tof.rmsError);
  EXPECT_GE(found, 8);
  // Calibrated on its own the principal point is the weak parameter (sigma about 0.7 px);
  // the joint refinement must bring it within 1 px.
  expectIntrinsicsClose(result_->tof.camera, synth::syntheticRig().tof, 2.0);
  const auto& sd = result_->tof.stdDeviations;
  std::printf("ToF alone: sigma fx %.2f fy %.2f cx %.2f cy %.2f px\n", sd[0], sd[1], sd[2], sd[3]);
  std::printf("joint refinement: RMS %.3f px\n", result_->jointRmsError);
  expectIntrinsicsClose(result_->rig.tof, synth::syntheticRig().tof);
}

void checkColourIntrinsics(const RigCalibration* result_) {
  const Rig truth = synth::syntheticRig();
  for (size_t c = 0; c < truth.colour.size(); ++c) {
    std::printf("%s: RMS %.3f px, views:", truth.colour[c].camera.name().c_str(), result_->colour[c].rmsError);
    for (const auto& v : result_->colour[c].views) std::printf(" %.2f%s", v.rmsError, v.outlier ? "*" : "");
    std::printf("\n");
    expectIntrinsicsClose(result_->colour[c].camera, truth.colour[c].camera, 2.0);  // on its own
    expectIntrinsicsClose(result_->rig.colour[c].camera, truth.colour[c].camera);    // joint
  }
}

void checkPoses(const RigCalibration* result_) {
  const Rig truth = synth::syntheticRig();
  for (size_t c = 0; c < truth.colour.size(); ++c) {
    const Eigen::Isometry3d& got = result_->rig.colour[c].colourFromTof;
    const Eigen::Isometry3d& want = truth.colour[c].colourFromTof;
    const double dt = (got.translation() - want.translation()).norm();
    const double dr = Eigen::AngleAxisd(got.linear() * want.linear().transpose()).angle() * 180 / M_PI;
    std::printf("%s: translation off by %.2f mm, rotation by %.3f deg (stereo RMS %.3f px, %d views)\n",
                truth.colour[c].camera.name().c_str(), 1000 * dt, dr, result_->stereo[c].rmsError, result_->stereo[c].viewsUsed);
    EXPECT_LT(dt, 0.002) << truth.colour[c].camera.name();
    EXPECT_LT(dr, 0.1) << truth.colour[c].camera.name();
  }
}

void checkEvidence(const RigCalibration* result_, const CheckerboardSpec& spec_) {
  const IntrinsicsResult& t = result_->tof;
  EXPECT_EQ(t.stdDeviations.size(), 9u);
  EXPECT_GT(t.stdDeviations[0], 0);
  for (const auto& v : t.views) {
    if (v.used) {
      EXPECT_EQ(v.cornerErrors.size(), static_cast<size_t>(spec_.cols * spec_.rows));
    }
  }
  EXPECT_GT(t.coverage.gridFraction, 0.3);
  EXPECT_GT(t.coverage.skew, 0.3);
}

// One test, one calibration: the run takes most of a minute on two cores, and every check
// below looks at the same result.
TEST(SyntheticRigCalibration, RecoversTheRigFromItsCheckerboardRecording) {
  test::TempDir dir;
  synth::SynthSettings s;
  s.kind = synth::SceneKind::Checkerboard;
  s.frames = 30;
  s.seed = 21;
  synth::writeSyntheticRecording(s, dir.str("boards"));
  const CheckerboardSpec spec{s.board.innerCols, s.board.innerRows, s.board.square};
  const RigCalibration result = calibrateRig(dir.str("boards"), spec, IntrinsicsOptions{});
  {
    SCOPED_TRACE("ToF intrinsics from 176x144 amplitude images");
    checkToFIntrinsics(&result);
  }
  {
    SCOPED_TRACE("colour intrinsics");
    checkColourIntrinsics(&result);
  }
  {
    SCOPED_TRACE("ToF-to-colour poses");
    checkPoses(&result);
  }
  {
    SCOPED_TRACE("evidence");
    checkEvidence(&result, spec);
  }
}

}  // namespace
}  // namespace tof::calib
