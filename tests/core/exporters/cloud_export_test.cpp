// Clouds written as PCD must read back through PCL's own reader (via the PCD importer) with the
// same points, colours and camera; PLY must hold exactly the valid points with every field.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <opencv2/core.hpp>

#include "core/camera/camera_model.h"
#include "core/error/errors.h"
#include "core/exporters/cloud_export.h"
#include "core/geometry/point_cloud.h"
#include "core/importers/detail/pcd_frames.h"
#include "core/importers/import_plan.h"
#include "tests/support/test_support.h"

namespace tof::exporters {
namespace {

CloudFields sampleCloud(const CameraModel& cam) {
  cv::Mat depth(cam.height(), cam.width(), CV_32FC1);
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) depth.at<float>(v, u) = (u + v) % 7 == 0 ? NAN : 1.0f + 0.002f * u + 0.001f * v;
  CloudFields f;
  f.points = geometry::backProject(depth, cam);
  f.colour.create(depth.size(), CV_8UC3);
  f.labels.create(depth.size(), CV_16UC1);
  f.posterior.create(depth.size(), CV_32FC2);
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      f.colour.at<cv::Vec3b>(v, u) = cv::Vec3b(static_cast<uchar>(u), static_cast<uchar>(v), 200);
      f.labels.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(1 + (u > depth.cols / 2));
      const float p = u / static_cast<float>(depth.cols);
      f.posterior.at<cv::Vec2f>(v, u) = cv::Vec2f(1 - p, p);
    }
  f.classNames = {"background", "coffee mug"};
  return f;
}

TEST(CloudExport, OrganizedPcdReadsBackThroughPclWithTheSameCamera) {
  const CameraModel cam("tof", 176, 144, {220.0, 221.0, 87.5, 71.5});
  const CloudFields f = sampleCloud(cam);
  test::TempDir dir;
  const long n = writeCloud(dir.str("frame.pcd"), f);
  long holes = 0;
  for (int v = 0; v < 144; ++v)
    for (int u = 0; u < 176; ++u) holes += (u + v) % 7 == 0;
  EXPECT_EQ(n, 176L * 144 - holes);
  const importers::PcdHeader h = importers::checkPcd(dir.str("frame.pcd"));
  EXPECT_EQ(h.width, 176);
  EXPECT_EQ(h.height, 144);
  EXPECT_TRUE(h.hasRgb);
  const importers::PcdFrame back = importers::loadPcdFrame(dir.str("frame.pcd"));
  for (int v = 0; v < 144; ++v)
    for (int u = 0; u < 176; ++u) {
      const cv::Vec3f a = f.points.at<cv::Vec3f>(v, u), b = back.points.at<cv::Vec3f>(v, u);
      ASSERT_EQ(std::isfinite(a[2]), std::isfinite(b[2]));
      if (std::isfinite(a[2])) {
        ASSERT_EQ(a, b);
      }
      ASSERT_EQ(f.colour.at<cv::Vec3b>(v, u), back.colour.at<cv::Vec3b>(v, u));
    }
  const importers::ImportPlan plan = importers::planImport(dir.str("frame.pcd"));
  EXPECT_NEAR(plan.info.rig.tof.intrinsics().fx, 220.0, 1e-3);
  EXPECT_NEAR(plan.info.rig.tof.intrinsics().fy, 221.0, 1e-3);
  EXPECT_NEAR(plan.info.rig.tof.intrinsics().cx, 87.5, 1e-3);
  const std::string bytes = test::fileBytes(dir.str("frame.pcd"));
  EXPECT_NE(bytes.find("FIELDS x y z rgb label p_background p_coffee_mug"), std::string::npos);
}

TEST(CloudExport, PlyHoldsTheValidPointsWithEveryField) {
  const CameraModel cam("tof", 64, 48, {60.0, 60.0, 31.5, 23.5});
  const CloudFields f = sampleCloud(cam);
  test::TempDir dir;
  const long n = writeCloud(dir.str("frame.ply"), f);
  const std::string bytes = test::fileBytes(dir.str("frame.ply"));
  const std::string end = "end_header\n";
  const size_t body = bytes.find(end) + end.size();
  EXPECT_NE(bytes.find("element vertex " + std::to_string(n) + "\n"), std::string::npos);
  EXPECT_NE(bytes.find("property ushort label\nproperty float p_background\nproperty float p_coffee_mug\n"), std::string::npos);
  // x y z (12) + rgb (3) + label (2) + 2 posteriors (8) bytes per point.
  EXPECT_EQ(bytes.size() - body, static_cast<size_t>(n) * 25);
  // The first valid point is pixel (1, 0): its x and the mug's probability, read from the bytes.
  float x, pMug;
  std::memcpy(&x, bytes.data() + body, 4);
  std::memcpy(&pMug, bytes.data() + body + 21, 4);
  EXPECT_FLOAT_EQ(x, f.points.at<cv::Vec3f>(0, 1)[0]);
  EXPECT_FLOAT_EQ(pMug, 1.0f / 64.0f);
}

TEST(CloudExport, RefusesUnknownExtensionsAndMismatchedGrids) {
  const CameraModel cam("tof", 32, 24, {30.0, 30.0, 15.5, 11.5});
  CloudFields f = sampleCloud(cam);
  test::TempDir dir;
  EXPECT_THROW(writeCloud(dir.str("frame.xyz"), f), InvalidArgumentError);
  f.labels = cv::Mat(10, 10, CV_16UC1, cv::Scalar(1));
  EXPECT_THROW(writeCloud(dir.str("frame.pcd"), f), InvalidArgumentError);
  EXPECT_TRUE(test::listFiles(dir.path()).empty());
}

}  // namespace
}  // namespace tof::exporters
