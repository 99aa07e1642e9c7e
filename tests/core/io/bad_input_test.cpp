// Bad input: every case gives a message naming the file and the problem, and nothing on disk
// changes. Each test damages one thing in an otherwise good recording or project.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <unistd.h>
#include <opencv2/imgcodecs.hpp>

#include "core/error/errors.h"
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
  expectError([&] { RecordingReader r(dir_.str("nowhere")); }, {"nowhere", "not found"});
}

TEST_F(BadInput, CorruptManifest) {
  std::ofstream(file("recording.json"), std::ios::trunc) << "{\"format\": \"tofworkbench.recording\", \"version\": 1,";
  expectError([&] { RecordingReader r(rec()); }, {"recording.json", "not valid JSON"});
}

TEST_F(BadInput, ManifestFromANewerVersion) {
  std::string text = test::fileBytes(file("recording.json"));
  text.replace(text.find("\"version\": 1"), 12, "\"version\": 2");
  std::ofstream(file("recording.json"), std::ios::trunc) << text;
  expectError([&] { RecordingReader r(rec()); }, {"recording.json", "newer", "version 2"});
}

TEST_F(BadInput, DepthImageOfTheWrongSize) {
  cv::imwrite(file("depth/000001.tiff").string(), cv::Mat(100, 120, CV_32FC1, cv::Scalar(1.0f)));
  const RecordingReader r(rec());
  EXPECT_NO_THROW(r.readFrame(0));
  expectError([&] { r.readFrame(1); }, {"depth/000001.tiff", "120x100", "expected 176x144"});
}

TEST_F(BadInput, AmplitudeImageOfTheWrongBitDepth) {
  cv::imwrite(file("amplitude/000000.png").string(), cv::Mat(144, 176, CV_8UC1, cv::Scalar(9)));
  const RecordingReader r(rec());
  expectError([&] { r.readFrame(0); }, {"amplitude/000000.png", "8-bit unsigned", "expected 16-bit unsigned"});
}

TEST_F(BadInput, TruncatedColourImage) {
  const std::string bytes = test::fileBytes(file("colour1/000000.png"));
  std::ofstream(file("colour1/000000.png"), std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 3);
  const RecordingReader r(rec());
  expectError([&] { r.readFrame(0); }, {"colour1/000000.png", "corrupt"});
}

TEST_F(BadInput, SeveralBrokenStreamsOfAFrameReportTheFirstInStreamOrder) {
  // The frame's files are decoded side by side; whichever finishes first, the message is that of
  // the first broken stream in the reader's order (depth, amplitude, ..., colour, labels).
  const std::string bytes = test::fileBytes(file("colour0/000000.png"));
  std::ofstream(file("colour0/000000.png"), std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 3);
  fs::remove(file("ground_truth/000000.png"));
  cv::imwrite(file("amplitude/000000.png").string(), cv::Mat(144, 176, CV_8UC1, cv::Scalar(9)));
  const RecordingReader r(rec());
  for (int run = 0; run < 20; ++run) expectError([&] { r.readFrame(0); }, {"amplitude/000000.png", "8-bit unsigned"});
  EXPECT_NO_THROW(r.readFrame(1));
}

TEST_F(BadInput, MissingCalibration) {
  fs::remove(file("calibration.json"));
  expectError([&] { RecordingReader r(rec()); }, {"calibration.json", "calibration is missing"});
}

TEST_F(BadInput, MissingFrameImage) {
  fs::remove(file("ground_truth/000001.png"));
  const RecordingReader r(rec());
  expectError([&] { r.readFrame(1); }, {"ground_truth/000001.png", "not found"});
}

TEST_F(BadInput, ProjectFromANewerVersion) {
  fs::create_directories(dir_.path() / "proj");
  std::ofstream(dir_.path() / "proj" / "project.json") << R"({"format": "tofworkbench.project", "version": 5})";
  expectError([&] { loadProject(dir_.str("proj")); }, {"project.json", "newer", "version 5"});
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
