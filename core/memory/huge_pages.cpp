#include "core/memory/huge_pages.h"

#include <cstdint>
#include <opencv2/core/mat.hpp>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace tof::memory {

void adviseHugePages(void* data, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  if (!data || bytes < 2 * kHuge) return;
  const auto begin = reinterpret_cast<std::uintptr_t>(data), end = begin + bytes;
  const std::uintptr_t first = (begin + kHuge - 1) & ~(kHuge - 1), last = end & ~(kHuge - 1);
  // Advice only: where the kernel declines (THP off, not anonymous memory), nothing changes.
  if (last > first) (void)madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

cv::Mat hugePageMat(int rows, int cols, int type) {
  cv::Mat m(rows, cols, type);
  adviseHugePages(m.data, m.total() * m.elemSize());
  return m;
}

}  // namespace tof::memory
