// Importing real recordings from ../shared/data (each test names the files it uses), and the
// bad input an import must refuse without leaving anything behind.
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <gtest/gtest.h>
#include <half.h>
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
#include "core/importers/detail/mat_v5.h"
#include "core/importers/detail/pcd_frames.h"
#include "core/importers/import_plan.h"
#include "core/io/exr_depth.h"
#include "core/io/image_io.h"
#include "core/io/recording.h"
#include "core/registration/registration.h"
#include "tests/support/test_support.h"

namespace fs = std::filesystem;

namespace tof {
namespace {

struct DepthStats {
  double min = 0, median = 0, max = 0, validFraction = 0;
};

DepthStats stats(const cv::Mat& depth) {
  std::vector<float> v;
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x)
      if (std::isfinite(depth.at<float>(y, x))) v.push_back(depth.at<float>(y, x));
  DepthStats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.min = v.front();
  s.max = v.back();
  s.median = v[v.size() / 2];
  s.validFraction = static_cast<double>(v.size()) / depth.total();
  return s;
}

void copyFile(const std::string& from, const std::string& to) {
  fs::create_directories(fs::path(to).parent_path());
  fs::copy_file(from, to, fs::copy_options::overwrite_existing);
}

void writeText(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path) << text;
}

// ---------------------------------------------------------------- PCL's Kinect frames

// pcl_testdata/grabber_sequences: tiff/*_depth.tiff (mm) + pclzf/*.xml intrinsics must give
// PCL's own clouds pcd/*.pcd (PCL's test_grabbers.cpp asserts EXPECT_FLOAT_EQ; the data's
// README measured 1.5e-7 m).
TEST(Import, PclKinectTiffsGiveThePointsOfPclsClouds) {
  std::string tiffs, xml, pcdDir;
  TOF_REQUIRE_SHARED_DATA("pcl_testdata/grabber_sequences/tiff", tiffs);
  TOF_REQUIRE_SHARED_DATA("pcl_testdata/grabber_sequences/pclzf/frame_20121214T142255.814212.xml", xml);
  TOF_REQUIRE_SHARED_DATA("pcl_testdata/grabber_sequences/pcd", pcdDir);
  ImportOptions o;
  o.depthPattern = "*_depth.tiff";
  o.colourPattern = "*_rgb.tiff";
  o.intrinsicsFile = xml;
  const ImportPlan plan = planImport(tiffs, o);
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
    const Frame f = loadImportedFrame(plan, i);
    const cv::Mat points = backProject(f.depth, plan.info.rig.tof);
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
  const ImportPlan plan = planImport(pcdDir);
  EXPECT_EQ(plan.format, "pcd");
  ASSERT_EQ(plan.frames.size(), 3u);
  const Intrinsics k = plan.info.rig.tof.intrinsics();
  EXPECT_NEAR(k.fx, 525.0, 1e-3);
  EXPECT_NEAR(k.fy, 525.0, 1e-3);
  EXPECT_NEAR(k.cx, 320.0, 1e-3);
  EXPECT_NEAR(k.cy, 240.0, 1e-3);
  ASSERT_EQ(plan.info.rig.colour.size(), 1u);  // XYZRGBA: colour on the depth grid
  const Frame f = loadImportedFrame(plan, 0);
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
  const ImportPlan plan = planImport(folder);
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
  const Frame f = loadImportedFrame(plan, 0);
  ASSERT_FALSE(f.amplitude.empty());  // IR = active brightness = the ToF amplitude
  EXPECT_EQ(f.amplitude.size(), cv::Size(640, 576));
  const DepthStats s = stats(f.depth);
  EXPECT_NEAR(s.validFraction, 0.765, 0.005);
  EXPECT_NEAR(s.median, 1.491, 0.002);
  EXPECT_NEAR(s.max, 3.690, 0.001);

  // Imported into format v1 and read back: the same frame, the same rig.
  test::TempDir dir;
  importRecording(plan, dir.str("azure"));
  const RecordingReader r(dir.str("azure"));
  ASSERT_EQ(r.frameCount(), 1);
  EXPECT_TRUE(r.info().hasAmplitude);
  EXPECT_NEAR(r.rig().colour[0].colourFromTof.translation().x(), -0.032083, 1e-6);
  const Frame back = r.readFrame(0);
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
  const ImportPlan plan = planImport(mkv);
  EXPECT_EQ(plan.format, "azure-mkv");
  ASSERT_EQ(plan.frames.size(), 1u);
  EXPECT_EQ(plan.frames[0].tofTimestampNs, 463945000);  // pts 0.463945 s
  EXPECT_NE(plan.intrinsicsSource.find("attachment"), std::string::npos) << plan.intrinsicsSource;
  const ImportPlan folder = planImport(data);  // derived_frames/ with the separate calibration.json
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
  const Frame f = loadImportedFrame(plan, 0);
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
  ImportPlan wrong = plan;
  wrong.frames[0].tofTimestampNs += 1000000;
  try {
    loadImportedFrame(wrong, 0);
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
      const ImportPlan p = planImport(bad);
      importRecording(p, dir.str("out"));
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
  const ImportPlan plan = planImport(dir.str());
  EXPECT_EQ(plan.format, "tum");
  EXPECT_EQ(plan.frames.size(), 5u);
  ASSERT_FALSE(plan.notes.empty());
  EXPECT_NE(plan.notes[0].find("1 of 6 depth"), std::string::npos) << plan.notes[0];
  EXPECT_EQ(plan.frames[0].colourTimestampNs - plan.frames[0].tofTimestampNs, -4000000);
  ImportOptions wide;
  wide.maxTimeGapS = 0.040;
  EXPECT_EQ(planImport(dir.str(), wide).frames.size(), 6u);
  const DepthStats s = stats(loadImportedFrame(plan, 0).depth);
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
  ImportOptions o;
  o.format = "nyu";
  o.depthPattern = "NYU_depth.pgm";
  o.colourPattern = "NYU_color.ppm";
  const ImportPlan plan = planImport(folder, o);
  const Frame f = loadImportedFrame(plan, 0);
  const DepthStats s = stats(f.depth);
  EXPECT_NEAR(s.min, 1.39, 0.01);
  EXPECT_NEAR(s.max, 6.69, 0.01);
  EXPECT_NEAR(s.median, 3.27, 0.01);
  EXPECT_NEAR(s.validFraction, 0.928, 0.001);
  EXPECT_FALSE(plan.colourRegisteredToDepth);
  EXPECT_NEAR(plan.info.rig.tof.intrinsics().fx, 582.62, 0.01);

  // The toolbox's pose (its R, t inverted into x_colour = T x_depth) must put depth edges on
  // colour edges better than the identity or the toolbox's R, t taken literally.
  const cv::Mat points = backProject(f.depth, plan.info.rig.tof);
  cv::Mat grey, edges, distance;
  cv::cvtColor(f.colour[0], grey, cv::COLOR_BGR2GRAY);
  cv::Canny(grey, edges, 50, 150);
  cv::distanceTransform(255 - edges, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  auto chamfer = [&](const ColourCamera& cam) {
    const cv::Mat e = depthEdgesOnColour(points, plan.info.rig.tof, cam, 0.1);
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
  ImportOptions o;
  o.format = "sun";
  o.depthPattern = "SUN_depth.png";
  o.colourPattern = "SUN_color.jpg";
  const DepthStats s = stats(loadImportedFrame(planImport(folder, o), 0).depth);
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
  const ImportPlan plan = planImport(folder);
  ASSERT_EQ(plan.frames.size(), 5u);
  EXPECT_EQ(fs::path(plan.frames[3].colour).filename(), "00003.jpg");
  double lo = 1e9, hi = 0;
  for (int i = 0; i < 5; ++i) {
    const DepthStats s = stats(loadImportedFrame(plan, i).depth);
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
  const ImportPlan plan = planImport(folder);
  EXPECT_EQ(plan.format, "washington");
  ASSERT_EQ(plan.frames.size(), 2u);
  ASSERT_TRUE(plan.info.hasGroundTruth);
  const auto apple = plan.info.classes.idOf("apple"), background = plan.info.classes.idOf("background");
  ASSERT_TRUE(apple && background);
  EXPECT_NEAR(plan.info.rig.tof.intrinsics().fx, 570.3, 1e-9);
  for (int i = 0; i < 2; ++i) {
    const Frame f = loadImportedFrame(plan, i);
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
    const ImportPlan plan = planImport(folder);
    EXPECT_EQ(plan.format, "washington");
    ASSERT_EQ(plan.frames.size(), 2u);
    EXPECT_NEAR(plan.info.rig.tof.intrinsics().fx, 570.3, 1e-9);
    EXPECT_NEAR(loadImportedFrame(plan, 1).depth.at<float>(240, 320), 1.202f, 1e-6);
    const ImportPlan slash = planImport(folder + "/");
    EXPECT_EQ(slash.format, "washington");
  }
  // Depth files that do not follow NAME_K_depth.png stay a generic image folder.
  const std::filesystem::path other = dir.path() / "shots";
  std::filesystem::create_directories(other);
  cv::imwrite((other / "a_depth.png").string(), cv::Mat(480, 640, CV_16U, cv::Scalar(1000)));
  cv::imwrite((other / "a.png").string(), cv::Mat(480, 640, CV_8UC3, cv::Scalar(0)));
  EXPECT_EQ(planImport(other.string()).format, "images");
}

// A class file names label values; values it marks "unlabelled" become 0.
TEST(Import, LabelImagesMapValuesThroughAClassFile) {
  std::string folder;
  TOF_REQUIRE_SHARED_DATA("washington_rgbd_samples/rgbd-uncropped-dataset/apple/apple_1", folder);
  test::TempDir dir;
  writeText(dir.str("classes.txt"), "# value name\n0 unlabelled\n1 fruit\n");
  ImportOptions o;
  o.classFile = dir.str("classes.txt");
  const ImportPlan plan = planImport(folder, o);
  ASSERT_EQ(plan.info.classes.size(), 1u);
  const Frame f = loadImportedFrame(plan, 0);
  EXPECT_EQ(cv::countNonZero(f.groundTruth == 1), cv::countNonZero(cv::imread(plan.frames[0].labels, cv::IMREAD_GRAYSCALE)));
  writeText(dir.str("missing.txt"), "1 fruit\n");
  o.classFile = dir.str("missing.txt");
  const ImportPlan bad = planImport(folder, o);
  try {
    loadImportedFrame(bad, 0);
    FAIL() << "label value 0 has no class";
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find("label value 0"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------- bad input

// The bad-input tests break a small generated image-sequence folder (no shared data needed):
// src/depth/0000N.png (16-bit mm, a slanted wall with a box) and src/color/0000N.png.
std::string generatedSequence(const test::TempDir& dir, int frames = 3) {
  fs::create_directories(dir.str("src/depth"));
  fs::create_directories(dir.str("src/color"));
  for (int i = 0; i < frames; ++i) {
    cv::Mat mm(120, 160, CV_16UC1), colour(120, 160, CV_8UC3);
    for (int v = 0; v < mm.rows; ++v)
      for (int u = 0; u < mm.cols; ++u) {
        const bool box = std::abs(u - 60 - 10 * i) < 20 && std::abs(v - 60) < 25;
        mm.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(box ? 900 : 1500 + 3 * u);
        colour.at<cv::Vec3b>(v, u) = box ? cv::Vec3b(20, 30, 200) : cv::Vec3b(static_cast<uchar>(u), 120, static_cast<uchar>(v));
      }
    char n[16];
    std::snprintf(n, sizeof n, "%05d.png", i);
    cv::imwrite(dir.str(std::string("src/depth/") + n), mm);
    cv::imwrite(dir.str(std::string("src/color/") + n), colour);
  }
  return dir.str("src");
}

template <class E>
std::string expectThrow(const std::function<void()>& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an exception";
  return {};
}

TEST(ImportBadInput, TruncatedDepthPngNamesTheFileAndWritesNothing) {
  test::TempDir dir;
  const std::string src = generatedSequence(dir);
  const std::string victim = src + "/depth/00002.png";
  fs::resize_file(victim, fs::file_size(victim) / 2);
  const ImportPlan plan = planImport(src);  // the plan reads only the first frame
  const std::string msg = expectThrow<BadInputError>([&] { importRecording(plan, dir.str("out")); });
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
  const std::string msg = expectThrow<BadInputError>([&] { planImport(src); });
  for (const char* needle : {"depth/00001.png", "frame 00001's depth image is 80x60", "depth/00000.png", "160x120",
                             "mismatched image sizes"})
    EXPECT_NE(msg.find(needle), std::string::npos) << needle << " not in: " << msg;
  // and a colour image of another size, last of five frames
  test::TempDir dir2;
  const std::string src2 = generatedSequence(dir2, 5);
  cv::imwrite(src2 + "/color/00004.png", cv::Mat(240, 320, CV_8UC3, cv::Scalar(1, 2, 3)));
  const std::string msg2 = expectThrow<BadInputError>([&] { planImport(src2); });
  for (const char* needle : {"color/00004.png", "colour image is 320x240", "color/00000.png", "160x120"})
    EXPECT_NE(msg2.find(needle), std::string::npos) << needle << " not in: " << msg2;
  EXPECT_EQ(test::listFiles(dir2.path()).size(), 10u);  // nothing written
}

TEST(ImportBadInput, IntrinsicsForAnotherImageSizeAreRefusedNamingBothFiles) {
  test::TempDir dir;
  const std::string src = generatedSequence(dir);
  writeText(src + "/intrinsics.json",
            R"({"width": 640, "height": 480, "intrinsic_matrix": [525, 0, 0, 0, 525, 0, 319.5, 239.5, 1]})");
  const std::string msg = expectThrow<BadInputError>([&] { planImport(src); });
  for (const char* needle : {"intrinsics.json", "640x480", "160x120", "depth/00000.png"})
    EXPECT_NE(msg.find(needle), std::string::npos) << needle << " not in: " << msg;
  // A ToF Workbench calibration with a colour camera of another size than the colour images.
  Rig rig;
  rig.name = "r";
  rig.tof = CameraModel("tof", 160, 120, {130, 130, 79.5, 59.5});
  rig.colour = {ColourCamera{CameraModel("colour", 320, 240, {260, 260, 159.5, 119.5}), Eigen::Isometry3d::Identity()}};
  writeRig(rig, dir.str("rig.json"));
  ImportOptions o;
  o.intrinsicsFile = dir.str("rig.json");
  const std::string msg2 = expectThrow<BadInputError>([&] { planImport(src, o); });
  for (const char* needle : {"rig.json", "colour intrinsics are for 320x240", "160x120", "color/00000.png"})
    EXPECT_NE(msg2.find(needle), std::string::npos) << needle << " not in: " << msg2;
}

// The first frame's PNG with its header patched to say width x height (its pixels unchanged).
void claimSize(const std::string& png, std::uint32_t width, std::uint32_t height) {
  std::string bytes = test::fileBytes(png);
  for (int b = 0; b < 4; ++b) {
    bytes[static_cast<size_t>(16 + b)] = static_cast<char>((width >> (24 - 8 * b)) & 0xff);
    bytes[static_cast<size_t>(20 + b)] = static_cast<char>((height >> (24 - 8 * b)) & 0xff);
  }
  std::ofstream(png, std::ios::binary | std::ios::trunc) << bytes;
}

TEST(ImportBadInput, FramesLargerThanAnyReadAreRefusedFromTheHeaderBeforeDecoding) {
  // The decoder would call these files corrupt; the bound's message shows the header decided.
  test::TempDir dir;
  const std::string src = generatedSequence(dir);
  claimSize(src + "/depth/00000.png", 8192, 8192);
  std::string msg = expectThrow<BadInputError>([&] { planImport(src); });
  for (const char* needle : {"depth/00000.png", "depth image is 8192x8192", "4096x4096"})
    EXPECT_NE(msg.find(needle), std::string::npos) << needle << " not in: " << msg;
  test::TempDir dir2;
  const std::string src2 = generatedSequence(dir2);
  claimSize(src2 + "/color/00000.png", 8192, 8192);
  msg = expectThrow<BadInputError>([&] { planImport(src2); });
  for (const char* needle : {"color/00000.png", "colour image is 8192x8192", "8192x6144"})
    EXPECT_NE(msg.find(needle), std::string::npos) << needle << " not in: " << msg;
  // 4096x3072 colour (Azure Kinect's largest) is within the bound: refused for another reason
  // (the other frames' colour is 160x120), not the bound.
  claimSize(src2 + "/color/00000.png", 4096, 3072);
  msg = expectThrow<BadInputError>([&] { planImport(src2); });
  EXPECT_EQ(msg.find("8192x6144"), std::string::npos) << msg;
  EXPECT_EQ(test::listFiles(dir2.path()).size(), 6u);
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
  const ImportPlan plan = planImport(src);
  std::string warning;
  for (const auto& n : plan.notes)
    if (n.rfind("warning:", 0) == 0) warning = n;
  for (const char* needle : {"depth/00000.png", "exceeds 255", "first 3 frames", "largest is 198", "8-bit depth saved as 16-bit"})
    EXPECT_NE(warning.find(needle), std::string::npos) << needle << " not in: " << warning;
  EXPECT_NE(describePlan(plan).find("warning:"), std::string::npos);  // what tofcli import prints before importing
  // A warning, not a refusal: near-range data imports.
  EXPECT_NO_THROW(importRecording(plan, dir.str("out")));
  // Centimetres, said by the user: 198 units are 1.98 m, no warning.
  ImportOptions cm;
  cm.depthScale = 0.01;
  for (const auto& n : planImport(src, cm).notes) EXPECT_EQ(n.rfind("warning:", 0), std::string::npos) << n;
  // Ordinary millimetre depth: none either.
  test::TempDir dir2;
  for (const auto& n : planImport(generatedSequence(dir2)).notes) EXPECT_EQ(n.rfind("warning:", 0), std::string::npos) << n;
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
    for (const auto& f : files) (void)readImageSize(f);
    const double headers = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    t0 = std::chrono::steady_clock::now();
    (void)planImport(dir.str("src"));
    const double plan = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::printf("500 frames: 1000 headers %.1f ms, the whole plan %.1f ms\n", headers, plan);
  }
}

TEST(ImportBadInput, TumTimestampsOutOfOrderNameTheLine) {
  test::TempDir dir;
  writeText(dir.str("depth.txt"), "1.000 depth/0.png\n0.900 depth/1.png\n");
  writeText(dir.str("rgb.txt"), "1.000 rgb/0.png\n");
  const std::string msg = expectThrow<BadInputError>([&] { planImport(dir.str()); });
  EXPECT_NE(msg.find("depth.txt:2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("back in time"), std::string::npos) << msg;
}

TEST(ImportBadInput, FolderWithNoRecognisableFormat) {
  test::TempDir dir;
  writeText(dir.str("notes.txt"), "hello\n");
  const std::string msg = expectThrow<UnsupportedFormatError>([&] { planImport(dir.str()); });
  EXPECT_NE(msg.find("no recognisable recording"), std::string::npos) << msg;
  EXPECT_NE(msg.find(dir.str()), std::string::npos) << msg;
}

TEST(ImportBadInput, MissingListedFileIsNamed) {
  test::TempDir dir;
  writeText(dir.str("depth.txt"), "1.000 depth/0.png\n");
  writeText(dir.str("rgb.txt"), "1.000 rgb/0.png\n");
  const std::string msg = expectThrow<FileNotFoundError>([&] { planImport(dir.str()); });
  EXPECT_NE(msg.find("depth/0.png"), std::string::npos) << msg;
}

// A PCD cut short and one whose header lies about its point count: a binary cloud written
// here, and PCL's binary_compressed pcl_testdata/milk_cartoon_all_small_clorox.pcd when present.
void expectTruncatedAndLyingPcdRefused(const std::string& pcd, const test::TempDir& dir) {
  const std::string cut = dir.str("cut/cloud.pcd");
  copyFile(pcd, cut);
  fs::resize_file(cut, fs::file_size(cut) - 5000);
  std::string msg = expectThrow<BadInputError>([&] { planImport(cut); });
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
  EXPECT_NE(msg.find("cloud.pcd"), std::string::npos) << msg;

  std::string bytes = test::fileBytes(pcd);
  const size_t at = bytes.find("POINTS 307200");
  ASSERT_NE(at, std::string::npos);
  bytes.replace(at, 13, "POINTS 407200");
  const std::string liar = dir.str("liar/cloud.pcd");
  fs::create_directories(fs::path(liar).parent_path());
  std::ofstream(liar, std::ios::binary) << bytes;
  msg = expectThrow<BadInputError>([&] { planImport(liar); });
  EXPECT_NE(msg.find("POINTS 407200"), std::string::npos) << msg;
}

TEST(ImportBadInput, TruncatedPcdAndLyingHeader) {
  test::TempDir dir;
  {
    const CameraModel cam("tof", 640, 480, {525.0, 525.0, 319.5, 239.5});
    cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(1.2f));
    CloudFields f;
    f.points = backProject(depth, cam);
    writeCloud(dir.str("written.pcd"), f);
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
  const ImportPlan plan = planImport(generatedSequence(src));
  writeText(dir.str("blocker"), "a file where the output's parent folder should be\n");
  EXPECT_THROW(importRecording(plan, dir.str("blocker/out")), WriteError);
  EXPECT_EQ(test::listFiles(dir.path()).size(), 1u);
}

TEST(ImportBadInput, CancelLeavesNothingBehind) {
  test::TempDir src, dir;
  const ImportPlan plan = planImport(generatedSequence(src, 5));
  CancelToken cancel;
  JobControl job{[&](long done, long, const std::string&) {
                   if (done == 2) cancel.cancel();
                 },
                 &cancel};
  EXPECT_THROW(importRecording(plan, dir.str("out"), false, job), CancelledError);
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
  ImportOptions o;
  o.depthPattern = "distance/*.png";
  o.intrinsics = cam.intrinsics();
  o.radialDistance = true;
  const ImportPlan plan = planImport(dir.str("sr"), o);
  EXPECT_TRUE(plan.info.hasAmplitude);
  EXPECT_TRUE(plan.info.hasConfidence);
  const Frame f = loadImportedFrame(plan, 1);
  double worst = 0;
  for (int v = 0; v < 144; ++v)
    for (int u = 0; u < 176; ++u) worst = std::max(worst, std::abs(f.depth.at<float>(v, u) - 1.5));
  EXPECT_LT(worst, 0.0006);  // the mm rounding of the distance
  EXPECT_EQ(f.confidence.at<std::uint16_t>(10, 10), 7);
  o.radialDistance = false;  // read as z, the corners are 10 cm too far
  const Frame z = loadImportedFrame(planImport(dir.str("sr"), o), 0);
  EXPECT_GT(z.depth.at<float>(0, 0), 1.58);
}

}  // namespace
}  // namespace tof

// ------------------------------------------------ conventions users have (issue 18, item 2)
//
// YCB-Video names with their MATLAB -meta.mat, .npy depth, amplitude and label arrays, OpenEXR
// depth and JSON intrinsics: each on files made here the way the tools that write them do
// (numpy.save, scipy.io.savemat / MATLAB, OpenEXR as ClearGrasp and Blender use it), and on the
// real files in ../shared/data where there are some.

namespace tof {
namespace {

// ---- .npy as numpy.save writes it (format 1.0, header padded to 64 bytes)

std::string npyBytes(const std::string& descr, const std::string& shape, const std::string& data) {
  std::string h = "{'descr': '" + descr + "', 'fortran_order': False, 'shape': " + shape + ", }";
  h.append(64 - (10 + h.size() + 1) % 64, ' ');
  h.push_back('\n');
  std::string out("\x93NUMPY\x01\x00", 8);
  out.push_back(static_cast<char>(h.size() & 0xff));
  out.push_back(static_cast<char>(h.size() >> 8));
  return out + h + data;
}

void writeBytes(const std::string& path, const std::string& bytes) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path, std::ios::binary) << bytes;
}

template <class T>
void writeNpyAsNumpy(const std::string& path, const cv::Mat& m, const std::string& descr, bool withChannelAxis) {
  fs::create_directories(fs::path(path).parent_path());
  const std::string shape =
      "(" + std::to_string(m.rows) + ", " + std::to_string(m.cols) + (withChannelAxis ? ", 1)" : ")");
  const cv::Mat c = m.clone();
  std::ofstream(path, std::ios::binary) << npyBytes(
      descr, shape, std::string(reinterpret_cast<const char*>(c.data), c.total() * sizeof(T)));
}

// ---- MATLAB level 5 .mat, element by element as scipy.io.savemat (scipy 1.10) writes it

namespace mat {

struct Writer {
  bool bigEndian = false;
  std::string u32(std::uint32_t v) const {
    std::string s(reinterpret_cast<const char*>(&v), 4);
    if (bigEndian) std::reverse(s.begin(), s.end());
    return s;
  }
  // A data element; up to 4 bytes in the small format, as scipy's write_element does.
  std::string element(std::uint32_t type, const std::string& data) const {
    if (data.size() <= 4 && !data.empty())
      return u32(type | static_cast<std::uint32_t>(data.size() << 16)) + data + std::string(4 - data.size(), '\0');
    return u32(type) + u32(static_cast<std::uint32_t>(data.size())) + data +
           std::string((8 - data.size() % 8) % 8, '\0');
  }
  template <class T>
  std::string values(const std::vector<T>& v) const {
    std::string s;
    for (const T& x : v) {
      std::string b(reinterpret_cast<const char*>(&x), sizeof(T));
      if (bigEndian) std::reverse(b.begin(), b.end());
      s += b;
    }
    return s;
  }
  // miMATRIX: array flags (class), dimensions, name, real part (column-major).
  std::string matrix(const std::string& name, const std::vector<std::int32_t>& dims, std::uint32_t cls,
                     std::uint32_t type, const std::string& data) const {
    const std::string body =
        element(6, u32(cls) + u32(0)) + element(5, values(dims)) + element(1, name) + element(type, data);
    return u32(14) + u32(static_cast<std::uint32_t>(body.size())) + body;
  }
  std::string doubles(const std::string& name, const std::vector<std::int32_t>& dims,
                      const std::vector<double>& v) const {
    return matrix(name, dims, 6, 9, values(v));
  }
  // do_compression=True (and MATLAB's -v7 default): each variable zlib-compressed, unpadded.
  std::string compressed(const std::string& element) const {
    uLongf n = compressBound(static_cast<uLong>(element.size()));
    std::string out(n, '\0');
    compress2(reinterpret_cast<Bytef*>(&out[0]), &n, reinterpret_cast<const Bytef*>(element.data()),
              static_cast<uLong>(element.size()), Z_DEFAULT_COMPRESSION);
    out.resize(n);
    return u32(15) + u32(static_cast<std::uint32_t>(n)) + out;
  }
  std::string header(
      const std::string& text = "MATLAB 5.0 MAT-file Platform: posix, Created on: Wed Dec 16 17:57:53 2026") const {
    std::string h = text;
    h.resize(116, '\0');
    h += std::string(8, '\0');  // subsystem data offset
    h += bigEndian ? std::string("\x01\x00MI", 4) : std::string("\x00\x01IM", 4);
    return h;
  }
};

std::string fromHex(const char* hex) {
  std::string out;
  for (const char* p = hex; p[0] && p[1]; p += 2)
    out.push_back(static_cast<char>(std::stoi(std::string(p, 2), nullptr, 16)));
  return out;
}

// scipy 1.10.1, numpy 1.24.2 (Debian 12): everything after the 128-byte header of
//   scipy.io.savemat(f, {'factor_depth': np.array([[10000.0]]), 'intrinsic_matrix': K,
//                        'cls_indexes': np.array([[1.0], [4.0]]), 'i': np.int32(7)})
// with K = [[1066.778, 0, 312.9869], [0, 1067.487, 241.3109], [0, 0, 1]] (YCB-Video's camera), and
// the same with do_compression=True.
const char* kScipyBody =
    "0e000000480000000600000008000000060000000000000005000000080000000100000001000000010000000c00000066616374"
    "6f725f6465707468000000000900000008000000000000000088c3400e0000008800000006000000080000000600000000000000"
    "050000000800000003000000030000000100000010000000696e7472696e7369635f6d61747269780900000048000000273108ac"
    "1cab90400000000000000000000000000000000000000000000000009cc420b0f2ad90400000000000000000c286a757ca8f7340"
    "728a8ee4f2296e40000000000000f03f0e0000005000000006000000080000000600000000000000050000000800000002000000"
    "01000000010000000b000000636c735f696e646578657300000000000900000010000000000000000000f03f0000000000001040"
    "0e0000003000000006000000080000000c0000000000000005000000080000000100000001000000010001006900000005000400"
    "07000000";
const char* kScipyCompressedBody =
    "0f00000032000000789ce3636060f000623620e680d220c00ae53322611e204e4b4c2ec92f8a4f492d28c900a9e384aa03838ec3"
    "0e00ab7307160f0000005a000000789ce3636060e800623620e680d220c00ae533433123100b0071665e4951665e7166727c6e22"
    "9055c10914f3006275438e3532ab273830e000738e286cf8b416217fa86d79f8a9fe6287a2aebe279f34f3a0e21fec01cb6a18e1"
    "0f00000038000000789ce36360600800623620e680d220c00ae53301312314730371724e717c665e4a6a456a31581d27100b30c0"
    "c0077b082de00000d8c806b80f00000025000000789ce36360603000623620e600621e06086085f219e1989121132ccec2c00ea4"
    "01187a00e3";

std::string hexBody(const char* hex) {
  std::string clean;
  for (const char* p = hex; *p; ++p)
    if (*p != ' ') clean.push_back(*p);
  return fromHex(clean.c_str());
}

const std::vector<double> kYcbK = {1066.778, 0, 0, 0, 1067.487, 0, 312.9869, 241.3109, 1};  // column-major

}  // namespace mat

TEST(ImportMatV5, ReadsWhatScipyWritesCompressedOrNot) {
  test::TempDir dir;
  const mat::Writer w;
  // The writer here makes scipy's bytes exactly, so the files made with it below are scipy's too.
  const std::string ours =
      w.doubles("factor_depth", {1, 1}, {10000.0}) + w.doubles("intrinsic_matrix", {3, 3}, mat::kYcbK) +
      w.doubles("cls_indexes", {2, 1}, {1.0, 4.0}) + w.matrix("i", {1, 1}, 12, 5, w.values<std::int32_t>({7}));
  ASSERT_EQ(ours, mat::hexBody(mat::kScipyBody));
  const std::string oursCompressed =
      w.compressed(w.doubles("factor_depth", {1, 1}, {10000.0})) +
      w.compressed(w.doubles("intrinsic_matrix", {3, 3}, mat::kYcbK)) +
      w.compressed(w.doubles("cls_indexes", {2, 1}, {1.0, 4.0})) +
      w.compressed(w.matrix("i", {1, 1}, 12, 5, w.values<std::int32_t>({7})));
  EXPECT_EQ(oursCompressed, mat::hexBody(mat::kScipyCompressedBody));  // the same zlib, level 6
  writeBytes(dir.str("u.mat"), w.header() + mat::hexBody(mat::kScipyBody));
  writeBytes(dir.str("c.mat"), w.header() + mat::hexBody(mat::kScipyCompressedBody));
  for (const char* f : {"u.mat", "c.mat"}) {
    SCOPED_TRACE(f);
    const auto a =
        importers::readMatArrays(dir.str(f), {"factor_depth", "intrinsic_matrix", "cls_indexes", "i", "absent"});
    ASSERT_EQ(a.size(), 4u);
    EXPECT_EQ(a.at("factor_depth").values, std::vector<double>{10000.0});
    const importers::MatArray& K = a.at("intrinsic_matrix");
    ASSERT_EQ(K.dims, (std::vector<long>{3, 3}));
    EXPECT_EQ(K.at(0, 0), 1066.778);
    EXPECT_EQ(K.at(0, 2), 312.9869);
    EXPECT_EQ(K.at(1, 2), 241.3109);
    EXPECT_EQ(K.at(1, 0), 0.0);
    EXPECT_EQ(a.at("cls_indexes").values, (std::vector<double>{1.0, 4.0}));
    EXPECT_EQ(a.at("i").values, std::vector<double>{7.0});  // int32, in the small element format
  }
}

// MATLAB stores a double array in a smaller integer type when its values fit (factor_depth
// 10000 as uint16), and may write big-endian files; variables not asked for (YCB-Video's
// vertmap, 480x640x3 single) are skipped without being read.
TEST(ImportMatV5, MatlabStorageBigEndianAndSkippedVariables) {
  test::TempDir dir;
  for (const bool big : {false, true}) {
    SCOPED_TRACE(big ? "big-endian" : "little-endian");
    mat::Writer w;
    w.bigEndian = big;
    std::vector<float> vertmap(480 * 640 * 3, 0.25f);
    const std::string file = w.header() + w.compressed(w.matrix("vertmap", {480, 640, 3}, 7, 7, w.values(vertmap))) +
                             w.compressed(w.matrix("factor_depth", {1, 1}, 6, 4, w.values<std::uint16_t>({10000}))) +
                             w.doubles("intrinsic_matrix", {3, 3}, mat::kYcbK);
    writeBytes(dir.str("m.mat"), file);
    const auto a = importers::readMatArrays(dir.str("m.mat"), {"factor_depth", "intrinsic_matrix"});
    EXPECT_EQ(a.at("factor_depth").values, std::vector<double>{10000.0});
    EXPECT_EQ(a.at("intrinsic_matrix").at(1, 1), 1067.487);
    EXPECT_EQ(importers::readMatArrays(dir.str("m.mat"), {"vertmap"}).at("vertmap").values[12345], 0.25);
  }
}

// Review finding 12: every variable's head was parsed, asked for or not, and a MATLAB object
// (opaque class: string, table, datetime) has no dimensions element, so one made the whole file
// "corrupt"; MatArray::at read outside its values.
TEST(ImportMatV5, MatlabObjectsNotAskedForArePassedOver) {
  test::TempDir dir;
  const mat::Writer w;
  // as MATLAB saves a string: array flags of class 17, the name, the class name, the object's data
  const std::string objectBody = w.element(6, w.u32(17) + w.u32(0)) + w.element(1, "label") + w.element(1, "string") +
                                 w.matrix("", {1, 1}, 13, 6, w.values<std::uint32_t>({3707764736u}));
  const std::string object = w.u32(14) + w.u32(static_cast<std::uint32_t>(objectBody.size())) + objectBody;
  const std::string K = w.doubles("intrinsic_matrix", {3, 3}, mat::kYcbK);
  writeBytes(dir.str("u.mat"), w.header() + object + K);
  writeBytes(dir.str("c.mat"), w.header() + w.compressed(object) + w.compressed(K));
  for (const char* f : {"u.mat", "c.mat"}) {
    SCOPED_TRACE(f);
    std::map<std::string, importers::MatArray> a;
    ASSERT_NO_THROW(a = importers::readMatArrays(dir.str(f), {"intrinsic_matrix"}));
    ASSERT_EQ(a.count("intrinsic_matrix"), 1u);
    EXPECT_EQ(a.at("intrinsic_matrix").at(0, 0), 1066.778);
    EXPECT_THROW(a.at("intrinsic_matrix").at(3, 0), InvalidArgumentError);
    EXPECT_THROW(a.at("intrinsic_matrix").at(0, 3), InvalidArgumentError);
    EXPECT_THROW(a.at("intrinsic_matrix").at(-1, 0), InvalidArgumentError);
    try {  // asked for, it is named for what it is
      importers::readMatArrays(dir.str(f), {"label", "intrinsic_matrix"});
      ADD_FAILURE() << "a MATLAB string read as a numeric array";
    } catch (const BadInputError& e) {
      EXPECT_NE(std::string(e.what()).find("variable label"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("MATLAB object"), std::string::npos) << e.what();
    }
  }
}

TEST(ImportMatV5, BrokenFilesAreNamed) {
  test::TempDir dir;
  const mat::Writer w;
  const std::string good = w.header() + w.compressed(w.doubles("intrinsic_matrix", {3, 3}, mat::kYcbK)) +
                           w.doubles("factor_depth", {1, 1}, {10000.0});
  writeBytes(dir.str("cut.mat"), good.substr(0, good.size() - 20));
  std::string msg = expectThrow<BadInputError>([&] { importers::readMatArrays(dir.str("cut.mat"), {"factor_depth"}); });
  EXPECT_NE(msg.find("cut.mat"), std::string::npos) << msg;
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;

  std::string bad = good;
  bad[128 + 8 + 10] ^= 0x5a;  // inside the zlib stream
  writeBytes(dir.str("corrupt.mat"), bad);
  msg = expectThrow<BadInputError>([&] { importers::readMatArrays(dir.str("corrupt.mat"), {"intrinsic_matrix"}); });
  EXPECT_NE(msg.find("corrupt.mat"), std::string::npos) << msg;

  writeBytes(
      dir.str("hdf5.mat"),
      w.header("MATLAB 7.3 MAT-file, Platform: GLNXA64, Created on: Mon Jan  1 00:00:00 2018 HDF5 schema 1.00 ."));
  msg = expectThrow<UnsupportedFormatError>([&] { importers::readMatArrays(dir.str("hdf5.mat"), {"factor_depth"}); });
  EXPECT_NE(msg.find("v7.3"), std::string::npos) << msg;

  writeBytes(dir.str("text.mat"), std::string(200, 'x'));
  EXPECT_THROW(importers::readMatArrays(dir.str("text.mat"), {"factor_depth"}), UnsupportedFormatError);

  // A struct (class 2) where a number was asked for: field name length 32, one field "a".
  const std::string structure = w.header() + w.matrix("factor_depth", {1, 1}, 2, 5, w.values<std::int32_t>({32}));
  writeBytes(dir.str("struct.mat"), structure);
  msg = expectThrow<BadInputError>([&] { importers::readMatArrays(dir.str("struct.mat"), {"factor_depth"}); });
  EXPECT_NE(msg.find("struct.mat"), std::string::npos) << msg;
  EXPECT_NE(msg.find("is a struct"), std::string::npos) << msg;
}

// ---- YCB-Video: data/0000/000001-color.png, -depth.png (uint16, value / factor_depth = m),
// -label.png (class indices), -meta.mat (compressed, as MATLAB saved the dataset's), -box.txt

std::string ycbFolder(const test::TempDir& dir, int frames, double lastFactorDepth = 10000) {
  const std::string src = dir.str("0000");
  fs::create_directories(src);
  const mat::Writer w;
  for (int i = 1; i <= frames; ++i) {
    char key[16];
    std::snprintf(key, sizeof key, "%06d", i);
    cv::Mat depth(48, 64, CV_16UC1), colour(48, 64, CV_8UC3, cv::Scalar(40, 80, 120)),
        label(48, 64, CV_8UC1, cv::Scalar(0));
    for (int v = 0; v < 48; ++v)
      for (int u = 0; u < 64; ++u) depth.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(8000 + 10 * u + i);
    depth.at<std::uint16_t>(0, 0) = 0;
    label(cv::Rect(10, 10, 8, 8)).setTo(1);
    label(cv::Rect(30, 20, 6, 6)).setTo(14);
    cv::imwrite(src + "/" + key + "-depth.png", depth);
    cv::imwrite(src + "/" + key + "-color.png", colour);
    cv::imwrite(src + "/" + key + "-label.png", label);
    writeText(src + "/" + key + "-box.txt", "002_master_chef_can 10 10 18 18\n");
    std::vector<float> vertmap(48 * 64 * 3, 0.01f);
    const double factor = i == frames ? lastFactorDepth : 10000;
    writeBytes(src + "/" + key + "-meta.mat",
               w.header() + w.compressed(w.doubles("cls_indexes", {2, 1}, {1, 14})) +
                   w.compressed(w.doubles("factor_depth", {1, 1}, {factor})) +
                   w.compressed(w.doubles("intrinsic_matrix", {3, 3}, mat::kYcbK)) +
                   w.compressed(w.doubles("poses", {3, 4, 2}, std::vector<double>(24, 0.5))) +
                   w.compressed(w.matrix("vertmap", {48, 64, 3}, 7, 7, w.values(vertmap))));
  }
  return src;
}

TEST(Import, YcbVideoNamesAndMetaMatNeedNoPatterns) {
  test::TempDir dir;
  const std::string src = ycbFolder(dir, 3);
  const ImportPlan plan = planImport(src);
  EXPECT_EQ(plan.format, "images");
  ASSERT_EQ(plan.frames.size(), 3u);
  EXPECT_EQ(fs::path(plan.frames[1].depth).filename().string(), "000002-depth.png");
  EXPECT_EQ(fs::path(plan.frames[1].colour).filename().string(), "000002-color.png");
  EXPECT_EQ(fs::path(plan.frames[1].labels).filename().string(), "000002-label.png");
  EXPECT_EQ(fs::path(plan.frames[1].meta).filename().string(), "000002-meta.mat");
  EXPECT_DOUBLE_EQ(plan.depth.metresPerUnit, 1e-4);  // 1 / factor_depth
  const Intrinsics k = plan.info.rig.tof.intrinsics();
  EXPECT_EQ(k.fx, 1066.778);
  EXPECT_EQ(k.fy, 1067.487);
  EXPECT_EQ(k.cx, 312.9869);
  EXPECT_EQ(k.cy, 241.3109);
  EXPECT_NE(plan.intrinsicsSource.find("000001-meta.mat"), std::string::npos) << plan.intrinsicsSource;
  ASSERT_TRUE(plan.info.hasGroundTruth);
  const auto c1 = plan.info.classes.idOf("class 1"), c14 = plan.info.classes.idOf("class 14");
  ASSERT_TRUE(c1 && c14);
  const Frame f = loadImportedFrame(plan, 1);
  EXPECT_FLOAT_EQ(f.depth.at<float>(5, 20), (8000 + 200 + 2) * 1e-4f);
  EXPECT_TRUE(std::isnan(f.depth.at<float>(0, 0)));
  EXPECT_EQ(f.groundTruth.at<std::uint16_t>(12, 12), *c1);
  EXPECT_EQ(f.groundTruth.at<std::uint16_t>(22, 32), *c14);
  EXPECT_EQ(f.groundTruth.at<std::uint16_t>(40, 60), kUnlabelled);
  ASSERT_EQ(f.colour.size(), 1u);
  importRecording(plan, dir.str("out"));
  EXPECT_EQ(RecordingReader(dir.str("out")).frameCount(), 3);
}

TEST(ImportBadInput, YcbMetaMatWithAnotherDepthScaleIsNamed) {
  test::TempDir dir;
  const std::string src = ycbFolder(dir, 3, 5000);
  const std::string msg = expectThrow<BadInputError>([&] { planImport(src); });
  EXPECT_NE(msg.find("000003-meta.mat"), std::string::npos) << msg;
  EXPECT_NE(msg.find("factor_depth"), std::string::npos) << msg;
}

TEST(ImportBadInput, MixedNamingConventionsAreRefusedNamingBothFiles) {
  test::TempDir dir;
  cv::Mat d(24, 32, CV_16UC1, cv::Scalar(1000));
  fs::create_directories(dir.str("src/depth"));
  cv::imwrite(dir.str("src/000001-depth.png"), d);
  cv::imwrite(dir.str("src/depth/000002.png"), d);
  const std::string msg = expectThrow<BadInputError>([&] { planImport(dir.str("src")); });
  EXPECT_NE(msg.find("mixed naming conventions"), std::string::npos) << msg;
  EXPECT_NE(msg.find("000001-depth.png"), std::string::npos) << msg;
  EXPECT_NE(msg.find("depth/000002.png"), std::string::npos) << msg;
  EXPECT_EQ(test::listFiles(dir.path()).size(), 2u);  // nothing written
  // Label images in two conventions too.
  test::TempDir dir2;
  const std::string src = generatedSequence(dir2, 2);
  cv::Mat l(120, 160, CV_8UC1, cv::Scalar(1));
  fs::create_directories(src + "/labels");
  cv::imwrite(src + "/labels/00000.png", l);
  cv::imwrite(src + "/00001_label.png", l);
  const std::string msg2 = expectThrow<BadInputError>([&] { planImport(src); });
  EXPECT_NE(msg2.find("label images named both"), std::string::npos) << msg2;
}

// ---- .npy depth, amplitude and labels, JSON intrinsics

TEST(Import, NpyDepthAmplitudeAndLabelArraysWithJsonIntrinsics) {
  test::TempDir dir;
  // Dex-Net style: depth_0.npy float32 H x W x 1 metres, ir_0.npy uint16, labels as int64
  // (numpy's default integer), intrinsics {"fx", "fy", "x_offset", "y_offset"}.
  const std::string a = dir.str("a");
  for (int i = 0; i < 2; ++i) {
    cv::Mat depth(30, 40, CV_32FC1, cv::Scalar(0.75f + 0.25f * i)), ir(30, 40, CV_16UC1, cv::Scalar(20000 + i));
    depth.at<float>(3, 4) = 0;
    std::vector<std::int64_t> labels(30 * 40, 0);
    labels[5 * 40 + 6] = 2;
    const std::string n = std::to_string(i);
    writeNpyAsNumpy<float>(a + "/depth_" + n + ".npy", depth, "<f4", true);
    writeNpyAsNumpy<std::uint16_t>(a + "/ir_" + n + ".npy", ir, "<u2", true);
    writeBytes(
        a + "/label_" + n + ".npy",
        npyBytes("<i8", "(30, 40)", std::string(reinterpret_cast<const char*>(labels.data()), labels.size() * 8)));
  }
  writeText(a + "/intrinsics.json",
            R"({"fx": 300.5, "fy": 301.5, "x_offset": 19.5, "y_offset": 14.5, "width": 40, "height": 30})");
  ImportOptions o;
  o.labelPattern = "label_*.npy";
  const ImportPlan plan = planImport(a, o);
  ASSERT_EQ(plan.frames.size(), 2u);
  EXPECT_TRUE(plan.info.hasAmplitude);
  EXPECT_EQ(plan.info.rig.tof.intrinsics().fx, 300.5);
  EXPECT_EQ(plan.info.rig.tof.intrinsics().cx, 19.5);
  EXPECT_EQ(plan.info.rig.tof.intrinsics().cy, 14.5);
  EXPECT_NE(plan.intrinsicsSource.find("x_offset"), std::string::npos) << plan.intrinsicsSource;
  const Frame f = loadImportedFrame(plan, 1);
  EXPECT_FLOAT_EQ(f.depth.at<float>(10, 10), 1.0f);
  EXPECT_TRUE(std::isnan(f.depth.at<float>(3, 4)));
  EXPECT_EQ(f.amplitude.at<std::uint16_t>(10, 10), 20001);
  EXPECT_EQ(f.groundTruth.at<std::uint16_t>(5, 6), *plan.info.classes.idOf("class 2"));

  // depth/*.npy uint16 millimetres H x W, labels/*.npy uint8, intrinsics {"fx", "fy", "cx", "cy"}.
  const std::string b = dir.str("b");
  cv::Mat mm(30, 40, CV_16UC1, cv::Scalar(1234)), lab(30, 40, CV_8UC1, cv::Scalar(3));
  writeNpyAsNumpy<std::uint16_t>(b + "/depth/00000.npy", mm, "<u2", false);
  writeNpyAsNumpy<std::uint8_t>(b + "/labels/00000.npy", lab, "|u1", false);
  writeText(b + "/intrinsics.json", R"({"fx": 310, "fy": 311, "cx": 20, "cy": 15})");
  const ImportPlan pb = planImport(b);
  EXPECT_EQ(pb.info.rig.tof.intrinsics().fy, 311.0);
  EXPECT_NE(pb.intrinsicsSource.find("cx, cy"), std::string::npos) << pb.intrinsicsSource;
  const Frame fb = loadImportedFrame(pb, 0);
  EXPECT_FLOAT_EQ(fb.depth.at<float>(0, 0), 1.234f);

  // The same frame with a flat YAML camera file as ClearGrasp writes it (comments, xres / yres).
  fs::remove(b + "/intrinsics.json");
  writeText(b + "/camera_intrinsics.yaml",
            "# Camera Intrinsic Parameters\ncamera_name: 'D435'\nxres: 40           # Image Width\nyres: 30\n"
            "fx: 312             # Focal length in pixels along width\nfy: 313\ncx: 21.5\ncy: 14\n");
  const ImportPlan pc = planImport(b);
  EXPECT_EQ(pc.info.rig.tof.intrinsics().fx, 312.0);
  EXPECT_EQ(pc.info.rig.tof.intrinsics().fy, 313.0);
  EXPECT_EQ(pc.info.rig.tof.intrinsics().cx, 21.5);
  EXPECT_NE(pc.intrinsicsSource.find("YAML"), std::string::npos) << pc.intrinsicsSource;
  // One that gives another image size than the frames' is refused, naming the file.
  writeText(b + "/camera_intrinsics.yaml", "xres: 1280\nyres: 720\nfx: 921\nfy: 921\ncx: 642\ncy: 359\n");
  const std::string msg = expectThrow<BadInputError>([&] { planImport(b); });
  EXPECT_NE(msg.find("camera_intrinsics.yaml"), std::string::npos) << msg;
}

TEST(ImportBadInput, NpyOfWrongDtypeOrShapeIsNamedBeforeAnythingIsWritten) {
  test::TempDir dir;
  cv::Mat rgb(30, 40, CV_32FC3, cv::Scalar(1, 1, 1)), bytes(30, 40, CV_8UC1, cv::Scalar(7)),
      ok(30, 40, CV_32FC1, cv::Scalar(1));
  {
    const std::string path = dir.str("shape/depth_0.npy");
    fs::create_directories(fs::path(path).parent_path());
    std::ofstream(path, std::ios::binary)
        << npyBytes("<f4", "(30, 40, 3)", std::string(reinterpret_cast<const char*>(rgb.data), rgb.total() * 12));
    const std::string msg = expectThrow<BadInputError>([&] { planImport(dir.str("shape")); });
    EXPECT_NE(msg.find("depth_0.npy"), std::string::npos) << msg;
    EXPECT_NE(msg.find("shape (30, 40, 3)"), std::string::npos) << msg;
  }
  writeNpyAsNumpy<std::uint8_t>(dir.str("dtype/depth_0.npy"), bytes, "|u1", false);
  std::string msg = expectThrow<BadInputError>([&] { planImport(dir.str("dtype")); });
  EXPECT_NE(msg.find("depth_0.npy"), std::string::npos) << msg;
  EXPECT_NE(msg.find("uint8"), std::string::npos) << msg;
  // The third frame's depth is uint8: the import stops on it and leaves nothing behind.
  for (int i = 0; i < 2; ++i)
    writeNpyAsNumpy<float>(dir.str("late/depth_" + std::to_string(i) + ".npy"), ok, "<f4", true);
  writeNpyAsNumpy<std::uint8_t>(dir.str("late/depth_2.npy"), bytes, "|u1", true);
  const ImportPlan plan = planImport(dir.str("late"));
  msg = expectThrow<BadInputError>([&] { importRecording(plan, dir.str("out")); });
  EXPECT_NE(msg.find("depth_2.npy"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(dir.str("out")));
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename().string().find(".out.partial"), std::string::npos) << "staging left behind";
  // A label array of floats.
  writeNpyAsNumpy<float>(dir.str("labels/depth_0.npy"), ok, "<f4", false);
  writeNpyAsNumpy<float>(dir.str("labels/label_0.npy"), ok, "<f4", false);
  ImportOptions o;
  o.labelPattern = "label_*.npy";
  msg = expectThrow<BadInputError>([&] { planImport(dir.str("labels"), o); });
  EXPECT_NE(msg.find("label_0.npy"), std::string::npos) << msg;
  EXPECT_NE(msg.find("integer class indices"), std::string::npos) << msg;
}

// ---- OpenEXR depth

// Channels written through the OpenEXR library as the tools do, from float planes: as floats,
// or as half floats the way ClearGrasp's exr_saver stores depth (ndarr.astype(np.float16)).
void writeExr(const std::string& path, const std::vector<std::pair<std::string, cv::Mat>>& channels,
              Imf::PixelType type, Imf::Compression compression = Imf::ZIP_COMPRESSION) {
  fs::create_directories(fs::path(path).parent_path());
  const cv::Mat& first = channels.front().second;
  Imf::Header header(first.cols, first.rows);
  header.compression() = compression;
  Imf::FrameBuffer frame;
  std::vector<std::vector<half>> halves;
  halves.reserve(channels.size());
  for (const auto& [name, m] : channels) {
    header.channels().insert(name, Imf::Channel(type));
    if (type == Imf::HALF) {
      halves.emplace_back(m.begin<float>(), m.end<float>());
      frame.insert(name, Imf::Slice(Imf::HALF, reinterpret_cast<char*>(halves.back().data()), sizeof(half),
                                    sizeof(half) * static_cast<size_t>(m.cols)));
    } else {
      frame.insert(name, Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(m.data), sizeof(float), m.step[0]));
    }
  }
  Imf::OutputFile file(path.c_str(), header);
  file.setFrameBuffer(frame);
  file.writePixels(first.rows);
}

cv::Mat slantedDepth(int w, int h) {
  cv::Mat d(h, w, CV_32FC1);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u)
      d.at<float>(v, u) = 0.6f + 0.01f * static_cast<float>(u) + 0.001f * static_cast<float>(v);
  d(cv::Rect(5, 5, 6, 4)).setTo(0);  // a hole, as the D435 leaves on transparent objects
  return d;
}

TEST(Import, ExrDepthAsClearGraspBlenderAndOpenCvWriteIt) {
  test::TempDir dir;
  const cv::Mat d = slantedDepth(40, 30);
  for (int i = 0; i < 2; ++i) {
    const std::string n = std::to_string(i);
    // ClearGrasp (api/utils.py exr_saver): depth three times, R, G and B, half floats, ZIP.
    writeExr(dir.str("cleargrasp/depth/" + n + ".exr"), {{"R", d}, {"G", d}, {"B", d}}, Imf::HALF);
    // Blender's multilayer EXR: the Z pass in ViewLayer.Depth.Z (float), 1e10 where nothing was hit.
    cv::Mat z = d.clone();
    z(cv::Rect(0, 0, 40, 2)).setTo(1e10f);
    const cv::Mat grey(30, 40, CV_32FC1, cv::Scalar(0.5f));
    writeExr(dir.str("blender/" + n + "_depth.exr"),
             {{"ViewLayer.Combined.R", grey},
              {"ViewLayer.Combined.G", grey},
              {"ViewLayer.Combined.B", grey},
              {"ViewLayer.Depth.Z", z}},
             Imf::FLOAT);
    // cv2.imwrite of a one-channel float image: channel Y.
    writeExr(dir.str("opencv/depth_" + n + ".exr"), {{"Y", d}}, Imf::FLOAT, Imf::PIZ_COMPRESSION);
  }
  const ImportPlan cg = planImport(dir.str("cleargrasp"));
  ASSERT_EQ(cg.frames.size(), 2u);
  EXPECT_NE(
      std::find(cg.notes.begin(), cg.notes.end(), "depth images are OpenEXR, channel R (= G = B): read as metres"),
      cg.notes.end());
  const Frame f = loadImportedFrame(cg, 0);
  EXPECT_NEAR(f.depth.at<float>(20, 30), d.at<float>(20, 30), 0.0005);  // half float: 11 bits
  EXPECT_TRUE(std::isnan(f.depth.at<float>(6, 6)));

  const ImportPlan bl = planImport(dir.str("blender"));
  EXPECT_EQ(bl.frames.size(), 2u);
  const Frame fbl = loadImportedFrame(bl, 1);
  EXPECT_FLOAT_EQ(fbl.depth.at<float>(20, 30), d.at<float>(20, 30));
  EXPECT_TRUE(std::isnan(fbl.depth.at<float>(0, 10)));  // 1e10: no surface
  EXPECT_EQ(readExrDepth(bl.frames[0].depth).channel, "ViewLayer.Depth.Z");

  const ImportPlan ocv = planImport(dir.str("opencv"));
  EXPECT_FLOAT_EQ(loadImportedFrame(ocv, 0).depth.at<float>(29, 39), d.at<float>(29, 39));
  EXPECT_EQ(readExrDepth(ocv.frames[0].depth).channel, "Y");
}

TEST(ImportBadInput, ExrWithoutADepthChannelIsNamed) {
  test::TempDir dir;
  const cv::Mat d = slantedDepth(40, 30), other = d * 0.5;
  // Surface normals (ClearGrasp's *-normals.exr are of this kind): R, G and B differ.
  writeExr(dir.str("normals/depth/0.exr"), {{"R", d}, {"G", other}, {"B", d}}, Imf::HALF);
  std::string msg = expectThrow<BadInputError>([&] { planImport(dir.str("normals")); });
  EXPECT_NE(msg.find("depth/0.exr"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not depth"), std::string::npos) << msg;
  // Only position and alpha channels.
  writeExr(dir.str("none/depth/0.exr"), {{"A", d}, {"P.X", d}, {"P.Y", d}}, Imf::FLOAT);
  msg = expectThrow<BadInputError>([&] { planImport(dir.str("none")); });
  EXPECT_NE(msg.find("depth/0.exr"), std::string::npos) << msg;
  EXPECT_NE(msg.find("no depth channel (it has A, P.X, P.Y)"), std::string::npos) << msg;
  // Cut short.
  writeExr(dir.str("cut/depth/0.exr"), {{"Z", d}}, Imf::FLOAT);
  fs::resize_file(dir.str("cut/depth/0.exr"), fs::file_size(dir.str("cut/depth/0.exr")) / 2);
  msg = expectThrow<BadInputError>([&] { planImport(dir.str("cut")); });
  EXPECT_NE(msg.find("depth/0.exr"), std::string::npos) << msg;
  EXPECT_NE(msg.find("corrupt"), std::string::npos) << msg;
}

// ---- real data

// ../shared/data/cleargrasp_d435_exr/d435: four real D435 frames, *-transparent-depth-img.exr
// (half R = G = B, metres, 0 = invalid; the README: 13-49 % zeros), *-transparent-rgb-img.jpg,
// *-mask.png (255 = transparent object) and camera_intrinsics.yaml (921, 921, 642, 359).
TEST(Import, ClearGraspD435ExrFramesWithTheirMasks) {
  std::string folder;
  TOF_REQUIRE_SHARED_DATA("cleargrasp_d435_exr/d435/000000080-transparent-depth-img.exr", folder);
  folder = fs::path(folder).parent_path().string();
  // The dataset's folder as it comes (frames in d435/): detected, with camera_intrinsics.yaml's
  // fx = fy = 921, cx 642, cy 359 and the masks as "transparent object", without any option.
  const ImportPlan detected = planImport(fs::path(folder).parent_path().string());
  EXPECT_EQ(detected.format, "cleargrasp");
  EXPECT_EQ(detected.info.rig.tof.intrinsics().fx, 921);
  EXPECT_EQ(detected.info.rig.tof.intrinsics().cx, 642);
  EXPECT_NE(detected.intrinsicsSource.find("camera_intrinsics.yaml"), std::string::npos) << detected.intrinsicsSource;
  EXPECT_NE(describePlan(detected).find("metres (OpenEXR float)"), std::string::npos);
  ImportOptions o;
  o.depthPattern = "*-transparent-depth-img.exr";
  o.colourPattern = "*-transparent-rgb-img.jpg";
  o.labelPattern = "*-mask.png";
  const ImportPlan plan = planImport(folder, o);
  ASSERT_EQ(plan.frames.size(), 4u);
  EXPECT_EQ(plan.frames.front().depth, detected.frames.front().depth);
  EXPECT_EQ(plan.info.rig.tof.width(), 1280);
  EXPECT_EQ(plan.info.rig.tof.height(), 720);
  ASSERT_TRUE(plan.info.classes.idOf("transparent object"));
  const std::uint16_t object = *plan.info.classes.idOf("transparent object");
  for (int i = 0; i < 4; ++i) {
    SCOPED_TRACE(plan.frames[static_cast<size_t>(i)].depth);
    const Frame f = loadImportedFrame(plan, i);
    const DepthStats s = stats(f.depth);
    EXPECT_GT(s.validFraction, 0.51);  // at most 49 % zeros
    EXPECT_LT(s.validFraction, 0.87);  // at least 13 %
    EXPECT_GT(s.min, 0.2);
    EXPECT_LT(s.max, 2.0);
    EXPECT_GT(cv::countNonZero(f.groundTruth == object), 0.03 * 1280 * 720);
    std::printf("%s: valid %.3f, %.3f..%.3f m, median %.3f m\n",
                fs::path(plan.frames[static_cast<size_t>(i)].depth).filename().c_str(), s.validFraction, s.min, s.max,
                s.median);
    // OpenCV's own EXR codec (where it reads EXR) gives the same numbers in its three channels.
    cv::Mat viaOpenCv;
    try {
      viaOpenCv = cv::imread(plan.frames[static_cast<size_t>(i)].depth, cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception&) {
    }
    if (viaOpenCv.type() == CV_32FC3) {
      std::vector<cv::Mat> bgr;
      cv::split(viaOpenCv, bgr);
      EXPECT_EQ(cv::norm(bgr[2], readExrDepth(plan.frames[static_cast<size_t>(i)].depth).depth, cv::NORM_INF), 0.0);
    }
  }
  // The opaque replicas' depth (the same views) has far fewer holes.
  o.depthPattern = "*-opaque-depth-img.exr";
  o.colourPattern = "*-opaque-rgb-img.jpg";
  const ImportPlan opaque = planImport(folder, o);
  ASSERT_EQ(opaque.frames.size(), 4u);
  EXPECT_GT(stats(loadImportedFrame(opaque, 0).depth).validFraction,
            stats(loadImportedFrame(plan, 0).depth).validFraction);
}

// ../shared/data/kinect2_tof_frame_npy: depth_0.npy (float32 424x512x1 metres), ir_0.npy
// (uint16) and color_0.png, with kinect2_overhead_ir.intr (512x424) beside
// kinect2_overhead_color.intr (no size): no patterns and no intrinsics given.
TEST(Import, Kinect2NpyFrameNeedsNoPatterns) {
  std::string folder;
  TOF_REQUIRE_SHARED_DATA("kinect2_tof_frame_npy/depth_0.npy", folder);
  folder = fs::path(folder).parent_path().string();
  const ImportPlan plan = planImport(folder);
  ASSERT_EQ(plan.frames.size(), 1u);
  EXPECT_TRUE(plan.info.hasAmplitude);
  EXPECT_EQ(plan.info.rig.tof.width(), 512);
  EXPECT_NEAR(plan.info.rig.tof.intrinsics().fx, 364.4201, 1e-4);
  EXPECT_NEAR(plan.info.rig.tof.intrinsics().cy, 199.5674, 1e-4);
  EXPECT_NE(plan.intrinsicsSource.find("kinect2_overhead_ir.intr"), std::string::npos) << plan.intrinsicsSource;
  const Frame f = loadImportedFrame(plan, 0);
  const DepthStats s = stats(f.depth);
  EXPECT_NEAR(s.validFraction, 0.915, 0.001);  // the README's 91.5 %
  EXPECT_NEAR(s.max, 1.4913, 1e-4);            // numpy: 1.491333
  EXPECT_NEAR(s.min, 0.5000, 1e-4);            // numpy: 0.5000233
  EXPECT_EQ(f.amplitude.type(), CV_16UC1);
  EXPECT_EQ(cv::countNonZero(f.amplitude == 65535) > 0, true);  // saturated specks
  ASSERT_EQ(f.colour.size(), 1u);
  std::printf("kinect2 depth_0.npy: valid %.4f, %.4f..%.4f m, median %.4f m\n", s.validFraction, s.min, s.max,
              s.median);
}

// ../shared/data/phoxi_clutter_npy/phoxi: five PhoXi frames, depth_i.npy (float32 386x516x1
// metres), color_i.png at 2x, segmask_i.png (255 = object) and phoxi.intr; numpy gives valid
// fractions 0.676-0.686 and depth 0.313-1.543 m over the five.
TEST(Import, PhoxiNpyFramesWithSegmasks) {
  std::string folder;
  TOF_REQUIRE_SHARED_DATA("phoxi_clutter_npy/phoxi/depth_0.npy", folder);
  folder = fs::path(folder).parent_path().string();
  const ImportPlan plan = planImport(folder);
  ASSERT_EQ(plan.frames.size(), 5u);
  EXPECT_EQ(plan.info.rig.tof.width(), 516);
  EXPECT_EQ(plan.info.rig.tof.intrinsics().fx, 552.5);
  EXPECT_EQ(plan.info.rig.tof.intrinsics().cy, 191.75);
  ASSERT_EQ(plan.info.rig.colour.size(), 1u);
  EXPECT_EQ(plan.info.rig.colour[0].camera.width(), 1032);
  ASSERT_TRUE(plan.info.classes.idOf("object") && plan.info.classes.idOf("background"));
  double lo = 10, hi = 0;
  for (int i = 0; i < 5; ++i) {
    const Frame f = loadImportedFrame(plan, i);
    const DepthStats s = stats(f.depth);
    EXPECT_GT(s.validFraction, 0.676);
    EXPECT_LT(s.validFraction, 0.686);
    lo = std::min(lo, s.min);
    hi = std::max(hi, s.max);
    EXPECT_GT(cv::countNonZero(f.groundTruth == *plan.info.classes.idOf("object")), 1000);
  }
  EXPECT_NEAR(lo, 0.3131, 1e-4);
  EXPECT_NEAR(hi, 1.5432, 1e-4);
}

}  // namespace
}  // namespace tof
