#include "core/memory/allocator.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>  // defines __GLIBC__ where glibc is the C library

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace tof::memory {

void keepFreedFrameBuffers() {
#if defined(__GLIBC__)
  // Large blocks from the heap rather than mmap, freed memory kept at the heap's top, and the
  // heap grown in large steps (address space only: pages cost nothing until touched).
  mallopt(M_MMAP_THRESHOLD, 256 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024);
  mallopt(M_TOP_PAD, 256 * 1024 * 1024);
#endif
}

std::size_t residentBytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0;
  unsigned long pages = 0, resident = 0;
  const int n = std::fscanf(f, "%lu %lu", &pages, &resident);
  std::fclose(f);
  return n == 2 ? static_cast<std::size_t>(resident) * static_cast<std::size_t>(sysconf(_SC_PAGESIZE)) : 0;
}

std::size_t frameCacheBudget(std::size_t processLimit, std::size_t baseline) {
  const std::size_t floor = std::size_t(64) << 20;
  const double reserve = 0.15 * static_cast<double>(processLimit) + static_cast<double>(std::size_t(160) << 20);
  const double usable = static_cast<double>(processLimit) - reserve - static_cast<double>(baseline);
  return std::max(floor, usable > 0 ? static_cast<std::size_t>(usable) : std::size_t(0));
}

}  // namespace tof::memory
