// Importing real recordings from ../shared/data (each test names the files it uses), and the
// bad input an import must refuse without leaving anything behind.
#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error/errors.h"
#include "core/exporters/cloud_export.h"
#include "core/geometry/point_cloud.h"
#include "core/importers/detail/pcd_frames.h"
#include "core/importers/import_plan.h"
#include "core/io/image_io.h"
#include "core/io/recording.h"
#include "core/registration/registration.h"
#include "tests/core/importers/import_fixtures.h"
#include "tests/support/test_support.h"

namespace fs = std::filesystem;

namespace tof {
namespace {

using test_import::copyFile;
using test_import::DepthStats;
using test_import::expectThrow;
using test_import::generatedSequence;
using test_import::stats;
using test_import::writeText;

// ---------------------------------------------------------------- PCL's Kinect frames

// pcl_testdata/grabber_sequences: tiff/*_depth.tiff (mm) + pclzf/*.xml intrinsics must give
// PCL's own clouds pcd/*.pcd (PCL's test_grabbers.cpp asserts EXPECT_FLOAT_EQ; the data's
// README measured 1.5e-7 m).
TEST(Import, PclKinectTiffsGiveThePointsOfPclsClouds) {
  std::string tiffs, xml, pcdDir;
  TOF_REQUIRE_SHARED_DATA("pcl_testdata/grabber_sequences/tiff", tiffs);
  TOF_REQUIRE_SHARED_DATA("pcl_testdata/grabber_sequences/pclzf/frame_20121214T142255.814212.xml", xml);
  TOF_REQUIRE_SHARED_DATA("pcl_testdata/grabber_sequences/pcd", pcdDir);
  importers::ImportOptions o;
  o.depthPattern = "*_depth.tiff";
  o.colourPattern = "*_rgb.tiff";
  o.intrinsicsFile = xml;
  const importers::ImportPlan plan = importers::planImport(tiffs, o);
  ASSERT_EQ(plan.frames.size(), 3u);
  EXPECT_EQ(plan.format, "images");
  EXPECT_DOUBLE_EQ(plan.info.rig.tof.intrinsics().fx, 525.0);
  EXPECT_DOUBLE_EQ(plan.info.rig.tof.intrinsics().cx, 320.0);
  EXPECT_DOUBLE_EQ(plan.depth.metresPerUnit, 0.001);  // z_multiplication_factor
  // Timestamps from the names: frame_20121214T142255.814212 -> ...142256.068683.
  EXPECT_EQ(plan.frames[1].tofTimestampNs - plan.frames[0].tofTimestampNs, 254471000);
  double worst = 0;
  long compared = 0;
  for (int i = 0; i < 3; ++i) {
    const io::Frame f = importers::loadImportedFrame(plan, i);
    const cv::Mat points = geometry::backProject(f.depth, plan.info.rig.tof);
    const std::string pcd = (fs::path(pcdDir) / (plan.frames[static_cast<size_t>(i)].key + ".pcd")).string();
    const importers::PcdFrame ref = importers::loadPcdFrame(pcd);
    for (int v = 0; v < 480; ++v)
      for (int u = 0; u < 640; ++u) {
        const cv::Vec3f a = points.at<cv::Vec3f>(v, u), b = ref.points.at<cv::Vec3f>(v, u);
        ASSERT_EQ(std::isfinite(a[2]), std::isfinite(b[2])) << "validity differs at " << u << "," << v;
        if (!std::isfinite(a[2])) continue;
        worst = std::max(worst, static_cast<double>(cv::norm(a - b)));
        ++compared;
      }
    EXPECT_EQ(f.colour[0].size(), cv::Size(640, 480));
  }
  std::printf("PCL grabber frames: %ld points, largest distance to PCL's cloud %.3g m\n", compared, worst);
  EXPECT_GT(compared, 3 * 250000);
  EXPECT_LT(worst, 1e-5);
}

// pcl_testdata/grabber_sequences/pcd: the organized cloud alone gives the camera back
// (fx = fy = 525, cx = 320, cy = 240 per the data's README) and z as depth.
TEST(Import, OrganizedPcdRecoversIntrinsicsAndDepth) {
  std::string pcdDir, tiff;
  TOF_REQUIRE_SHARED_DATA("pcl_testdata/grabber_sequences/pcd", pcdDir);
  TOF_REQUIRE_SHARED_DATA("pcl_testdata/grabber_sequences/tiff/frame_20121214T142255.814212_depth.tiff", tiff);
  const importers::ImportPlan plan = importers::planImport(pcdDir);
  EXPECT_EQ(plan.format, "pcd");
  ASSERT_EQ(plan.frames.size(), 3u);
  const Intrinsics k = plan.info.rig.tof.intrinsics();
  EXPECT_NEAR(k.fx, 525.0, 1e-3);
  EXPECT_NEAR(k.fy, 525.0, 1e-3);
  EXPECT_NEAR(k.cx, 320.0, 1e-3);
  EXPECT_NEAR(k.cy, 240.0, 1e-3);
  ASSERT_EQ(plan.info.rig.colour.size(), 1u);  // XYZRGBA: colour on the depth grid
  const io::Frame f = importers::loadImportedFrame(plan, 0);
  const cv::Mat mm = cv::imread(tiff, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(mm.type(), CV_16UC1);
  double worst = 0;
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      const std::uint16_t d = mm.at<std::uint16_t>(v, u);
      const float z = f.depth.at<float>(v, u);
      ASSERT_EQ(d != 0, std::isfinite(z));
      if (d) worst = std::max(worst, std::abs(z - d * 0.001));
    }
  EXPECT_LT(worst, 1e-6);
}

// ------------------------------------------------------------------------ Azure Kinect

// azure_kinect_pyk4a: derived_frames/{depth,ir,color}_01 + calibration.json; expected values
// from derived_intrinsics.txt (the SDK's mode-specific formulas) and README.txt.
TEST(Import, AzureKinectFrameLoadsWithFactoryCalibration) {
  std::string folder;
  TOF_REQUIRE_SHARED_DATA("azure_kinect_pyk4a/calibration.json", folder);
  folder = fs::path(folder).parent_path().string();
  const importers::ImportPlan plan = importers::planImport(folder);
  EXPECT_EQ(plan.format, "azure-kinect");
  ASSERT_EQ(plan.frames.size(), 1u);
  const CameraModel& d = plan.info.rig.tof;
  EXPECT_EQ(d.width(), 640);
  EXPECT_EQ(d.height(), 576);
  EXPECT_NEAR(d.intrinsics().fx, 504.6076, 1e-3);
  EXPECT_NEAR(d.intrinsics().fy, 504.7325, 1e-3);
  EXPECT_NEAR(d.intrinsics().cx, 332.7811, 1e-3);
  EXPECT_NEAR(d.intrinsics().cy, 348.8297, 1e-3);
  EXPECT_NEAR(d.distortion().coeffs[0], 0.54794, 1e-5);   // k1
  EXPECT_NEAR(d.distortion().coeffs[2], 2.0558e-5, 1e-8); // p1
  ASSERT_EQ(plan.info.rig.colour.size(), 1u);
  const ColourCamera& c = plan.info.rig.colour[0];
  EXPECT_NEAR(c.camera.intrinsics().fx, 611.7953, 1e-3);
  EXPECT_NEAR(c.camera.intrinsics().cy, 365.8529, 1e-3);
  EXPECT_NEAR(c.colourFromTof.translation().x(), -0.032083, 1e-6);
  EXPECT_NEAR(c.colourFromTof.translation().y(), -0.0022054, 1e-6);
  EXPECT_NEAR(c.colourFromTof.translation().z(), 0.0038837, 1e-6);
  EXPECT_NEAR(c.colourFromTof.linear()(1, 2), 0.0861603, 1e-6);
  EXPECT_FALSE(plan.colourRegisteredToDepth);
  const io::Frame f = importers::loadImportedFrame(plan, 0);
  ASSERT_FALSE(f.amplitude.empty());  // IR = active brightness = the ToF amplitude
  EXPECT_EQ(f.amplitude.size(), cv::Size(640, 576));
  const DepthStats s = stats(f.depth);
  EXPECT_NEAR(s.validFraction, 0.765, 0.005);
  EXPECT_NEAR(s.median, 1.491, 0.002);
  EXPECT_NEAR(s.max, 3.690, 0.001);

  // Imported into format v1 and read back: the same frame, the same rig.
  test::TempDir dir;
  importers::importRecording(plan, dir.str("azure"));
  const io::RecordingReader r(dir.str("azure"));
  ASSERT_EQ(r.frameCount(), 1);
  EXPECT_TRUE(r.info().hasAmplitude);
  EXPECT_NEAR(r.rig().colour[0].colourFromTof.translation().x(), -0.032083, 1e-6);
  const io::Frame back = r.readFrame(0);
  EXPECT_EQ(cv::norm(back.amplitude, f.amplitude, cv::NORM_INF), 0.0);
  cv::Mat a = back.depth.clone(), b = f.depth.clone();
  a.setTo(-1, a != a);
  b.setTo(-1, b != b);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
}

// azure_kinect_pyk4a/recording.mkv: the k4arecorder file the derived frames were decoded from
// (README.txt: one capture, DEPTH and IR b16g 640x576, COLOR MJPEG 1280x720, calibration.json
// attached). Read straight from the .mkv, the images are those ffmpeg decoded into
// derived_frames/ (depth_01.png, ir_01.png; color_01.jpg is the MJPEG packet itself), and the
// cameras those of the separate calibration.json.
TEST(Import, AzureKinectMkvRecordingGivesTheFramesAndCalibrationInsideIt) {
  std::string mkv;
  TOF_REQUIRE_SHARED_DATA("azure_kinect_pyk4a/recording.mkv", mkv);
  const std::string data = fs::path(mkv).parent_path().string();
  const importers::ImportPlan plan = importers::planImport(mkv);
  EXPECT_EQ(plan.format, "azure-mkv");
  ASSERT_EQ(plan.frames.size(), 1u);
  EXPECT_EQ(plan.frames[0].tofTimestampNs, 463945000);  // pts 0.463945 s
  EXPECT_NE(plan.intrinsicsSource.find("attachment"), std::string::npos) << plan.intrinsicsSource;
  const importers::ImportPlan folder = importers::planImport(data);  // derived_frames/ with the separate calibration.json
  const Rig &a = plan.info.rig, &b = folder.info.rig;
  EXPECT_EQ(a.tof.width(), 640);
  EXPECT_EQ(a.tof.height(), 576);
  EXPECT_EQ(a.tof.intrinsics().fx, b.tof.intrinsics().fx);
  EXPECT_EQ(a.tof.intrinsics().cy, b.tof.intrinsics().cy);
  EXPECT_EQ(a.tof.distortion().coeffs, b.tof.distortion().coeffs);
  ASSERT_EQ(a.colour.size(), 1u);
  EXPECT_EQ(a.colour[0].camera.width(), 1280);
  EXPECT_EQ(a.colour[0].camera.intrinsics().fx, b.colour[0].camera.intrinsics().fx);
  EXPECT_LT((a.colour[0].colourFromTof.matrix() - b.colour[0].colourFromTof.matrix()).norm(), 1e-12);
  const io::Frame f = importers::loadImportedFrame(plan, 0);
  const cv::Mat depthMm = cv::imread(data + "/derived_frames/depth_01.png", cv::IMREAD_UNCHANGED);
  const cv::Mat ir = cv::imread(data + "/derived_frames/ir_01.png", cv::IMREAD_UNCHANGED);
  const cv::Mat colour = cv::imread(data + "/derived_frames/color_01.jpg", cv::IMREAD_COLOR);
  ASSERT_EQ(depthMm.type(), CV_16UC1);
  cv::Mat metres;
  depthMm.convertTo(metres, CV_32F, 0.001);
  metres.setTo(NAN, depthMm == 0);
  cv::Mat x = f.depth.clone(), y = metres.clone();
  x.setTo(-1, x != x);
  y.setTo(-1, y != y);
  EXPECT_LT(cv::norm(x, y, cv::NORM_INF), 1e-6);  // the same millimetres (float rounding of mm -> m)
  EXPECT_EQ(cv::countNonZero((x < 0) != (y < 0)), 0);  // the same invalid pixels
  EXPECT_EQ(cv::norm(f.amplitude, ir, cv::NORM_INF), 0.0);
  ASSERT_EQ(f.colour.size(), 1u);
  EXPECT_EQ(cv::norm(f.colour[0], colour, cv::NORM_INF), 0.0);
  EXPECT_NEAR(stats(f.depth).validFraction, 0.765, 0.005);
  // A capture the file does not hold (a plan made for another file): the message says which
  // image at which time, after reading at most a second past it.
  importers::ImportPlan wrong = plan;
  wrong.frames[0].tofTimestampNs += 1000000;
  try {
    importers::loadImportedFrame(wrong, 0);
    ADD_FAILURE() << "a depth image that is not there was read";
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find("depth image at 0.464945"), std::string::npos) << e.what();
  }

  // A copy cut short (the last third of the file missing) and a file that is no Matroska at
  // all: clear messages naming the file, nothing imported.
  test::TempDir dir;
  const std::string bytes = [&] {
    std::ifstream in(mkv, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  const std::string cut = dir.str("cut.mkv"), text = dir.str("notes.mkv");
  std::ofstream(cut, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size() * 2 / 3));
  std::ofstream(text) << "not a recording\n";
  for (const std::string& bad : {cut, text}) {
    try {
      const importers::ImportPlan p = importers::planImport(bad);
      importers::importRecording(p, dir.str("out"));
      ADD_FAILURE() << bad << " was imported";
    } catch (const BadInputError& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
      std::printf("%s\n", e.what());
    }
    EXPECT_FALSE(fs::exists(dir.str("out")));
  }
}

// ------------------------------------------------------------- TUM, NYU, SUN frames

// open3d_rgbd_samples/other_formats/TUM_{depth,color}.png; the data's README: depth/5000,
// 1.46..9.33 m, median 2.42 m, 81 % valid.
TEST(Import, TumFrameHasDepthsInMetresAtOneFiveThousandth) {
  std::string folder;
  TOF_REQUIRE_SHARED_DATA("open3d_rgbd_samples/other_formats/TUM_depth.png", folder);
  folder = fs::path(folder).parent_path().string();
  // A TUM sequence around the real frame: rgb.txt / depth.txt with jittered timestamps.
  test::TempDir dir;
  std::string rgb = "# timestamp filename\n", depth = "# timestamp filename\n";
  const double t0 = 1305031102.175304;
  for (int i = 0; i < 6; ++i) {
    const std::string n = std::to_string(i);
    copyFile(folder + "/TUM_depth.png", dir.str("depth/" + n + ".png"));
    copyFile(folder + "/TUM_color.png", dir.str("rgb/" + n + ".png"));
    char line[128];
    std::snprintf(line, sizeof line, "%.6f depth/%d.png\n", t0 + i * 0.033 + 0.004, i);
    depth += line;
    // Colour frame 4 is 30 ms late: beyond the 20 ms default gap.
    std::snprintf(line, sizeof line, "%.6f rgb/%d.png\n", t0 + i * 0.033 + (i == 4 ? 0.030 : 0.0), i);
    rgb += line;
  }
  writeText(dir.str("depth.txt"), depth);
  writeText(dir.str("rgb.txt"), rgb);
  const importers::ImportPlan plan = importers::planImport(dir.str());
  EXPECT_EQ(plan.format, "tum");
  EXPECT_EQ(plan.frames.size(), 5u);
  ASSERT_FALSE(plan.notes.empty());
  EXPECT_NE(plan.notes[0].find("1 of 6 depth"), std::string::npos) << plan.notes[0];
  EXPECT_EQ(plan.frames[0].colourTimestampNs - plan.frames[0].tofTimestampNs, -4000000);
  importers::ImportOptions wide;
  wide.maxTimeGapS = 0.040;
  EXPECT_EQ(importers::planImport(dir.str(), wide).frames.size(), 6u);
  const DepthStats s = stats(importers::loadImportedFrame(plan, 0).depth);
  EXPECT_NEAR(s.min, 1.46, 0.01);
  EXPECT_NEAR(s.max, 9.33, 0.01);
  EXPECT_NEAR(s.median, 2.42, 0.01);
  EXPECT_NEAR(s.validFraction, 0.81, 0.01);
}

// open3d_rgbd_samples/other_formats/NYU_depth.pgm (raw disparity, little-endian PGM) and
// NYU_color.ppm; README: 351.3 / (1092.5 - raw) -> 1.39..6.69 m, median 3.27 m, 92.8 % valid.
TEST(Import, NyuRawFrameDecodesDisparityToMetres) {
  std::string folder;
  TOF_REQUIRE_SHARED_DATA("open3d_rgbd_samples/other_formats/NYU_depth.pgm", folder);
  folder = fs::path(folder).parent_path().string();
  importers::ImportOptions o;
  o.format = "nyu";
  o.depthPattern = "NYU_depth.pgm";
  o.colourPattern = "NYU_color.ppm";
  const importers::ImportPlan plan = importers::planImport(folder, o);
  const io::Frame f = importers::loadImportedFrame(plan, 0);
  const DepthStats s = stats(f.depth);
  EXPECT_NEAR(s.min, 1.39, 0.01);
  EXPECT_NEAR(s.max, 6.69, 0.01);
  EXPECT_NEAR(s.median, 3.27, 0.01);
  EXPECT_NEAR(s.validFraction, 0.928, 0.001);
  EXPECT_FALSE(plan.colourRegisteredToDepth);
  EXPECT_NEAR(plan.info.rig.tof.intrinsics().fx, 582.62, 0.01);

  // The toolbox's pose (its R, t inverted into x_colour = T x_depth) must put depth edges on
  // colour edges better than the identity or the toolbox's R, t taken literally.
  const cv::Mat points = geometry::backProject(f.depth, plan.info.rig.tof);
  cv::Mat grey, edges, distance;
  cv::cvtColor(f.colour[0], grey, cv::COLOR_BGR2GRAY);
  cv::Canny(grey, edges, 50, 150);
  cv::distanceTransform(255 - edges, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  auto chamfer = [&](const ColourCamera& cam) {
    const cv::Mat e = registration::depthEdgesOnColour(points, plan.info.rig.tof, cam, 0.1);
    std::vector<float> d;
    for (int v = 0; v < e.rows; ++v)
      for (int u = 0; u < e.cols; ++u)
        if (e.at<std::uint8_t>(v, u)) d.push_back(distance.at<float>(v, u));
    std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
    return d.empty() ? 1e9 : d[d.size() / 2];
  };
  const ColourCamera toolbox = plan.info.rig.colour[0];
  ColourCamera identity = toolbox, literal = toolbox;
  identity.colourFromTof = Eigen::Isometry3d::Identity();
  literal.colourFromTof = toolbox.colourFromTof.inverse();
  const double a = chamfer(toolbox), b = chamfer(identity), c = chamfer(literal);
  std::printf("NYU median depth-edge to colour-edge distance: toolbox pose %.2f px, identity %.2f, R t literally %.2f\n", a, b, c);
  EXPECT_LT(a, b);
  EXPECT_LT(a, c);
}

// open3d_rgbd_samples/other_formats/SUN_depth.png (bit-rotated mm) and SUN_color.jpg; README:
// 1.057..9.87 m, median 2.72 m, 82 % valid.
TEST(Import, SunFrameUndoesTheBitRotation) {
  std::string folder;
  TOF_REQUIRE_SHARED_DATA("open3d_rgbd_samples/other_formats/SUN_depth.png", folder);
  folder = fs::path(folder).parent_path().string();
  importers::ImportOptions o;
  o.format = "sun";
  o.depthPattern = "SUN_depth.png";
  o.colourPattern = "SUN_color.jpg";
  const DepthStats s = stats(importers::loadImportedFrame(importers::planImport(folder, o), 0).depth);
  EXPECT_NEAR(s.min, 1.057, 0.002);
  EXPECT_NEAR(s.max, 9.87, 0.01);
  EXPECT_NEAR(s.median, 2.72, 0.01);
  EXPECT_NEAR(s.validFraction, 0.82, 0.01);
}

// open3d_rgbd_samples/redwood_icl_synthetic: rgbd.match pairs 5 frames; depth in mm, 0.955..2.70 m.
TEST(Import, RedwoodSequenceIsPairedByItsMatchFile) {
  std::string folder;
  TOF_REQUIRE_SHARED_DATA("open3d_rgbd_samples/redwood_icl_synthetic/rgbd.match", folder);
  folder = fs::path(folder).parent_path().string();
  const importers::ImportPlan plan = importers::planImport(folder);
  ASSERT_EQ(plan.frames.size(), 5u);
  EXPECT_EQ(fs::path(plan.frames[3].colour).filename(), "00003.jpg");
  double lo = 1e9, hi = 0;
  for (int i = 0; i < 5; ++i) {
    const DepthStats s = stats(importers::loadImportedFrame(plan, i).depth);
    lo = std::min(lo, s.min);
    hi = std::max(hi, s.max);
  }
  EXPECT_NEAR(lo, 0.955, 0.002);
  EXPECT_NEAR(hi, 2.70, 0.01);
}

// ---------------------------------------------------------------------- Washington

// washington_rgbd_samples/rgbd-uncropped-dataset/apple/apple_1: *_depth.png, *.png and the
// dataset's *_mask.png foreground masks become ground truth "background" / "apple".
TEST(Import, WashingtonObjectFramesLoadWithTheirMasks) {
  std::string folder;
  TOF_REQUIRE_SHARED_DATA("washington_rgbd_samples/rgbd-uncropped-dataset/apple/apple_1", folder);
  const importers::ImportPlan plan = importers::planImport(folder);
  EXPECT_EQ(plan.format, "washington");
  ASSERT_EQ(plan.frames.size(), 2u);
  ASSERT_TRUE(plan.info.hasGroundTruth);
  const auto apple = plan.info.classes.idOf("apple"), background = plan.info.classes.idOf("background");
  ASSERT_TRUE(apple && background);
  EXPECT_NEAR(plan.info.rig.tof.intrinsics().fx, 570.3, 1e-9);
  for (int i = 0; i < 2; ++i) {
    const io::Frame f = importers::loadImportedFrame(plan, i);
    const cv::Mat mask = cv::imread(plan.frames[static_cast<size_t>(i)].labels, cv::IMREAD_GRAYSCALE);
    EXPECT_EQ(cv::countNonZero(f.groundTruth == *apple), cv::countNonZero(mask));
    EXPECT_EQ(cv::countNonZero(f.groundTruth == *background), static_cast<int>(mask.total()) - cv::countNonZero(mask));
    EXPECT_GT(cv::countNonZero(mask), 500);
  }
}

// UW RGB-D Scenes v1 (table_1: table_1_K.png + table_1_K_depth.png, no masks, the boxes in
// table_1.mat beside the folder) is detected as "washington", with the dataset's f = 570.3, not
// as plain images with the generic 525. Made here (no data files): two 640x480 frames, 16-bit mm.
TEST(Import, WashingtonScenesFolderIsDetectedByItsLayout) {
  test::TempDir dir;
  auto makeScene = [&](const std::string& name, bool withMat) {
    const std::filesystem::path folder = dir.path() / name;
    std::filesystem::create_directories(folder);
    for (int k = 1; k <= 2; ++k) {
      cv::imwrite((folder / (name + "_" + std::to_string(k) + "_depth.png")).string(), cv::Mat(480, 640, CV_16U, cv::Scalar(1200 + k)));
      cv::imwrite((folder / (name + "_" + std::to_string(k) + ".png")).string(), cv::Mat(480, 640, CV_8UC3, cv::Scalar(20, 40, 60)));
    }
    if (withMat) writeText((dir.path() / (name + ".mat")).string(), "not read by the detection");
    return folder.string();
  };
  for (bool withMat : {true, false}) {
    SCOPED_TRACE(withMat ? "with table_1.mat beside" : "by the file names alone");
    const std::string folder = makeScene(withMat ? "table_1" : "kitchen_small_1", withMat);
    const importers::ImportPlan plan = importers::planImport(folder);
    EXPECT_EQ(plan.format, "washington");
    ASSERT_EQ(plan.frames.size(), 2u);
    EXPECT_NEAR(plan.info.rig.tof.intrinsics().fx, 570.3, 1e-9);
    EXPECT_NEAR(importers::loadImportedFrame(plan, 1).depth.at<float>(240, 320), 1.202f, 1e-6);
    const importers::ImportPlan slash = importers::planImport(folder + "/");
    EXPECT_EQ(slash.format, "washington");
  }
  // Depth files that do not follow NAME_K_depth.png stay a generic image folder.
  const std::filesystem::path other = dir.path() / "shots";
  std::filesystem::create_directories(other);
  cv::imwrite((other / "a_depth.png").string(), cv::Mat(480, 640, CV_16U, cv::Scalar(1000)));
  cv::imwrite((other / "a.png").string(), cv::Mat(480, 640, CV_8UC3, cv::Scalar(0)));
  EXPECT_EQ(importers::planImport(other.string()).format, "images");
}

// A class file names label values; values it marks "unlabelled" become 0.
TEST(Import, LabelImagesMapValuesThroughAClassFile) {
  std::string folder;
  TOF_REQUIRE_SHARED_DATA("washington_rgbd_samples/rgbd-uncropped-dataset/apple/apple_1", folder);
  test::TempDir dir;
  writeText(dir.str("classes.txt"), "# value name\n0 unlabelled\n1 fruit\n");
  importers::ImportOptions o;
  o.classFile = dir.str("classes.txt");
  const importers::ImportPlan plan = importers::planImport(folder, o);
  ASSERT_EQ(plan.info.classes.size(), 1u);
  const io::Frame f = importers::loadImportedFrame(plan, 0);
  EXPECT_EQ(cv::countNonZero(f.groundTruth == 1), cv::countNonZero(cv::imread(plan.frames[0].labels, cv::IMREAD_GRAYSCALE)));
  writeText(dir.str("missing.txt"), "1 fruit\n");
  o.classFile = dir.str("missing.txt");
  const importers::ImportPlan bad = importers::planImport(folder, o);
  try {
    importers::loadImportedFrame(bad, 0);
    FAIL() << "label value 0 has no class";
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find("label value 0"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------- bad input

TEST(ImportBadInput, TruncatedDepthPngNamesTheFileAndWritesNothing) {
  test::TempDir dir;
  const std::string src = generatedSequence(dir);
  const std::string victim = src + "/depth/00002.png";
  fs::resize_file(victim, fs::file_size(victim) / 2);
  const importers::ImportPlan plan = importers::planImport(src);  // the plan reads only the first frame
  const std::string msg = expectThrow<BadInputError>([&] { importers::importRecording(plan, dir.str("out")); });
  EXPECT_NE(msg.find("00002.png"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(dir.str("out")));
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename().string().find(".out.partial"), std::string::npos) << "staging left behind";
}

TEST(ImportBadInput, MismatchedImageSizesWithinOneRecording) {
  // Every frame's headers are read at plan time: refused before anything is converted.
  test::TempDir dir;
  const std::string src = generatedSequence(dir);
  cv::Mat d = cv::imread(src + "/depth/00001.png", cv::IMREAD_UNCHANGED);
  cv::imwrite(src + "/depth/00001.png", d(cv::Rect(0, 0, 80, 60)).clone());
  const std::string msg = expectThrow<BadInputError>([&] { importers::planImport(src); });
  for (const char* needle : {"depth/00001.png", "frame 00001's depth image is 80x60", "depth/00000.png", "160x120",
                             "mismatched image sizes"})
    EXPECT_NE(msg.find(needle), std::string::npos) << needle << " not in: " << msg;
  // and a colour image of another size, last of five frames
  test::TempDir dir2;
  const std::string src2 = generatedSequence(dir2, 5);
  cv::imwrite(src2 + "/color/00004.png", cv::Mat(240, 320, CV_8UC3, cv::Scalar(1, 2, 3)));
  const std::string msg2 = expectThrow<BadInputError>([&] { importers::planImport(src2); });
  for (const char* needle : {"color/00004.png", "colour image is 320x240", "color/00000.png", "160x120"})
    EXPECT_NE(msg2.find(needle), std::string::npos) << needle << " not in: " << msg2;
  EXPECT_EQ(test::listFiles(dir2.path()).size(), 10u);  // nothing written
}

TEST(ImportBadInput, IntrinsicsForAnotherImageSizeAreRefusedNamingBothFiles) {
  test::TempDir dir;
  const std::string src = generatedSequence(dir);
  writeText(src + "/intrinsics.json",
            R"({"width": 640, "height": 480, "intrinsic_matrix": [525, 0, 0, 0, 525, 0, 319.5, 239.5, 1]})");
  const std::string msg = expectThrow<BadInputError>([&] { importers::planImport(src); });
  for (const char* needle : {"intrinsics.json", "640x480", "160x120", "depth/00000.png"})
    EXPECT_NE(msg.find(needle), std::string::npos) << needle << " not in: " << msg;
  // A ToF Workbench calibration with a colour camera of another size than the colour images.
  Rig rig;
  rig.name = "r";
  rig.tof = CameraModel("tof", 160, 120, {130, 130, 79.5, 59.5});
  rig.colour = {ColourCamera{CameraModel("colour", 320, 240, {260, 260, 159.5, 119.5}), Eigen::Isometry3d::Identity()}};
  writeRig(rig, dir.str("rig.json"));
  importers::ImportOptions o;
  o.intrinsicsFile = dir.str("rig.json");
  const std::string msg2 = expectThrow<BadInputError>([&] { importers::planImport(src, o); });
  for (const char* needle : {"rig.json", "colour intrinsics are for 320x240", "160x120", "color/00000.png"})
    EXPECT_NE(msg2.find(needle), std::string::npos) << needle << " not in: " << msg2;
}

// The first frame's PNG with its header patched to say width x height (its pixels unchanged);
// with `validCrc` the header's checksum is made right too, so libpng believes the header and
// allocates for it before it finds the pixels short.
void claimSize(const std::string& png, std::uint32_t width, std::uint32_t height, bool validCrc = false) {
  std::string bytes = test::fileBytes(png);
  auto put32 = [&](size_t at, std::uint32_t v) {
    for (int b = 0; b < 4; ++b) bytes[at + static_cast<size_t>(b)] = static_cast<char>((v >> (24 - 8 * b)) & 0xff);
  };
  put32(16, width);
  put32(20, height);
  if (validCrc)  // over the chunk's type and its 13 bytes of data
    put32(29, static_cast<std::uint32_t>(::crc32(0, reinterpret_cast<const Bytef*>(bytes.data() + 12), 17)));
  std::ofstream(png, std::ios::binary | std::ios::trunc) << bytes;
}

TEST(ImportBadInput, FramesLargerThanAnyReadAreRefusedFromTheHeaderBeforeDecoding) {
  // The decoder would call these files corrupt; the bound's message shows the header decided.
  test::TempDir dir;
  const std::string src = generatedSequence(dir);
  claimSize(src + "/depth/00000.png", 8192, 8192);
  std::string msg = expectThrow<BadInputError>([&] { importers::planImport(src); });
  for (const char* needle : {"depth/00000.png", "depth image is 8192x8192", "4096x4096"})
    EXPECT_NE(msg.find(needle), std::string::npos) << needle << " not in: " << msg;
  test::TempDir dir2;
  const std::string src2 = generatedSequence(dir2);
  claimSize(src2 + "/color/00000.png", 8192, 8192);
  msg = expectThrow<BadInputError>([&] { importers::planImport(src2); });
  for (const char* needle : {"color/00000.png", "colour image is 8192x8192", "8192x6144"})
    EXPECT_NE(msg.find(needle), std::string::npos) << needle << " not in: " << msg;
  // 4096x3072 colour (Azure Kinect's largest) is within the bound: refused for another reason
  // (the other frames' colour is 160x120), not the bound.
  claimSize(src2 + "/color/00000.png", 4096, 3072);
  msg = expectThrow<BadInputError>([&] { importers::planImport(src2); });
  EXPECT_EQ(msg.find("8192x6144"), std::string::npos) << msg;
  EXPECT_EQ(test::listFiles(dir2.path()).size(), 6u);
}

TEST(ImportBadInput, AFrameReplacedAfterThePlanIsRefusedFromItsHeaderBeforeDecoding) {
  // The plan read every header; frame 2's depth is then replaced by one whose header claims
  // 30000x30000 (under the codecs' 2^30 pixels: decoded, it would take 1.8 GB before failing).
  test::TempDir dir;
  const std::string src = generatedSequence(dir);
  const importers::ImportPlan plan = importers::planImport(src);
  claimSize(src + "/depth/00002.png", 30000, 30000, true);
  std::string msg = expectThrow<BadInputError>([&] { importers::importRecording(plan, dir.str("out")); });
  for (const char* needle : {"depth/00002.png", "depth image is 30000x30000", "160x120", "replaced after the import was planned"})
    EXPECT_NE(msg.find(needle), std::string::npos) << needle << " not in: " << msg;
  EXPECT_FALSE(fs::exists(dir.str("out")));
  // The same for a colour image.
  test::TempDir dir2;
  const std::string src2 = generatedSequence(dir2);
  const importers::ImportPlan plan2 = importers::planImport(src2);
  claimSize(src2 + "/color/00001.png", 20000, 20000, true);
  msg = expectThrow<BadInputError>([&] { importers::importRecording(plan2, dir2.str("out")); });
  for (const char* needle : {"color/00001.png", "colour image is 20000x20000", "160x120"})
    EXPECT_NE(msg.find(needle), std::string::npos) << needle << " not in: " << msg;
  EXPECT_FALSE(fs::exists(dir2.str("out")));
}

TEST(ImportBadInput, SixteenBitDepthHoldingOnlyEightBitValuesIsWarnedAboutInThePlan) {
  test::TempDir dir;
  const std::string src = generatedSequence(dir, 4);
  for (int i = 0; i < 4; ++i) {
    char n[32];
    std::snprintf(n, sizeof n, "/depth/%05d.png", i);
    cv::Mat mm = cv::imread(src + n, cv::IMREAD_UNCHANGED);
    mm.convertTo(mm, CV_16U, 1.0 / 10.0);  // 90..198: an 8-bit depth saved as 16-bit
    cv::imwrite(src + n, mm);
  }
  const importers::ImportPlan plan = importers::planImport(src);
  std::string warning;
  for (const auto& n : plan.notes)
    if (n.rfind("warning:", 0) == 0) warning = n;
  for (const char* needle : {"depth/00000.png", "exceeds 255", "first 3 frames", "largest is 198", "8-bit depth saved as 16-bit"})
    EXPECT_NE(warning.find(needle), std::string::npos) << needle << " not in: " << warning;
  EXPECT_NE(importers::describePlan(plan).find("warning:"), std::string::npos);  // what tofcli import prints before importing
  // A warning, not a refusal: near-range data imports.
  EXPECT_NO_THROW(importers::importRecording(plan, dir.str("out")));
  // Centimetres, said by the user: 198 units are 1.98 m, no warning.
  importers::ImportOptions cm;
  cm.depthScale = 0.01;
  for (const auto& n : importers::planImport(src, cm).notes) EXPECT_EQ(n.rfind("warning:", 0), std::string::npos) << n;
  // Ordinary millimetre depth: none either.
  test::TempDir dir2;
  for (const auto& n : importers::planImport(generatedSequence(dir2)).notes) EXPECT_EQ(n.rfind("warning:", 0), std::string::npos) << n;
}

// Not run by default: the cost of reading every frame's headers at plan time, 500 frames of
// 640x480 depth and colour PNG. --gtest_also_run_disabled_tests to measure.
TEST(ImportBadInput, DISABLED_MeasureHeaderScan) {
  test::TempDir dir;
  fs::create_directories(dir.str("src/depth"));
  fs::create_directories(dir.str("src/color"));
  const cv::Mat mm(480, 640, CV_16UC1, cv::Scalar(1500)), colour(480, 640, CV_8UC3, cv::Scalar(10, 20, 30));
  std::vector<std::string> files;
  for (int i = 0; i < 500; ++i) {
    char n[16];
    std::snprintf(n, sizeof n, "%05d.png", i);
    files.push_back(dir.str(std::string("src/depth/") + n));
    files.push_back(dir.str(std::string("src/color/") + n));
    cv::imwrite(files[files.size() - 2], mm);
    cv::imwrite(files.back(), colour);
  }
  for (int run = 0; run < 3; ++run) {
    auto t0 = std::chrono::steady_clock::now();
    for (const auto& f : files) (void)io::readImageSize(f);
    const double headers = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    t0 = std::chrono::steady_clock::now();
    (void)importers::planImport(dir.str("src"));
    const double plan = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::printf("500 frames: 1000 headers %.1f ms, the whole plan %.1f ms\n", headers, plan);
  }
}

TEST(ImportBadInput, TumTimestampsOutOfOrderNameTheLine) {
  test::TempDir dir;
  writeText(dir.str("depth.txt"), "1.000 depth/0.png\n0.900 depth/1.png\n");
  writeText(dir.str("rgb.txt"), "1.000 rgb/0.png\n");
  const std::string msg = expectThrow<BadInputError>([&] { importers::planImport(dir.str()); });
  EXPECT_NE(msg.find("depth.txt:2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("back in time"), std::string::npos) << msg;
}

TEST(ImportBadInput, FolderWithNoRecognisableFormat) {
  test::TempDir dir;
  writeText(dir.str("notes.txt"), "hello\n");
  const std::string msg = expectThrow<UnsupportedFormatError>([&] { importers::planImport(dir.str()); });
  EXPECT_NE(msg.find("no recognisable recording"), std::string::npos) << msg;
  EXPECT_NE(msg.find(dir.str()), std::string::npos) << msg;
}

TEST(ImportBadInput, MissingListedFileIsNamed) {
  test::TempDir dir;
  writeText(dir.str("depth.txt"), "1.000 depth/0.png\n");
  writeText(dir.str("rgb.txt"), "1.000 rgb/0.png\n");
  const std::string msg = expectThrow<FileNotFoundError>([&] { importers::planImport(dir.str()); });
  EXPECT_NE(msg.find("depth/0.png"), std::string::npos) << msg;
}

// A PCD cut short and one whose header lies about its point count: a binary cloud written
// here, and PCL's binary_compressed pcl_testdata/milk_cartoon_all_small_clorox.pcd when present.
void expectTruncatedAndLyingPcdRefused(const std::string& pcd, const test::TempDir& dir) {
  const std::string cut = dir.str("cut/cloud.pcd");
  copyFile(pcd, cut);
  fs::resize_file(cut, fs::file_size(cut) - 5000);
  std::string msg = expectThrow<BadInputError>([&] { importers::planImport(cut); });
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
  EXPECT_NE(msg.find("cloud.pcd"), std::string::npos) << msg;

  std::string bytes = test::fileBytes(pcd);
  const size_t at = bytes.find("POINTS 307200");
  ASSERT_NE(at, std::string::npos);
  bytes.replace(at, 13, "POINTS 407200");
  const std::string liar = dir.str("liar/cloud.pcd");
  fs::create_directories(fs::path(liar).parent_path());
  std::ofstream(liar, std::ios::binary) << bytes;
  msg = expectThrow<BadInputError>([&] { importers::planImport(liar); });
  EXPECT_NE(msg.find("POINTS 407200"), std::string::npos) << msg;
}

TEST(ImportBadInput, TruncatedPcdAndLyingHeader) {
  test::TempDir dir;
  {
    const CameraModel cam("tof", 640, 480, {525.0, 525.0, 319.5, 239.5});
    cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(1.2f));
    exporters::CloudFields f;
    f.points = geometry::backProject(depth, cam);
    exporters::writeCloud(dir.str("written.pcd"), f);
  }
  expectTruncatedAndLyingPcdRefused(dir.str("written.pcd"), dir);
  const std::string shared = test::sharedDataDir();
  const std::string milk = shared + "/pcl_testdata/milk_cartoon_all_small_clorox.pcd";
  if (!shared.empty() && fs::exists(milk)) {
    test::TempDir dir2;
    expectTruncatedAndLyingPcdRefused(milk, dir2);
  }
}

TEST(ImportBadInput, UnwritableTargetFailsBeforeAnyWork) {
  test::TempDir src, dir;
  const importers::ImportPlan plan = importers::planImport(generatedSequence(src));
  writeText(dir.str("blocker"), "a file where the output's parent folder should be\n");
  EXPECT_THROW(importers::importRecording(plan, dir.str("blocker/out")), WriteError);
  EXPECT_EQ(test::listFiles(dir.path()).size(), 1u);
}

TEST(ImportBadInput, CancelLeavesNothingBehind) {
  test::TempDir src, dir;
  const importers::ImportPlan plan = importers::planImport(generatedSequence(src, 5));
  CancelToken cancel;
  JobControl job{[&](long done, long, const std::string&) {
                   if (done == 2) cancel.cancel();
                 },
                 &cancel};
  EXPECT_THROW(importers::importRecording(plan, dir.str("out"), false, job), CancelledError);
  EXPECT_TRUE(test::listFiles(dir.path()).empty());
}

}  // namespace
}  // namespace tof

namespace tof {
namespace {

// A SwissRanger-style export: distance along each ray (16-bit mm) of a wall at z = 1.5 m,
// amplitude and confidence images. With --radial the import gives z back everywhere.
TEST(Import, RadialDistanceImagesBecomeDepth) {
  test::TempDir dir;
  const CameraModel cam("tof", 176, 144, {220.0, 220.0, 87.5, 71.5});
  cv::Mat dist(144, 176, CV_16UC1), amp(144, 176, CV_16UC1, cv::Scalar(3000)), conf(144, 176, CV_16UC1, cv::Scalar(7));
  for (int v = 0; v < 144; ++v)
    for (int u = 0; u < 176; ++u)
      dist.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(std::lround(1500.0 * cam.ray(Eigen::Vector2d(u, v)).norm()));
  fs::create_directories(dir.str("sr/distance"));
  fs::create_directories(dir.str("sr/amplitude"));
  fs::create_directories(dir.str("sr/confidence"));
  for (int i = 0; i < 2; ++i) {
    const std::string n = std::to_string(i) + ".png";
    cv::imwrite(dir.str("sr/distance/" + n), dist);
    cv::imwrite(dir.str("sr/amplitude/" + n), amp);
    cv::imwrite(dir.str("sr/confidence/" + n), conf);
  }
  importers::ImportOptions o;
  o.depthPattern = "distance/*.png";
  o.intrinsics = cam.intrinsics();
  o.radialDistance = true;
  const importers::ImportPlan plan = importers::planImport(dir.str("sr"), o);
  EXPECT_TRUE(plan.info.hasAmplitude);
  EXPECT_TRUE(plan.info.hasConfidence);
  const io::Frame f = importers::loadImportedFrame(plan, 1);
  double worst = 0;
  for (int v = 0; v < 144; ++v)
    for (int u = 0; u < 176; ++u) worst = std::max(worst, std::abs(f.depth.at<float>(v, u) - 1.5));
  EXPECT_LT(worst, 0.0006);  // the mm rounding of the distance
  EXPECT_EQ(f.confidence.at<std::uint16_t>(10, 10), 7);
  o.radialDistance = false;  // read as z, the corners are 10 cm too far
  const io::Frame z = importers::loadImportedFrame(importers::planImport(dir.str("sr"), o), 0);
  EXPECT_GT(z.depth.at<float>(0, 0), 1.58);
}

}  // namespace
}  // namespace tof
