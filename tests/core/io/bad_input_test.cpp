// Bad input: every case gives a message naming the file and the problem, and nothing on disk
// changes. Each test damages one thing in an otherwise good recording or project.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <unistd.h>
#include <opencv2/imgcodecs.hpp>

#include "core/error/errors.h"
#include "core/io/image_io.h"
#include "core/io/recording.h"
#include "core/project/project.h"
#include "core/synth/generator.h"
#include "tests/support/test_support.h"

namespace fs = std::filesystem;

namespace tof {
namespace {

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    synth::SynthSettings s;
    s.frames = 2;
    s.seed = 3;
    synth::writeSyntheticRecording(s, rec());
  }
  std::string rec() const { return dir_.str("rec"); }
  fs::path file(const std::string& rel) const { return dir_.path() / "rec" / rel; }

  /// Runs `f`, expects a tof::Error whose message holds every `needle`, and checks that no file
  /// under the test folder changed.
  template <typename F>
  void expectError(F f, std::initializer_list<std::string> needles) {
    const auto before = snapshot();
    try {
      f();
      ADD_FAILURE() << "no error raised";
    } catch (const Error& e) {
      for (const auto& n : needles) EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << "message: " << e.what();
    }
    EXPECT_EQ(before, snapshot()) << "files changed";
  }

  std::map<std::string, std::string> snapshot() const {
    std::map<std::string, std::string> m;
    for (const auto& f : test::listFiles(dir_.path())) m[f] = test::fileBytes(dir_.path() / f);
    return m;
  }

  test::TempDir dir_;
};

TEST_F(BadInput, MissingRecordingFolder) {
  expectError([&] { io::RecordingReader r(dir_.str("nowhere")); }, {"nowhere", "not found"});
}

TEST_F(BadInput, CorruptManifest) {
  std::ofstream(file("recording.json"), std::ios::trunc) << "{\"format\": \"tofworkbench.recording\", \"version\": 1,";
  expectError([&] { io::RecordingReader r(rec()); }, {"recording.json", "not valid JSON"});
}

TEST_F(BadInput, ManifestFromANewerVersion) {
  std::string text = test::fileBytes(file("recording.json"));
  text.replace(text.find("\"version\": 1"), 12, "\"version\": 2");
  std::ofstream(file("recording.json"), std::ios::trunc) << text;
  expectError([&] { io::RecordingReader r(rec()); }, {"recording.json", "newer", "version 2"});
}

TEST_F(BadInput, DepthImageOfTheWrongSize) {
  // Opening reads the headers of (here) every frame: refused before any work, naming the file,
  // both sizes and the calibration.
  cv::imwrite(file("depth/000001.tiff").string(), cv::Mat(100, 120, CV_32FC1, cv::Scalar(1.0f)));
  expectError([&] { io::RecordingReader r(rec()); },
              {"depth/000001.tiff", "frame 1's depth image is 120x100", "176x144", "calibration.json", "ToF camera"});
  // Opened without the check (tofcli validate), the frame itself says so when it is read.
  const io::RecordingReader r(rec(), /*checkFrameSizes=*/false);
  EXPECT_NO_THROW(r.readFrame(0));
  expectError([&] { r.readFrame(1); }, {"depth/000001.tiff", "frame 1's depth", "120x100", "expected 176x144"});
}

TEST_F(BadInput, ColourImagesOfAnotherSizeThanTheCalibrationAreRefusedAtOpen) {
  const io::RecordingReader good(rec());
  const CameraModel& cam = good.rig().colour[0].camera;
  for (int i = 0; i < 2; ++i)
    cv::imwrite(file("colour0/" + io::frameFileName(i, ".png")).string(), cv::Mat(cam.height() / 2, cam.width() / 2, CV_8UC3, cv::Scalar(1, 2, 3)));
  const std::string half = std::to_string(cam.width() / 2) + "x" + std::to_string(cam.height() / 2);
  const std::string full = std::to_string(cam.width()) + "x" + std::to_string(cam.height());
  expectError([&] { io::RecordingReader r(rec()); },
              {"colour0/000000.png", "colour image is " + half, full, "calibration.json", "colour camera 0"});
}

TEST_F(BadInput, CalibrationOfAFrameLargerThanAnyReadIsRefusedAtOpen) {
  // A rig whose ToF camera is 8192x8192: refused naming the calibration, the size and the bound.
  const io::RecordingReader good(rec());
  Rig rig = good.rig();
  rig.tof = CameraModel("tof", 8192, 8192, rig.tof.intrinsics());
  writeRig(rig, file("calibration.json").string());
  expectError([&] { io::RecordingReader r(rec()); }, {"calibration.json", "8192x8192", "4096x4096"});
  // Colour: 8192 a side and 8192x6144 pixels in all.
  rig = good.rig();
  rig.colour[1].camera = CameraModel("colour", 8192, 8192, rig.colour[1].camera.intrinsics());
  writeRig(rig, file("calibration.json").string());
  expectError([&] { io::RecordingReader r(rec()); }, {"calibration.json", "colour camera 1", "8192x8192", "8192x6144"});
}

TEST_F(BadInput, HugeFrameInARecordingIsRefusedFromItsHeaderWithoutDecoding) {
  // An amplitude PNG whose header says 8192x8192 (its pixels 176x144): the header alone refuses
  // it, at open and when the frame is read (the decoder would have called it corrupt).
  std::string bytes = test::fileBytes(file("amplitude/000001.png"));
  for (int k = 0; k < 2; ++k)
    for (int b = 0; b < 4; ++b) bytes[static_cast<size_t>(16 + 4 * k + b)] = static_cast<char>(b == 2 ? 0x20 : 0);
  std::ofstream(file("amplitude/000001.png"), std::ios::binary | std::ios::trunc) << bytes;
  expectError([&] { io::RecordingReader r(rec()); }, {"amplitude/000001.png", "8192x8192", "176x144"});
  const io::RecordingReader r(rec(), false);
  expectError([&] { r.readFrame(1); }, {"amplitude/000001.png", "8192x8192", "expected 176x144"});
}

// A recording of `n` frames of 32x24 depth (16-bit PNG mm, `mm` everywhere) and 64x48 colour.
void writeSmallRecording(const std::string& folder, int n, std::uint16_t mm = 1200) {
  io::RecordingInfo info;
  info.name = "small";
  info.rig.name = "small";
  info.rig.tof = CameraModel("tof", 32, 24, {30, 30, 15.5, 11.5});
  info.rig.colour = {ColourCamera{CameraModel("colour", 64, 48, {60, 60, 31.5, 23.5}), Eigen::Isometry3d::Identity()}};
  info.depthEncoding = io::DepthEncoding::Uint16PngMm;
  info.hasAmplitude = false;
  io::RecordingWriter w(folder, info);
  for (int i = 0; i < n; ++i) {
    io::Frame f;
    f.depth = cv::Mat(24, 32, CV_32FC1, cv::Scalar(mm / 1000.0f));
    f.colour = {cv::Mat(48, 64, CV_8UC3, cv::Scalar(10, 20, 30))};
    f.tofTimestampNs = i * 33'000'000LL;
    f.colourTimestampNs = {f.tofTimestampNs};
    w.addFrame(f);
  }
  w.commit();
}

TEST_F(BadInput, MixedResolutionsAreRefusedAtOpenWhenSampledAndWhenReadOtherwise) {
  // 200 frames: opening checks the first, the last and 30 spread between (frame 6 is one,
  // frame 3 is not); any other frame's size is checked when it is read, naming the frame.
  const std::string small = dir_.str("small");
  writeSmallRecording(small, 200);
  const fs::path depth = fs::path(small) / "depth";
  cv::imwrite((depth / io::frameFileName(6, ".png")).string(), cv::Mat(12, 16, CV_16UC1, cv::Scalar(1000)));
  expectError([&] { io::RecordingReader r(small); }, {"depth/000006.png", "frame 6's depth image is 16x12", "32x24", "calibration.json"});
  cv::imwrite((depth / io::frameFileName(6, ".png")).string(), cv::Mat(24, 32, CV_16UC1, cv::Scalar(1000)));
  cv::imwrite((depth / io::frameFileName(3, ".png")).string(), cv::Mat(12, 16, CV_16UC1, cv::Scalar(1000)));
  const io::RecordingReader r(small);
  EXPECT_NO_THROW(r.readFrame(2));
  expectError([&] { r.readFrame(3); }, {"depth/000003.png", "frame 3's depth image is 16x12", "expected 32x24"});
  // The last frame's colour is always looked at.
  cv::imwrite((fs::path(small) / "colour0" / io::frameFileName(199, ".png")).string(), cv::Mat(24, 32, CV_8UC3));
  expectError([&] { io::RecordingReader r2(small); }, {"colour0/000199.png", "frame 199's colour image is 32x24", "64x48"});
}

TEST_F(BadInput, SixteenBitDepthThatIsReallyEightBitIsWarnedAbout) {
  const std::string shallow = dir_.str("shallow"), normal = dir_.str("normal");
  writeSmallRecording(shallow, 4, 200);  // 0.2 m everywhere: 8-bit values in a 16-bit PNG
  writeSmallRecording(normal, 4, 1200);
  const std::string w = io::depthRangeWarning(io::RecordingReader(shallow));
  for (const char* needle : {"depth/000000.png", "first 3 frames", "255", "largest is 200", "8-bit depth saved as 16-bit"})
    EXPECT_NE(w.find(needle), std::string::npos) << needle << " not in: " << w;
  EXPECT_EQ(io::depthRangeWarning(io::RecordingReader(normal)), "");
  EXPECT_EQ(io::depthRangeWarning(io::RecordingReader(rec())), "");  // float TIFF depth: metres, no such ambiguity
}

// Not run by default: the header check's cost on a 500-frame recording (every frame's headers,
// and the sample opening reads). --gtest_also_run_disabled_tests to measure.
TEST_F(BadInput, DISABLED_MeasureHeaderScan) {
  const std::string big = dir_.str("big");
  {
    io::RecordingInfo info;
    info.rig.tof = CameraModel("tof", 640, 480, {525, 525, 319.5, 239.5});
    info.rig.colour = {ColourCamera{CameraModel("colour", 640, 480, {525, 525, 319.5, 239.5}), Eigen::Isometry3d::Identity()}};
    info.depthEncoding = io::DepthEncoding::Uint16PngMm;
    io::RecordingWriter w(big, info);
    io::Frame f;
    f.depth = cv::Mat(480, 640, CV_32FC1, cv::Scalar(1.5f));
    f.amplitude = cv::Mat(480, 640, CV_16UC1, cv::Scalar(300));
    f.colour = {cv::Mat(480, 640, CV_8UC3, cv::Scalar(10, 20, 30))};
    f.colourTimestampNs = {0};
    for (int i = 0; i < 500; ++i) w.addFrame(f);
    w.commit();
  }
  auto ms = [](auto t0) { return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count(); };
  for (int run = 0; run < 3; ++run) {
    auto t0 = std::chrono::steady_clock::now();
    for (const char* sub : {"depth", "amplitude", "colour0"})
      for (int i = 0; i < 500; ++i) (void)io::readImageSize((fs::path(big) / sub / io::frameFileName(i, ".png")).string());
    const double all = ms(t0);
    t0 = std::chrono::steady_clock::now();
    const io::RecordingReader unchecked(big, false);
    const double open = ms(t0);
    t0 = std::chrono::steady_clock::now();
    const io::RecordingReader checked(big);
    const double sampled = ms(t0);
    std::printf("500 frames x 3 streams: every header %.1f ms; open %.2f ms unchecked, %.2f ms with the sample\n", all, open,
                sampled);
  }
}

TEST_F(BadInput, AmplitudeImageOfTheWrongBitDepth) {
  cv::imwrite(file("amplitude/000000.png").string(), cv::Mat(144, 176, CV_8UC1, cv::Scalar(9)));
  const io::RecordingReader r(rec());
  expectError([&] { r.readFrame(0); }, {"amplitude/000000.png", "8-bit unsigned", "expected 16-bit unsigned"});
}

TEST_F(BadInput, TruncatedColourImage) {
  const std::string bytes = test::fileBytes(file("colour1/000000.png"));
  std::ofstream(file("colour1/000000.png"), std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 3);
  const io::RecordingReader r(rec());
  expectError([&] { r.readFrame(0); }, {"colour1/000000.png", "corrupt"});
}

TEST_F(BadInput, SeveralBrokenStreamsOfAFrameReportTheFirstInStreamOrder) {
  // The frame's files are decoded side by side; whichever finishes first, the message is that of
  // the first broken stream in the reader's order (depth, amplitude, ..., colour, labels).
  const std::string bytes = test::fileBytes(file("colour0/000000.png"));
  std::ofstream(file("colour0/000000.png"), std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 3);
  fs::remove(file("ground_truth/000000.png"));
  cv::imwrite(file("amplitude/000000.png").string(), cv::Mat(144, 176, CV_8UC1, cv::Scalar(9)));
  const io::RecordingReader r(rec());
  for (int run = 0; run < 20; ++run) expectError([&] { r.readFrame(0); }, {"amplitude/000000.png", "8-bit unsigned"});
  EXPECT_NO_THROW(r.readFrame(1));
}

TEST_F(BadInput, MissingCalibration) {
  fs::remove(file("calibration.json"));
  expectError([&] { io::RecordingReader r(rec()); }, {"calibration.json", "calibration is missing"});
}

TEST_F(BadInput, MissingFrameImage) {
  fs::remove(file("ground_truth/000001.png"));
  const io::RecordingReader r(rec());
  expectError([&] { r.readFrame(1); }, {"ground_truth/000001.png", "not found"});
}

TEST_F(BadInput, ProjectFromANewerVersion) {
  fs::create_directories(dir_.path() / "proj");
  std::ofstream(dir_.path() / "proj" / "project.json") << R"({"format": "tofworkbench.project", "version": 5})";
  expectError([&] { project::loadProject(dir_.str("proj")); }, {"project.json", "newer", "version 5"});
}

TEST_F(BadInput, RecordingWhoseParentIsAFileIsReported) {
  std::ofstream(dir_.path() / "plain-file") << "x";
  synth::SynthSettings s;
  s.frames = 1;
  expectError([&] { synth::writeSyntheticRecording(s, (dir_.path() / "plain-file" / "rec").string()); },
              {"plain-file"});
}

TEST_F(BadInput, RecordingOnAReadOnlyDiskIsReportedAndNothingIsLeft) {
  if (::geteuid() == 0) GTEST_SKIP() << "root ignores folder permissions (the plain-file case covers root)";
  fs::create_directories(dir_.path() / "ro");
  fs::permissions(dir_.path() / "ro", fs::perms::owner_read | fs::perms::owner_exec);
  synth::SynthSettings s;
  s.frames = 1;
  EXPECT_THROW(synth::writeSyntheticRecording(s, (dir_.path() / "ro" / "rec").string()), WriteError);
  fs::permissions(dir_.path() / "ro", fs::perms::owner_all);
  EXPECT_TRUE(fs::is_empty(dir_.path() / "ro"));
}

}  // namespace
}  // namespace tof
