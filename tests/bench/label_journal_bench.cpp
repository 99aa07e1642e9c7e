// The label journal's cost where the user feels it: appends of brush pieces (radius 8 px on the
// Azure Kinect's 640x576 grid) at a brush's pace on one thread, the GUI thread's part, while another
// checkpoints after every stroke of 40 pieces, as the writing lane does; beside them the label PNG
// save the lane makes for each stroke. Prints the appends' mean, 99th percentile and slowest.
//   tof_label_journal_bench [folder]   (default: a fresh folder under /tmp, removed after)
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>
#include "core/labels/label_journal.h"
#include "core/labels/label_edit.h"
#include "core/io/image_io.h"
using namespace tof;
int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : (std::filesystem::temp_directory_path() / "tof_label_journal_bench").string();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  cv::Mat labels = cv::Mat::zeros(576, 640, CV_16UC1);
  tof::labels::LabelJournal j(tof::labels::labelJournalPath(dir));
  using clk = std::chrono::steady_clock;
  std::vector<double> us;
  double pngMs = 0;
  std::atomic<std::uint64_t> ask{0};
  std::atomic<bool> done{false};
  std::thread lane([&] {
    std::uint64_t seen = 0;
    while (!done) {
      const std::uint64_t a = ask.load();
      if (a > seen) {
        seen = a;
        j.checkpoint(a);
      } else {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
    }
  });
  for (int s = 0; s < 40; ++s) {
    for (int k = 0; k < 40; ++k) {
      tof::labels::LabelEdit e = tof::labels::paintStroke(labels, {{40 + k * 12, 60 + s * 12}, {46 + k * 12, 62 + s * 12}}, 8, static_cast<std::uint16_t>(1 + s % 3));
      e.frame = 0;
      const tof::labels::JournalEdit je = tof::labels::journalEditOf("azure", 640, 576, e);
      auto t0 = clk::now();
      j.append(je);
      us.push_back(std::chrono::duration<double, std::micro>(clk::now() - t0).count());
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    const auto p0 = clk::now();
    tof::io::writeImageAtomic(dir + "/000000.png", labels);  // what the lane writes for the stroke
    pngMs += std::chrono::duration<double, std::milli>(clk::now() - p0).count();
    ask = j.lastSequence();
  }
  done = true;
  lane.join();
  std::sort(us.begin(), us.end());
  double sum = 0;
  for (double v : us) sum += v;
  std::printf("%zu appends during %llu checkpoints: mean %.1f us, 99th percentile %.1f us, slowest %.1f us; label PNG save %.2f ms a stroke\n",
              us.size(), static_cast<unsigned long long>(j.syncCount()), sum / static_cast<double>(us.size()), us[us.size() * 99 / 100], us.back(),
              pngMs / 40);
  std::filesystem::remove_all(dir);
}
