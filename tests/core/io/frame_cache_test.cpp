// The frame cache: the same frames as the reader, prefetch of neighbours in the direction of
// travel, the memory limit held while scrubbing a whole recording, broken frames reported.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <thread>
#include <opencv2/core.hpp>

#include "core/error/errors.h"
#include "core/io/frame_cache.h"
#include "core/io/recording.h"
#include "core/synth/generator.h"
#include "tests/support/test_support.h"

namespace tof {
namespace {

std::string smallRecording(const test::TempDir& dir, int frames) {
  synth::SynthSettings s;
  s.frames = frames;
  s.seed = 3;
  synth::writeSyntheticRecording(s, dir.str("rec"));
  return dir.str("rec");
}

bool waitFor(const std::function<bool()>& cond) {
  for (int k = 0; k < 400; ++k) {
    if (cond()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

double maxDiff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat x = a.clone(), y = b.clone();
  x.setTo(-1, x != x);
  y.setTo(-1, y != y);
  return cv::norm(x, y, cv::NORM_INF);
}

TEST(FrameCache, GivesTheReadersFramesAndPrefetchesAhead) {
  test::TempDir dir;
  const io::RecordingReader reader(smallRecording(dir, 12));
  io::FrameCache cache(reader);
  const auto f4 = cache.get(4);
  EXPECT_EQ(maxDiff(f4->depth, reader.readFrame(4).depth), 0.0);
  EXPECT_EQ(cv::norm(f4->colour[0], reader.readFrame(4).colour[0], cv::NORM_INF), 0.0);
  // Moving forward: 5, 6, 7, 8 arrive without being asked for.
  (void)cache.get(5);
  EXPECT_TRUE(waitFor([&] { return cache.contains(6) && cache.contains(7) && cache.contains(8) && cache.contains(9); }));
  EXPECT_FALSE(cache.contains(11));  // beyond the four ahead
  EXPECT_GE(cache.stats().prefetched, 4);
  EXPECT_THROW(cache.get(12), InvalidArgumentError);
}

TEST(FrameCache, ScrubbingTheWholeRecordingStaysWithinTheLimit) {
  test::TempDir dir;
  const io::RecordingReader reader(smallRecording(dir, 20));
  const std::size_t one = io::frameBytes(reader.readFrame(0));
  io::FrameCache cache(reader, 3 * one + one / 2);
  for (int i = 0; i < 20; ++i) (void)cache.get(i);
  for (int i = 19; i >= 0; i -= 3) (void)cache.get(i);
  const io::FrameCacheStats s = cache.stats();
  EXPECT_LE(s.peakBytes, 3 * one + one / 2);
  EXPECT_LE(s.residentFrames, 3);
  EXPECT_GT(s.evicted, 10);
}

TEST(FrameCache, TryGetLoadsInTheBackgroundAndReportsBrokenFrames) {
  test::TempDir dir;
  const std::string rec = smallRecording(dir, 6);
  std::filesystem::resize_file(rec + "/depth/" + io::frameFileName(5, ".tiff"), 100);
  const io::RecordingReader reader(rec);
  io::FrameCache cache(reader, io::FrameCache::kDefaultLimitBytes, 0, 0);
  std::atomic<int> ready{-1}, failed{-1};
  cache.setReadyCallback([&](int i, bool ok) { (ok ? ready : failed) = i; });
  EXPECT_EQ(cache.tryGet(2), nullptr);
  EXPECT_TRUE(waitFor([&] { return ready == 2; }));
  EXPECT_NE(cache.tryGet(2), nullptr);
  EXPECT_EQ(cache.tryGet(5), nullptr);
  EXPECT_TRUE(waitFor([&] { return failed == 5; }));
  try {
    (void)cache.get(5);
    FAIL() << "a truncated depth image must not load";
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find("000005.tiff"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tof
