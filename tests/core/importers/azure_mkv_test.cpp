// Azure Kinect .mkv recordings written here in k4arecorder's layout (tests/support/k4a_mkv.h,
// modelled on ../shared/data/azure_kinect_pyk4a/recording.mkv, which import_test.cpp reads when
// it is there): the reader (core/importers/detail/azure_mkv, FFmpeg's demuxer) without the real
// file, so that CI, which has no ../shared/data, tests it; and the damaged files a user meets.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "core/error/errors.h"
#include "core/importers/detail/azure_mkv.h"
#include "core/importers/import_plan.h"
#include "core/io/codecs/codecs.h"
#include "core/io/frame.h"
#include "tests/support/k4a_mkv.h"
#include "tests/support/test_support.h"

namespace fs = std::filesystem;
using namespace tof;

namespace {

constexpr int kW = 64, kH = 48, kCw = 80, kCh = 60;

/// Depth in millimetres: a ramp that differs per capture, with a hole of invalid (0) pixels.
cv::Mat depthMm(int capture) {
  cv::Mat d(kH, kW, CV_16UC1);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) d.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>(500 + 10 * x + 3 * y + 100 * capture);
  d(cv::Rect(4, 4, 6, 5)).setTo(0);
  return d;
}
cv::Mat irImage(int capture) {
  cv::Mat ir(kH, kW, CV_16UC1);
  cv::RNG rng(static_cast<std::uint64_t>(capture + 1));  // the same image each time it is asked for
  rng.fill(ir, cv::RNG::UNIFORM, 0, 4000 + capture);
  return ir;
}
cv::Mat colourImage(int capture) {  // smooth, so that JPEG keeps it close
  cv::Mat c(kCh, kCw, CV_8UC3);
  for (int y = 0; y < kCh; ++y)
    for (int x = 0; x < kCw; ++x) c.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(2 * x), static_cast<uchar>(3 * y), static_cast<uchar>(40 * capture));
  return c;
}
std::string jpeg(const cv::Mat& bgr) {
  const std::vector<unsigned char> b = io::codecs::encodeJpeg(bgr, 95);
  return std::string(b.begin(), b.end());
}

/// Three captures 33.3 ms apart (30 fps), colour 0.5 ms before depth, as k4arecorder pairs them.
test::k4a::Recording threeCaptures() {
  test::k4a::Recording r;
  r.depthWidth = kW, r.depthHeight = kH;
  r.colourFourcc = "MJPG", r.colourWidth = kCw, r.colourHeight = kCh;
  r.calibrationJson = "{\"CalibrationInformation\": {}}";
  for (int i = 0; i < 3; ++i)
    r.captures.push_back({200000 + 33333 * i, test::k4a::big16(depthMm(i)), test::k4a::big16(irImage(i)), jpeg(colourImage(i)), -500});
  return r;
}

std::string writeFile(const test::TempDir& dir, const std::string& name, const std::string& bytes) {
  const std::string p = dir.str(name);
  std::ofstream(p, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return p;
}

/// The message of the BadInputError `read` throws ("" and a test failure when it throws none).
template <class F>
std::string refusal(F&& read) {
  try {
    read();
  } catch (const BadInputError& e) {
    std::printf("  refused: %s\n", e.what());
    return e.what();
  }
  ADD_FAILURE() << "the damaged file was read";
  return "";
}

}  // namespace

TEST(AzureMkv, ImagesAndTimesComeBackAsWrittenWithAndWithoutAnIndex) {
  test::TempDir dir;
  for (const bool cues : {true, false}) {
    test::k4a::Recording r = threeCaptures();
    r.cues = cues;
    const std::string path = writeFile(dir, cues ? "indexed.mkv" : "no-index.mkv", test::k4a::write(r));
    const importers::MkvLayout l = importers::scanAzureMkv(path);
    EXPECT_EQ(l.depthWidth, kW);
    EXPECT_EQ(l.depthHeight, kH);
    EXPECT_TRUE(l.hasIr);
    ASSERT_TRUE(l.hasColour);
    EXPECT_EQ(l.colourCodec, "MJPEG");
    EXPECT_EQ(l.colourWidth, kCw);
    EXPECT_EQ(l.calibrationJson, r.calibrationJson);
    ASSERT_EQ(l.captures.size(), 3u);
    EXPECT_EQ(l.unpairedColour, 0);
    for (int i = 0; i < 3; ++i) {
      const importers::MkvCapture& c = l.captures[static_cast<size_t>(i)];
      EXPECT_EQ(c.depthNs, (200000 + 33333 * i) * 1000LL);
      EXPECT_EQ(c.colourNs, c.depthNs - 500000);  // paired: 0.5 ms is within half the 33 ms interval
      // Read out of order (the last first): each by seeking, through the index or from the start.
      const importers::MkvImages m = importers::readAzureMkvCapture(path, l.captures[static_cast<size_t>(2 - i)]);
      EXPECT_EQ(cv::norm(m.depth, depthMm(2 - i), cv::NORM_INF), 0.0) << "capture " << 2 - i << (cues ? "" : ", no index");
      EXPECT_EQ(cv::norm(m.ir, irImage(2 - i), cv::NORM_INF), 0.0);
      ASSERT_EQ(m.colour.size(), cv::Size(kCw, kCh));
      EXPECT_LT(cv::norm(m.colour, colourImage(2 - i), cv::NORM_L1) / (kCw * kCh * 3), 2.0);  // JPEG at quality 95
    }
  }
}

TEST(AzureMkv, BgraColourAndARecordingWithoutColourOrIr) {
  test::TempDir dir;
  test::k4a::Recording r;
  r.depthWidth = kW, r.depthHeight = kH;
  r.colourFourcc = "BGRA", r.colourWidth = 8, r.colourHeight = 6;
  cv::Mat bgra(6, 8, CV_8UC4);
  cv::randu(bgra, cv::Scalar::all(0), cv::Scalar::all(256));
  r.captures.push_back({1000, test::k4a::big16(depthMm(0)), test::k4a::big16(irImage(0)),
                        std::string(reinterpret_cast<const char*>(bgra.data), bgra.total() * 4), 0});
  const std::string path = writeFile(dir, "bgra.mkv", test::k4a::write(r));
  const importers::MkvLayout l = importers::scanAzureMkv(path);
  EXPECT_EQ(l.colourCodec, "BGRA");
  EXPECT_TRUE(l.calibrationJson.empty());
  const importers::MkvImages m = importers::readAzureMkvCapture(path, l.captures.at(0));
  cv::Mat bgr;
  cv::cvtColor(bgra, bgr, cv::COLOR_BGRA2BGR);
  EXPECT_EQ(cv::norm(m.colour, bgr, cv::NORM_INF), 0.0);  // stored raw: read back exactly

  test::k4a::Recording bare;
  bare.depthWidth = kW, bare.depthHeight = kH, bare.irTrack = false;
  bare.captures.push_back({1000, test::k4a::big16(depthMm(1)), "", "", 0});
  const std::string barePath = writeFile(dir, "depth-only.mkv", test::k4a::write(bare));
  const importers::MkvLayout b = importers::scanAzureMkv(barePath);
  EXPECT_FALSE(b.hasIr);
  EXPECT_FALSE(b.hasColour);
  const importers::MkvImages bm = importers::readAzureMkvCapture(barePath, b.captures.at(0));
  EXPECT_EQ(cv::norm(bm.depth, depthMm(1), cv::NORM_INF), 0.0);
  EXPECT_TRUE(bm.ir.empty());
  EXPECT_TRUE(bm.colour.empty());
}

// The import a user runs: with no calibration attachment the cameras must be given; with them,
// every capture is a frame, depth in metres (0 invalid), the IR image as the amplitude.
TEST(AzureMkv, ImportWithoutAnAttachmentNeedsTheCamerasAndThenGivesEveryCapture) {
  test::TempDir dir;
  test::k4a::Recording r = threeCaptures();
  r.calibrationJson.clear();
  const std::string path = writeFile(dir, "take.mkv", test::k4a::write(r));
  const std::string why = refusal([&] { (void)importers::planImport(path); });
  EXPECT_NE(why.find("has no calibration.json attachment"), std::string::npos);
  EXPECT_NE(why.find(path), std::string::npos);

  importers::ImportOptions opt;
  opt.intrinsics = Intrinsics{60, 60, 31.5, 23.5};
  const importers::ImportPlan plan = importers::planImport(path, opt);
  EXPECT_EQ(plan.format, "azure-mkv");
  ASSERT_EQ(plan.frames.size(), 3u);
  EXPECT_EQ(plan.info.rig.tof.width(), kW);
  EXPECT_TRUE(plan.info.rig.colour.empty());  // the given cameras have no colour camera
  bool noted = false;
  for (const std::string& n : plan.notes) noted |= n.find("colour track is left out") != std::string::npos;
  EXPECT_TRUE(noted);
  const io::Frame f = importers::loadImportedFrame(plan, 2);
  EXPECT_EQ(f.tofTimestampNs, (200000 + 2 * 33333) * 1000LL);
  EXPECT_FLOAT_EQ(f.depth.at<float>(10, 20), 0.001f * (500 + 200 + 30 + 200));
  EXPECT_TRUE(std::isnan(f.depth.at<float>(5, 5)));
  EXPECT_EQ(cv::norm(f.amplitude, irImage(2), cv::NORM_INF), 0.0);
  importers::importRecording(plan, dir.str("imported"));
  EXPECT_TRUE(fs::exists(dir.str("imported/recording.json")));
}

// A damaged attachment (a copy cut inside it, an editor that saved it) stops the import until the
// user gives the depth camera; then depth and IR come in, and the colour track, whose camera only
// the attachment knows, is left out with a note that says why.
TEST(AzureMkv, ADamagedAttachmentGivesWayToTheDepthCameraTheUserGives) {
  test::TempDir dir;
  test::k4a::Recording r = threeCaptures();
  r.calibrationJson = "{\"CalibrationInformation\": {\"Cameras\": [";  // cut short
  const std::string path = writeFile(dir, "take.mkv", test::k4a::write(r));
  const std::string why = refusal([&] { (void)importers::planImport(path); });
  EXPECT_NE(why.find(path + " (calibration.json attachment)"), std::string::npos) << why;

  importers::ImportOptions opt;
  opt.intrinsics = Intrinsics{60, 60, 31.5, 23.5};
  const importers::ImportPlan plan = importers::planImport(path, opt);
  ASSERT_EQ(plan.frames.size(), 3u);
  EXPECT_DOUBLE_EQ(plan.info.rig.tof.intrinsics().fx, 60.0);
  EXPECT_TRUE(plan.info.rig.colour.empty());
  bool saysAttachment = false, saysColour = false;
  for (const std::string& n : plan.notes) {
    saysAttachment |= n.find("the calibration.json attachment cannot be read (" + path) != std::string::npos;
    saysColour |= n.find("colour track is left out") != std::string::npos;
  }
  EXPECT_TRUE(saysAttachment);
  EXPECT_TRUE(saysColour);
  const io::Frame f = importers::loadImportedFrame(plan, 1);
  EXPECT_FLOAT_EQ(f.depth.at<float>(10, 20), 0.001f * (500 + 200 + 30 + 100));
  EXPECT_EQ(cv::norm(f.amplitude, irImage(1), cv::NORM_INF), 0.0);
}

TEST(AzureMkv, DamagedFilesAreRefusedNamingTheFileAndWhatIsWrong) {
  test::TempDir dir;
  const auto check = [&](const std::string& name, const test::k4a::Recording& r, const std::string& expected, bool atScan) {
    SCOPED_TRACE(name);
    const std::string path = writeFile(dir, name + ".mkv", test::k4a::write(r));
    const std::string why = refusal([&] {
      const importers::MkvLayout l = importers::scanAzureMkv(path);
      EXPECT_FALSE(atScan) << "the scan should have refused it";
      for (const importers::MkvCapture& c : l.captures) (void)importers::readAzureMkvCapture(path, c);
    });
    EXPECT_NE(why.find(path), std::string::npos) << why;
    EXPECT_NE(why.find(expected), std::string::npos) << why;
  };
  test::k4a::Recording r = threeCaptures();
  r.captures[1].depth.resize(r.captures[1].depth.size() - 100);
  check("short-depth", r, "the depth image at 0.233333 s holds 6044 bytes, a 64x48 16-bit image 6144", false);

  r = threeCaptures();
  r.depthTrack = false;
  check("no-depth-track", r, "has no DEPTH track", true);

  r = threeCaptures();
  r.colourFourcc = "H264";
  check("h264-colour", r, "its COLOR track holds 'H264' images", true);

  r = threeCaptures();
  r.depthFourcc = "Y16 ";
  check("y16-depth", r, "its DEPTH track holds 'Y16 ' images", true);

  r = threeCaptures();
  r.captures[2].colour = "not a jpeg at all";
  check("bad-jpeg", r, "the colour image at 0.266166 s is not a readable JPEG (no JPEG start marker)", false);

  r = threeCaptures();
  r.captures[1].ir.clear();
  check("missing-ir", r, "the IR image at 0.233333 s is missing", false);

  r = threeCaptures();
  r.captures.clear();
  check("no-captures", r, "ends before its first capture: an empty or cut-short Azure Kinect recording", true);

  // Cut short in the last capture (a copy that stopped): refused when scanned or read, and an
  // import of it writes nothing.
  test::k4a::Recording full = threeCaptures();
  full.calibrationJson.clear();  // the cameras come from the options
  const std::string whole = test::k4a::write(full);
  const std::string cut = writeFile(dir, "cut.mkv", whole.substr(0, whole.size() - 3000));
  importers::ImportOptions opt;
  opt.intrinsics = Intrinsics{60, 60, 31.5, 23.5};
  const std::string why = refusal([&] {
    const importers::ImportPlan plan = importers::planImport(cut, opt);
    importers::importRecording(plan, dir.str("out"));
  });
  EXPECT_NE(why.find(cut), std::string::npos) << why;
  EXPECT_FALSE(fs::exists(dir.str("out")));
}
