// Huge pages for training's big matrices and the feature cache's store: their memory is backed by
// 2 MiB pages once touched, wherever the system offers transparent huge pages on request.
#include "core/memory/huge_pages.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <numeric>
#include <opencv2/core.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

std::string thpMode() {
  std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string s;
  std::getline(in, s);
  return s;  // e.g. "always [madvise] never"
}

/// AnonHugePages (kB) of the mapping holding `address`, from /proc/self/smaps; -1 if not found.
long hugeKbAt(const void* address) {
  std::ifstream in("/proc/self/smaps");
  const auto a = reinterpret_cast<std::uintptr_t>(address);
  bool inside = false;
  for (std::string line; std::getline(in, line);) {
    std::uintptr_t begin = 0, end = 0;
    char dash = 0;
    std::istringstream head(line);
    if (head >> std::hex >> begin >> dash >> end && dash == '-') {
      inside = begin <= a && a < end;
      continue;
    }
    if (inside && line.rfind("AnonHugePages:", 0) == 0) return std::stol(line.substr(14));
  }
  return -1;
}

}  // namespace

TEST(HugePages, ATouchedMatrixIsBackedByHugePages) {
  const std::string mode = thpMode();
  if (mode.find("[never]") != std::string::npos || mode.empty())
    GTEST_SKIP() << "transparent huge pages are off here ('" << mode << "')";
  // 48 MiB, as a feature matrix of 12k pixels x 1000 functions.
  cv::Mat m = tof::memory::hugePageMat(12000, 1000, CV_32FC1);
  ASSERT_EQ(m.rows, 12000);
  ASSERT_EQ(m.cols, 1000);
  ASSERT_EQ(m.type(), CV_32FC1);
  m.setTo(1.5f);
  EXPECT_EQ(cv::sum(m)[0], 1.5 * 12000 * 1000);
  // The kernel may decline a page when memory is fragmented; most of 48 MiB still comes huge.
  EXPECT_GE(hugeKbAt(m.ptr(6000)), 16 * 1024) << "THP mode: " << mode;
}

TEST(HugePages, AGrownVectorIsBackedByHugePages) {
  const std::string mode = thpMode();
  if (mode.find("[never]") != std::string::npos || mode.empty())
    GTEST_SKIP() << "transparent huge pages are off here ('" << mode << "')";
  // Grown as the feature cache's store grows: by resizing, reallocating on the way.
  std::vector<float, tof::memory::HugePageAllocator<float>> store;
  for (int step = 0; step < 12; ++step) store.resize(store.size() + 1000000, static_cast<float>(step));
  EXPECT_EQ(store[11999999], 11.0f);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(store.data()) % (2u << 20), 0u);
  EXPECT_GE(hugeKbAt(store.data() + 6000000), 16 * 1024) << "THP mode: " << mode;
  std::vector<int, tof::memory::HugePageAllocator<int>> small(100, 3);  // from std::allocator
  EXPECT_EQ(std::accumulate(small.begin(), small.end(), 0), 300);
}

TEST(HugePages, SmallAndEmptyBlocksAreLeftAlone) {
  tof::memory::adviseHugePages(nullptr, 0);
  cv::Mat small = tof::memory::hugePageMat(10, 10, CV_8UC1);
  small.setTo(7);
  EXPECT_EQ(cv::countNonZero(small), 100);
  const cv::Mat empty = tof::memory::hugePageMat(0, 0, CV_32FC1);
  EXPECT_TRUE(empty.empty());
}
