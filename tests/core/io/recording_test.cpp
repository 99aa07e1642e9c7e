// Recording format v1: what is written reads back exactly, and writing is all-or-nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <opencv2/core.hpp>

#include "core/error/errors.h"
#include "core/io/recording.h"
#include "core/synth/generator.h"
#include "core/synth/synthetic_rig.h"
#include "tests/support/test_support.h"

namespace fs = std::filesystem;

namespace tof {
namespace {

/// Bitwise equality, NaNs included (NaN != NaN as floats, but the bits must match).
bool sameBits(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  for (int y = 0; y < a.rows; ++y)
    if (std::memcmp(a.ptr(y), b.ptr(y), a.cols * a.elemSize()) != 0) return false;
  return true;
}

synth::SynthSettings smallSettings(io::DepthEncoding enc) {
  synth::SynthSettings s;
  s.kind = synth::SceneKind::ObjectMix;
  s.frames = 3;
  s.seed = 42;
  s.depthEncoding = enc;
  return s;
}

TEST(Recording, SynthOutputReloadsBitIdentically) {
  test::TempDir dir;
  const auto s = smallSettings(io::DepthEncoding::Float32Tiff);
  synth::writeSyntheticRecording(s, dir.str("rec"));
  const io::RecordingReader reader(dir.str("rec"));
  ASSERT_EQ(reader.frameCount(), 3);
  EXPECT_EQ(reader.info().classes, synth::tabletopClasses());
  const synth::Renderer renderer(synth::syntheticRig(), s.tof);
  for (int i = 0; i < 3; ++i) {
    const io::Frame truth = synth::renderFrame(renderer, s, i);
    const io::Frame back = reader.readFrame(i);
    EXPECT_TRUE(sameBits(truth.depth, back.depth)) << "frame " << i;
    EXPECT_TRUE(sameBits(truth.amplitude, back.amplitude)) << "frame " << i;
    EXPECT_TRUE(sameBits(truth.confidence, back.confidence)) << "frame " << i;
    EXPECT_TRUE(sameBits(truth.groundTruth, back.groundTruth)) << "frame " << i;
    ASSERT_EQ(back.colour.size(), 2u);
    for (int c = 0; c < 2; ++c) EXPECT_TRUE(sameBits(truth.colour[c], back.colour[c])) << "frame " << i << " colour " << c;
    EXPECT_EQ(truth.tofTimestampNs, back.tofTimestampNs);
    EXPECT_EQ(truth.colourTimestampNs, back.colourTimestampNs);
  }
}

TEST(Recording, RewritingAReadRecordingGivesTheSameBytes) {
  for (auto enc : {io::DepthEncoding::Float32Tiff, io::DepthEncoding::Uint16PngMm}) {
    test::TempDir dir;
    synth::writeSyntheticRecording(smallSettings(enc), dir.str("a"));
    const io::RecordingReader a(dir.str("a"));
    {
      io::RecordingWriter w(dir.str("b"), a.info());
      for (int i = 0; i < a.frameCount(); ++i) w.addFrame(a.readFrame(i));
      w.commit();
    }
    const auto files = test::listFiles(dir.path() / "a");
    ASSERT_EQ(files, test::listFiles(dir.path() / "b"));
    for (const auto& f : files)
      EXPECT_EQ(test::fileBytes(dir.path() / "a" / f), test::fileBytes(dir.path() / "b" / f)) << f;
  }
}

TEST(Recording, MillimetreDepthRoundsToTheMillimetreAndKeepsInvalid) {
  test::TempDir dir;
  io::RecordingInfo info;
  info.rig = synth::syntheticRig();
  info.rig.colour.clear();
  info.depthEncoding = io::DepthEncoding::Uint16PngMm;
  io::Frame f;
  f.depth = cv::Mat(144, 176, CV_32FC1, cv::Scalar(1.2344f));
  f.depth.at<float>(3, 4) = NAN;
  f.depth.at<float>(5, 6) = 70.0f;  // beyond 65.535 m: cannot be stored, becomes invalid
  f.amplitude = cv::Mat(144, 176, CV_16UC1, cv::Scalar(1000));
  {
    io::RecordingWriter w(dir.str("rec"), info);
    w.addFrame(f);
    w.commit();
  }
  const io::Frame back = io::RecordingReader(dir.str("rec")).readFrame(0);
  EXPECT_FLOAT_EQ(back.depth.at<float>(0, 0), 1.234f);
  EXPECT_TRUE(std::isnan(back.depth.at<float>(3, 4)));
  EXPECT_TRUE(std::isnan(back.depth.at<float>(5, 6)));
}

TEST(Recording, UncommittedWriterLeavesNothingBehind) {
  test::TempDir dir;
  {
    io::RecordingWriter w(dir.str("rec"), synth::synthRecordingInfo(smallSettings(io::DepthEncoding::Float32Tiff)));
    const synth::Renderer r(synth::syntheticRig());
    w.addFrame(synth::renderFrame(r, smallSettings(io::DepthEncoding::Float32Tiff), 0));
    // destroyed without commit(), as when a job is cancelled or fails half-way
  }
  EXPECT_TRUE(fs::is_empty(dir.path())) << "left: " << test::listFiles(dir.path()).size() << " files";
}

TEST(Recording, CancelledGenerationWritesNothing) {
  test::TempDir dir;
  CancelToken cancel;
  JobControl job;
  job.cancel = &cancel;
  job.progress = [&](long done, long, const std::string&) { if (done == 2) cancel.cancel(); };
  auto s = smallSettings(io::DepthEncoding::Float32Tiff);
  s.frames = 5;
  EXPECT_THROW(synth::writeSyntheticRecording(s, dir.str("rec"), job), CancelledError);
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(Recording, WriterRefusesToOverwriteUnlessAsked) {
  test::TempDir dir;
  const auto s = smallSettings(io::DepthEncoding::Float32Tiff);
  synth::writeSyntheticRecording(s, dir.str("rec"));
  EXPECT_THROW(synth::writeSyntheticRecording(s, dir.str("rec")), WriteError);
  auto s2 = s;
  s2.frames = 1;
  synth::writeSyntheticRecording(s2, dir.str("rec"), {}, /*overwrite=*/true);
  EXPECT_EQ(io::RecordingReader(dir.str("rec")).frameCount(), 1);
  // A folder that is not a recording is never replaced.
  fs::create_directories(dir.path() / "photos");
  EXPECT_THROW(synth::writeSyntheticRecording(s2, dir.str("photos"), {}, true), WriteError);
}

TEST(Recording, WriterRejectsFramesThatDoNotMatchTheRig) {
  test::TempDir dir;
  io::RecordingInfo info = synth::synthRecordingInfo(smallSettings(io::DepthEncoding::Float32Tiff));
  io::RecordingWriter w(dir.str("rec"), info);
  const synth::Renderer r(synth::syntheticRig());
  io::Frame f = synth::renderFrame(r, smallSettings(io::DepthEncoding::Float32Tiff), 0);
  io::Frame small = f;
  small.depth = cv::Mat(100, 100, CV_32FC1, cv::Scalar(1.0f));
  EXPECT_THROW(w.addFrame(small), InvalidArgumentError);
  io::Frame oneColour = f;
  oneColour.colour.pop_back();
  EXPECT_THROW(w.addFrame(oneColour), InvalidArgumentError);
  EXPECT_NO_THROW(w.addFrame(f));
}

}  // namespace
}  // namespace tof

namespace tof {
namespace {

// A calibration from a checkerboard recording applied to a recording of the same rig: frames
// then map with it; the old one is kept; a rig of other cameras is refused, nothing changed.
TEST(Recording, ApplyRigReplacesTheCalibrationAndKeepsThePrevious) {
  test::TempDir dir;
  synth::SynthSettings s;
  s.frames = 2;
  synth::writeSyntheticRecording(s, dir.str("rec"));
  const std::string before = test::fileBytes(dir.str("rec/calibration.json"));
  Rig rig = io::RecordingReader(dir.str("rec")).rig();
  const Intrinsics k = rig.tof.intrinsics();
  rig.tof = CameraModel(rig.tof.name(), rig.tof.width(), rig.tof.height(), {k.fx + 1.5, k.fy + 1.5, k.cx, k.cy},
                        rig.tof.distortion());
  io::applyRigToRecording(rig, dir.str("rec"));
  EXPECT_DOUBLE_EQ(io::RecordingReader(dir.str("rec")).rig().tof.intrinsics().fx, k.fx + 1.5);
  EXPECT_EQ(test::fileBytes(dir.str("rec/calibration.previous.json")), before);

  Rig other = rig;
  other.colour.pop_back();
  const std::string now = test::fileBytes(dir.str("rec/calibration.json"));
  try {
    io::applyRigToRecording(other, dir.str("rec"));
    FAIL() << "a rig with one colour camera fits no two-camera recording";
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("colour cameras"), std::string::npos) << e.what();
  }
  EXPECT_EQ(test::fileBytes(dir.str("rec/calibration.json")), now);
}

}  // namespace
}  // namespace tof
