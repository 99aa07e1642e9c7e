// The camera model against OpenCV's own projection and undistortion, for the synthetic rig and
// for a real Azure Kinect's factory calibration (rational model).
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

#include "core/camera/camera_model.h"
#include "core/error/errors.h"
#include "core/synth/synthetic_rig.h"
#include "tests/support/test_support.h"

namespace tof {
namespace {

cv::Mat cameraMatrix(const CameraModel& c) {
  const auto& k = c.intrinsics();
  return (cv::Mat_<double>(3, 3) << k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
}

cv::Mat distCoeffs(const CameraModel& c) {
  return cv::Mat(1, 8, CV_64F, const_cast<double*>(c.distortion().coeffs.data())).clone();
}

/// Projects a grid of points covering the image with our model and with cv::projectPoints.
void expectSameProjectionAsOpenCV(const CameraModel& cam) {
  std::vector<cv::Point3d> pts;
  for (int i = 0; i <= 10; ++i)
    for (int j = 0; j <= 10; ++j) {
      const Eigen::Vector3d r = cam.ray(Eigen::Vector2d(cam.width() * i / 10.0 - 0.5, cam.height() * j / 10.0 - 0.5));
      const double z = 0.5 + 0.1 * (i + j);
      pts.emplace_back(r.x() * z, r.y() * z, z);
    }
  std::vector<cv::Point2d> ref;
  cv::projectPoints(pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cameraMatrix(cam), distCoeffs(cam), ref);
  for (size_t k = 0; k < pts.size(); ++k) {
    Eigen::Vector2d px;
    ASSERT_TRUE(cam.project(Eigen::Vector3d(pts[k].x, pts[k].y, pts[k].z), px));
    EXPECT_NEAR(px.x(), ref[k].x, 1e-9) << cam.name() << " point " << k;
    EXPECT_NEAR(px.y(), ref[k].y, 1e-9) << cam.name() << " point " << k;
  }
}

/// Our ray(pixel) against cv::undistortPoints, then the round trip project(ray(p)) == p.
void expectSameUndistortionAsOpenCV(const CameraModel& cam, double tolerancePx) {
  std::vector<cv::Point2d> pix, norm;
  for (int i = 0; i <= 8; ++i)
    for (int j = 0; j <= 8; ++j) pix.emplace_back((cam.width() - 1) * i / 8.0, (cam.height() - 1) * j / 8.0);
  cv::undistortPoints(pix, norm, cameraMatrix(cam), distCoeffs(cam), cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-14));
  for (size_t k = 0; k < pix.size(); ++k) {
    const Eigen::Vector3d r = cam.ray(Eigen::Vector2d(pix[k].x, pix[k].y));
    // Compare in pixels: normalised error times the focal length.
    EXPECT_NEAR(r.x() * cam.intrinsics().fx, norm[k].x * cam.intrinsics().fx, tolerancePx) << cam.name() << " pixel " << k;
    EXPECT_NEAR(r.y() * cam.intrinsics().fy, norm[k].y * cam.intrinsics().fy, tolerancePx) << cam.name() << " pixel " << k;
    Eigen::Vector2d back;
    ASSERT_TRUE(cam.project(r * 2.0, back));
    EXPECT_NEAR(back.x(), pix[k].x, 1e-6);
    EXPECT_NEAR(back.y(), pix[k].y, 1e-6);
  }
}

TEST(CameraModel, SyntheticRigMatchesOpenCVProjection) {
  const Rig rig = synth::syntheticRig();
  expectSameProjectionAsOpenCV(rig.tof);
  for (const auto& c : rig.colour) expectSameProjectionAsOpenCV(c.camera);
}

TEST(CameraModel, SyntheticRigMatchesOpenCVUndistortion) {
  const Rig rig = synth::syntheticRig();
  expectSameUndistortionAsOpenCV(rig.tof, 1e-6);
  for (const auto& c : rig.colour) expectSameUndistortionAsOpenCV(c.camera, 1e-6);
}

TEST(CameraModel, SyntheticToFHasTheSR4000FieldOfView) {
  // The SR4000 of the seeds: 176x144 pixels, about 43.6 x 34.6 degrees.
  const CameraModel tof = synth::syntheticRig().tof;
  EXPECT_EQ(tof.width(), 176);
  EXPECT_EQ(tof.height(), 144);
  EXPECT_NEAR(tof.horizontalFovDeg(), 43.6, 0.5);
  EXPECT_NEAR(tof.verticalFovDeg(), 34.6, 0.5);
}

TEST(CameraModel, AzureKinectFactoryRationalModelMatchesOpenCV) {
  // Uses ../shared/data/azure_kinect_pyk4a/derived_intrinsics.txt (values copied below): the
  // depth camera of a real Azure Kinect, NFOV unbinned, 8-coefficient rational model.
  std::string file;
  TOF_REQUIRE_SHARED_DATA("azure_kinect_pyk4a/derived_intrinsics.txt", file);
  Distortion d;
  // OpenCV's order is k1 k2 p1 p2 k3 k4 k5 k6: the file lists k1..k6 then p1 p2.
  d.coeffs = {0.54794, -0.020971, 2.0558e-5, -7.2104e-5, -0.0026522, 0.88968, 0.086130, -0.013910};
  const CameraModel cam("azure-depth", 640, 576, Intrinsics{504.6076, 504.7325, 332.7811, 348.8297}, d);
  ASSERT_TRUE(cam.distortion().isRational());
  expectSameProjectionAsOpenCV(cam);
  // The rational model's inverse converges more slowly towards the corners; 1e-3 px is far
  // below what any calibration resolves.
  expectSameUndistortionAsOpenCV(cam, 1e-3);
}

TEST(CameraModel, ValidateRejectsNonsense) {
  EXPECT_THROW(CameraModel("x", 0, 10, Intrinsics{100, 100, 5, 5}).validate("test"), Error);
  EXPECT_THROW(CameraModel("x", 10, 10, Intrinsics{-1, 100, 5, 5}).validate("test"), Error);
  EXPECT_NO_THROW(CameraModel("x", 10, 10, Intrinsics{100, 100, 5, 5}).validate("test"));
}

}  // namespace
}  // namespace tof
