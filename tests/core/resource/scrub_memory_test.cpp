// Issue 21 item 5: scrubbing a 20,000-frame recording keeps the process within the frame
// cache's limit. The recording is cheap on disk and large in memory: 16 distinct frames of
// 640x480 depth (float TIFF, the recording format's default: 1.2 MB a file, decoded by a copy),
// amplitude and colour (PNG of near-constant content, a few KB each), 2.6 MiB a frame decoded,
// hard-linked to 20,000 frames in a temporary folder: 20 MB on disk, 52 GiB of frames.
//
// Memory is the kernel's peak resident set (VmHWM in /proc/self/status), reset to the current
// resident set after the recording is written (/proc/self/clear_refs "5"), so what is measured
// is what opening and scrubbing added. ctest runs each test in its own process.
#include <gtest/gtest.h>
#include <malloc.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <utility>

#include "core/io/frame_cache.h"
#include "core/io/recording.h"
#include "core/memory/allocator.h"
#include "core/serial/atomic_file.h"
#include "tests/core/resource/resident.h"
#include "tests/support/test_support.h"

namespace fs = std::filesystem;

namespace tof {
namespace {

constexpr std::size_t MiB = std::size_t(1) << 20;

using test::resetPeakResident;
using test::statusBytes;

// A frame of near-constant content: a wall at 1.5 to 2.1 m, a square that moves with i.
io::Frame makeFrame(int i, const Rig& rig) {
  const int W = rig.tof.width(), H = rig.tof.height();
  io::Frame f;
  f.depth.create(H, W, CV_32FC1);
  f.amplitude.create(H, W, CV_16UC1);
  cv::Mat colour(H, W, CV_8UC3);
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const bool square = std::abs(u - (100 + 20 * i)) < 40 && std::abs(v - 240) < 40;
      f.depth.at<float>(v, u) = square ? 1.5f : 2.0f + 0.1f * static_cast<float>(u / 64) / 10.0f;
      f.amplitude.at<std::uint16_t>(v, u) = square ? 4000 : 2000;
      colour.at<cv::Vec3b>(v, u) = square ? cv::Vec3b(30, 60, 200) : cv::Vec3b(120, 140, 160);
    }
  f.colour = {colour};
  f.tofTimestampNs = i * 33333333LL;
  f.colourTimestampNs = {f.tofTimestampNs + 1000000};
  return f;
}

// A recording of `frames` frames whose files are hard links to `distinct` written ones.
void writeLongRecording(const std::string& folder, int frames, int distinct) {
  io::RecordingInfo info;
  info.name = "scrub memory";
  info.rig.name = "640x480 RGB-D";
  info.rig.tof = CameraModel("tof", 640, 480, {525, 525, 319.5, 239.5});
  info.rig.colour = {ColourCamera{CameraModel("colour", 640, 480, {525, 525, 319.5, 239.5}), Eigen::Isometry3d::Identity()}};
  {
    io::RecordingWriter w(folder, info);
    for (int i = 0; i < distinct; ++i) w.addFrame(makeFrame(i, info.rig));
    w.commit();
  }
  for (int i = distinct; i < frames; ++i)
    for (const auto& [sub, ext] : {std::pair<const char*, const char*>{"depth", ".tiff"}, {"amplitude", ".png"}, {"colour0", ".png"}}) {
      const fs::path from = fs::path(folder) / sub / io::frameFileName(i % distinct, ext), to = fs::path(folder) / sub / io::frameFileName(i, ext);
      std::error_code ec;
      fs::create_hard_link(from, to, ec);
      if (ec) fs::copy_file(from, to);  // a file system without hard links: the files are small
    }
  const std::string manifest = (fs::path(folder) / io::recordingManifestName()).string();
  nlohmann::json j = nlohmann::json::parse(serial::readFileBytes(manifest));
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < frames; ++i) rows.push_back({i * 33333333LL, i * 33333333LL + 1000000});
  j["frames"] = rows;
  j["frame_count"] = frames;
  serial::writeFileAtomic(manifest, j.dump());
}

double folderMiB(const fs::path& root) {
  // Bytes of distinct files: a file with n links counts 1/n each time it is met.
  double sum = 0;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file()) sum += static_cast<double>(e.file_size()) / static_cast<double>(e.hard_link_count());
  return sum / MiB;
}

TEST(ScrubMemory, TwentyThousandFramesStayWithinTheFrameCacheLimit) {
  // Every 20th frame is decoded going forward (a drag along the timeline of a long recording):
  // 1,000 frames, six times what the cache holds, in about a minute on a loaded machine; every
  // frame took 6 to 12 minutes at load 6 to 15, too long for the suite, with the same peak.
  constexpr int kFrames = 20000, kDistinct = 16, kStride = 20;
  memory::keepFreedFrameBuffers();  // as the workbench and tofcli start
  test::TempDir dir;
  const std::string folder = dir.str("long");
  writeLongRecording(folder, kFrames, kDistinct);
  std::printf("recording: %d frames (%d distinct, hard-linked), %.1f MiB on disk\n", kFrames, kDistinct,
              folderMiB(folder));

  // What writing the recording left in the heap goes back to the system, so it cannot hide
  // what scrubbing takes.
  malloc_trim(0);
  const std::size_t before = statusBytes("VmRSS");
  ASSERT_GT(before, 0u) << "no /proc/self/status here";
  const bool reset = resetPeakResident();

  const io::RecordingReader reader(folder);
  ASSERT_EQ(reader.frameCount(), kFrames);
  const std::size_t one = io::frameBytes(reader.readFrame(0));
  EXPECT_GT(one, 2 * MiB) << "each decoded frame is large (depth as float, amplitude, colour)";
  // The workbench's arrangement (ProjectController::showRecording): a process limit, of which
  // the cache gets what is left after what the process holds already and a reserve of 15 % of
  // the limit plus 160 MiB (frameCacheBudget).
  const std::size_t processLimit = 512 * MiB;
  const std::size_t limit = memory::frameCacheBudget(processLimit, before);
  io::FrameCache cache(reader, limit);

  // 1. Forward through the recording, waiting for each frame.
  long visited = 0;
  for (int i = 0; i < kFrames; i += kStride, ++visited) {
    const auto f = cache.get(i);
    ASSERT_EQ(f->depth.cols, 640);
  }
  // 2. Dragging the timeline back: tryGet never waits, frames arrive in the background.
  for (int i = kFrames - 1; i >= 0; i -= kStride) (void)cache.tryGet(i);
  // 3. Jumps (clicks on the timeline), each shown.
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> pick(0, kFrames - 1);
  for (int k = 0; k < 500; ++k) (void)cache.get(pick(rng));

  const io::FrameCacheStats s = cache.stats();
  const std::size_t peak = statusBytes("VmHWM"), after = statusBytes("VmRSS");
  const std::size_t grown = peak > before ? peak - before : 0;
  // Outside the cache's own count: the frame the loader is decoding and the file bytes it read,
  // the frame the caller holds after it was evicted, the 20,000-entry index, and the allocator's
  // slack (freed buffers of one size that the next of another size does not fit). Of the
  // workbench's reserve, the 15 % of the limit is for them, and that is the allowance; the
  // 160 MiB beside it is for what the workbench uses besides the cache (colour registration,
  // label images, GL: docs/reliability.md), which this test does not have. Measured: 35 MiB over
  // a 422 MiB cache; 171 MiB when frames were decoded on TBB's workers, which fails here.
  const std::size_t allowance = processLimit * 15 / 100;
  std::printf(
      "frame %.2f MiB; cache limit %.0f MiB (process limit %.0f MiB, resident before %.0f MiB); cache peak %.0f MiB, "
      "%d frames resident, %ld misses, %ld prefetched, %ld evicted\n"
      "peak resident growth %.0f MiB (VmHWM %.0f MiB%s), resident after %.0f MiB; allowed %.0f MiB (limit + %.0f MiB)\n",
      static_cast<double>(one) / MiB, static_cast<double>(limit) / MiB, static_cast<double>(processLimit) / MiB,
      static_cast<double>(before) / MiB, static_cast<double>(s.peakBytes) / MiB, s.residentFrames, s.misses, s.prefetched,
      s.evicted, static_cast<double>(grown) / MiB, static_cast<double>(peak) / MiB,
      reset ? ", reset before opening" : ", not resettable here: since the process started", static_cast<double>(after) / MiB,
      static_cast<double>(limit + allowance) / MiB, static_cast<double>(allowance) / MiB);
  EXPECT_LE(s.peakBytes, limit);
  EXPECT_GT(s.evicted, visited - static_cast<long>(limit / one)) << "the cache must have been full and evicting";
  EXPECT_LE(grown, limit + allowance) << "the workbench's promise: the whole process within its memory limit";
}

}  // namespace
}  // namespace tof
