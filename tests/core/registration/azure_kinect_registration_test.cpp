// A real ToF frame: the Azure Kinect capture in ../shared/data/azure_kinect_pyk4a
// (derived_frames/depth_01.png, 640x576 mm; derived_frames/color_01.jpg, 1280x720), with the
// factory calibration in pixel units as derived_intrinsics.txt gives it. Registering depth onto
// colour with the factory pose must put depth edges on colour edges: measured as the median
// distance from each depth edge to the nearest colour edge, against the identity pose.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/geometry/point_cloud.h"
#include "core/registration/registration.h"
#include "tests/support/test_support.h"

namespace tof {
namespace {

Rig azureKinectRig(bool factoryPose) {
  Rig rig;
  Distortion dd, dc;
  dd.coeffs = {0.5479397773742676, -0.020971370860934258, 2.0557534298859537e-05, -7.210415787994862e-05,
               -0.002652231603860855, 0.8896790742874146, 0.08613020926713943, -0.013910384848713875};
  dc.coeffs = {0.33012130856513977, -2.489396572113037, -0.00016178244550246745, -0.00012944525224156678,
               1.453670859336853, 0.20891207456588745, -2.302915096282959, 1.3751275539398193};
  rig.tof = CameraModel("depth", 640, 576, Intrinsics{504.6076, 504.7325, 332.7811, 348.8297}, dd);
  ColourCamera c;
  c.camera = CameraModel("colour", 1280, 720, Intrinsics{611.7953, 611.9270, 639.3043, 365.8529}, dc);
  if (factoryPose) {
    const double R[9] = {0.9999992251396179,  0.001181757659651339, -0.0004481404321268201,
                         -0.0011387512786313891, 0.9962806105613708, 0.0861603245139122,
                         0.0005482942215166986, -0.08615975081920624, 0.9962812066078186};
    for (int i = 0; i < 9; ++i) c.colourFromTof.linear()(i / 3, i % 3) = R[i];
    c.colourFromTof.translation() = Eigen::Vector3d(-0.032083429396152496, -0.0022053730208426714, 0.003883692668750882);
  }
  rig.colour.push_back(c);
  return rig;
}

/// Median distance (colour pixels) from depth discontinuities drawn onto the colour image to
/// the nearest edge of the colour image itself.
double medianChamfer(const cv::Mat& depthMetres, const Rig& rig, const cv::Mat& colourEdgeDistance) {
  const cv::Mat edges = registration::depthEdgesOnColour(geometry::backProject(depthMetres, rig.tof), rig.tof, rig.colour[0], 0.05);
  std::vector<float> d;
  for (int v = 0; v < edges.rows; ++v)
    for (int u = 0; u < edges.cols; ++u)
      if (edges.at<std::uint8_t>(v, u)) d.push_back(colourEdgeDistance.at<float>(v, u));
  if (d.empty()) return 1e9;
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

TEST(AzureKinectRegistration, FactoryPosePutsDepthEdgesOnColourEdges) {
  std::string depthFile, colourFile;
  TOF_REQUIRE_SHARED_DATA("azure_kinect_pyk4a/derived_frames/depth_01.png", depthFile);
  TOF_REQUIRE_SHARED_DATA("azure_kinect_pyk4a/derived_frames/color_01.jpg", colourFile);
  const cv::Mat mm = cv::imread(depthFile, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(mm.type(), CV_16UC1);
  cv::Mat depth(mm.size(), CV_32FC1);
  for (int y = 0; y < mm.rows; ++y)
    for (int x = 0; x < mm.cols; ++x) depth.at<float>(y, x) = mm.at<std::uint16_t>(y, x) ? mm.at<std::uint16_t>(y, x) / 1000.0f : NAN;
  const cv::Mat grey = cv::imread(colourFile, cv::IMREAD_GRAYSCALE);
  ASSERT_EQ(grey.size(), cv::Size(1280, 720));
  cv::Mat edges, distance;
  cv::Canny(grey, edges, 50, 150);
  cv::distanceTransform(255 - edges, distance, cv::DIST_L2, 3);
  const double factory = medianChamfer(depth, azureKinectRig(true), distance);
  const double identity = medianChamfer(depth, azureKinectRig(false), distance);
  std::printf("median distance from depth edges to colour edges: factory pose %.2f px, identity %.2f px\n", factory, identity);
  // The data's README measured 4.8 px against 10.5 px for identity with its own edge maps.
  EXPECT_LT(factory, 0.7 * identity);
  EXPECT_LT(factory, 7.0);
}

}  // namespace
}  // namespace tof
