#include "app/tofcli/recording_bench.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>
#include <vector>

#include "core/error/errors.h"
#include "core/serial/atomic_file.h"
#include "core/io/frame_cache.h"
#include "core/io/recording.h"
#include "core/memory/allocator.h"

namespace fs = std::filesystem;

namespace tofcli {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

double peakRssMiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;  // kilobytes on Linux
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5))];
}

// A Kinect-like frame: a slanted wall, a ball that moves with the frame number, noise.
tof::io::Frame makeFrame(int i, const tof::Rig& rig, std::mt19937& rng) {
  const int W = rig.tof.width(), H = rig.tof.height();
  std::normal_distribution<float> noise(0.0f, 0.003f);
  tof::io::Frame f;
  f.depth.create(H, W, CV_32FC1);
  f.amplitude.create(H, W, CV_16UC1);
  cv::Mat colour(H, W, CV_8UC3);
  const double bx = W * (0.3 + 0.4 * std::sin(i * 0.1)), by = H * 0.5, br = H * 0.2;
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const double r = std::hypot(u - bx, v - by);
      double z = 2.0 + 0.001 * u;
      if (r < br) z = 1.2 - 0.3 * std::sqrt(1 - (r / br) * (r / br));
      const bool hole = (u * 7 + v * 13 + i) % 97 == 0;
      f.depth.at<float>(v, u) = hole ? NAN : static_cast<float>(z) + noise(rng);
      f.amplitude.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(std::min(65535.0, 9000.0 / (z * z)));
      colour.at<cv::Vec3b>(v, u) = r < br ? cv::Vec3b(30, 60, 200) : cv::Vec3b(static_cast<uchar>(u / 3), 140, static_cast<uchar>(v / 2));
    }
  f.colour = {colour};
  f.tofTimestampNs = i * 33333333LL;
  f.colourTimestampNs = {f.tofTimestampNs + 1000000};
  return f;
}

void generate(const std::string& folder, int frames, int distinct) {
  tof::io::RecordingInfo info;
  info.name = "generated long recording";
  info.description = "tofcli bench recording: " + std::to_string(distinct) + " distinct frames hard-linked to " +
                     std::to_string(frames);
  info.depthEncoding = tof::io::DepthEncoding::Uint16PngMm;
  info.rig.name = "640x480 RGB-D";
  info.rig.tof = tof::CameraModel("tof", 640, 480, {525, 525, 319.5, 239.5});
  info.rig.colour = {tof::ColourCamera{tof::CameraModel("colour", 640, 480, {525, 525, 319.5, 239.5}), Eigen::Isometry3d::Identity()}};
  std::mt19937 rng(7);
  {
    tof::io::RecordingWriter w(folder, info);
    for (int i = 0; i < distinct; ++i) w.addFrame(makeFrame(i, info.rig, rng));
    w.commit();
  }
  // The other frames share the distinct frames' files; the index lists all of them.
  for (int i = distinct; i < frames; ++i)
    for (const auto& [sub, ext] : {std::pair<const char*, const char*>{"depth", ".png"}, {"amplitude", ".png"}, {"colour0", ".png"}})
      fs::create_hard_link(fs::path(folder) / sub / tof::io::frameFileName(i % distinct, ext),
                           fs::path(folder) / sub / tof::io::frameFileName(i, ext));
  const std::string manifest = (fs::path(folder) / tof::io::recordingManifestName()).string();
  nlohmann::json j = nlohmann::json::parse(tof::serial::readFileBytes(manifest));
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < frames; ++i) rows.push_back({i * 33333333LL, i * 33333333LL + 1000000});
  j["frames"] = rows;
  j["frame_count"] = frames;
  tof::serial::writeFileAtomic(manifest, j.dump(1));
}

}  // namespace

void benchRecording(int frames, std::size_t memoryLimit, const std::string& folderArg) {
  const bool temporary = folderArg.empty();
  const fs::path folder = temporary ? fs::temp_directory_path() / ("tofcli-bench-recording-" + std::to_string(::getpid()))
                                    : fs::path(folderArg);
  struct Cleanup {
    fs::path p;
    bool on;
    ~Cleanup() {
      std::error_code ec;
      if (on) fs::remove_all(p, ec);
    }
  } cleanup{folder, temporary};
  if (fs::exists(folder)) throw tof::WriteError(folder.string(), "exists; give a new folder for the generated recording");
  std::printf("\nrecording: %d frames of 640x480 depth (16-bit PNG mm) + amplitude + colour, memory limit %.0f MiB\n", frames,
              memoryLimit / 1048576.0);
  auto t = Clock::now();
  generate(folder.string(), frames, std::min(frames, 64));
  std::printf("  generated in %.1f s (64 distinct frames, hard-linked)\n", msSince(t) / 1000.0);

  std::vector<double> opens;
  for (int k = 0; k < 5; ++k) {
    t = Clock::now();
    const tof::io::RecordingReader r(folder.string());
    opens.push_back(msSince(t));
  }
  const tof::io::RecordingReader reader(folder.string());
  std::printf("  open (index only): median %.0f ms of 5 (target < 2000 ms)\n", percentile(opens, 0.5));

  const std::size_t cacheBytes = tof::memory::frameCacheBudget(memoryLimit, tof::memory::residentBytes());
  std::printf("  process holds %.0f MiB; frame cache budget %.0f MiB\n", tof::memory::residentBytes() / 1048576.0,
              cacheBytes / 1048576.0);
  tof::io::FrameCache cache(reader, cacheBytes);
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> pick(0, frames - 1);
  // Jumps as a user makes them (a click on the timeline every 100 ms), and back to back (each
  // jump then also waits for the neighbour the loader is prefetching).
  for (const int pauseMs : {100, 0}) {
    std::vector<double> random;
    for (int k = 0; k < 100; ++k) {
      const int i = pick(rng);
      t = Clock::now();
      (void)cache.get(i);
      random.push_back(msSince(t));
      std::this_thread::sleep_for(std::chrono::milliseconds(pauseMs));
    }
    std::printf("  random frame, %s (read + decode, page cache warm): median %.1f ms, 95th percentile %.1f ms\n",
                pauseMs ? "one jump per 100 ms" : "back to back", percentile(random, 0.5), percentile(random, 0.95));
  }

  // Playback at 30 frames per second: how long does each step wait for its frame?
  std::vector<double> waits;
  const int start = pick(rng) % std::max(1, frames - 400);
  for (int i = start; i < std::min(frames, start + 300); ++i) {
    const auto frameStart = Clock::now();
    (void)cache.get(i);
    waits.push_back(msSince(frameStart));
    std::this_thread::sleep_until(frameStart + std::chrono::microseconds(33333));
  }
  const long stalls = std::count_if(waits.begin(), waits.end(), [](double w) { return w > 16.0; });
  std::printf("  playback at 30 fps with prefetch: median wait %.2f ms, 95th percentile %.2f ms, %ld of %zu steps over 16 ms\n",
              percentile(waits, 0.5), percentile(waits, 0.95), stalls, waits.size());

  // Fill the cache to its limit: random frames until it has evicted plenty.
  t = Clock::now();
  const std::size_t one = tof::io::frameBytes(*cache.get(0));
  const long fill = static_cast<long>(std::min<std::size_t>(static_cast<std::size_t>(frames), cacheBytes / one + 200));
  for (long k = 0; k < fill; ++k) (void)cache.get(pick(rng));
  const tof::io::FrameCacheStats s = cache.stats();
  std::printf("  after %ld random frames (%.1f s): cache holds %d frames, %.0f MiB (peak %.0f MiB, budget %.0f MiB), %ld evicted\n",
              fill, msSince(t) / 1000.0, s.residentFrames, s.residentBytes / 1048576.0, s.peakBytes / 1048576.0,
              cacheBytes / 1048576.0, s.evicted);
  std::printf("  peak resident memory of the process: %.0f MiB (limit %.0f MiB)\n", peakRssMiB(), memoryLimit / 1048576.0);
}

}  // namespace tofcli
