// Reads past the end of a heap buffer, caught in the normal build: while a GuardPages object
// lives, every allocation of 4 KB or more through operator new (std::vector's) is placed so that
// it ends where an inaccessible page begins, as Electric Fence does. A read past the end is then
// a SIGSEGV in any build, not only under AddressSanitizer. Its own executable, since it replaces
// the global operator new and delete.
//
// Found by the asan preset (docs/reliability.md, Sanitizers): the surface's lattice search read
// the cloud's planes eight floats at a time (AVX2) with rows padded for four, up to 12 bytes
// past the last plane's end (Fpfh.OnTheLatticeItIsPclsFpfhOfTheDownsampledCloud and four more).
#include <gtest/gtest.h>
#include <sys/mman.h>
#include <unistd.h>

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <mutex>
#include <new>
#include <opencv2/core.hpp>
#include <vector>

#include "core/camera/camera_model.h"
#include "core/geometry/surface.h"
#include "tests/core/geometry/analytic_scene.h"
#include "tests/core/geometry/test_clouds.h"

namespace {

std::atomic<bool> guarding{false};

// The guarded blocks alive: block start -> its mapping (no allocation in here).
struct Guarded {
  void* block = nullptr;
  void* map = nullptr;
  std::size_t mapBytes = 0;
};
constexpr int kMaxGuarded = 4096;
Guarded guarded[kMaxGuarded];
std::mutex guardedMutex;
std::atomic<int> guardedAlive{0};  // none: operator delete does not look

void* guardedAlloc(std::size_t n) {
  const std::size_t page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  const std::size_t bytes = (n + 15) / 16 * 16;  // operator new's 16-byte alignment: n % 16 == 0 ends at the guard
  const std::size_t data = (bytes + page - 1) / page * page;
  void* map = ::mmap(nullptr, data + page, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (map == MAP_FAILED) return nullptr;
  char* guard = static_cast<char*>(map) + data;
  if (::mprotect(guard, page, PROT_NONE) != 0) {
    ::munmap(map, data + page);
    return nullptr;
  }
  void* block = guard - bytes;
  const std::lock_guard<std::mutex> lock(guardedMutex);
  for (auto& g : guarded)
    if (!g.block) {
      g = {block, map, data + page};
      ++guardedAlive;
      return block;
    }
  ::munmap(map, data + page);
  return nullptr;
}

bool guardedFree(void* p) {
  if (guardedAlive.load() == 0) return false;
  const std::lock_guard<std::mutex> lock(guardedMutex);
  for (auto& g : guarded)
    if (g.block == p) {
      ::munmap(g.map, g.mapBytes);
      g = {};
      --guardedAlive;
      return true;
    }
  return false;
}

/// Guards the allocations made while it lives (on any thread).
struct GuardPages {
  GuardPages() { guarding = true; }
  ~GuardPages() { guarding = false; }
  GuardPages(const GuardPages&) = delete;
  GuardPages& operator=(const GuardPages&) = delete;
};

}  // namespace

void* operator new(std::size_t n) {
  if (guarding.load(std::memory_order_relaxed) && n >= 4096)
    if (void* p = guardedAlloc(n)) return p;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  if (p && !guardedFree(p)) std::free(p);
}
void operator delete(void* p, std::size_t) noexcept { operator delete(p); }

namespace tof {
namespace {

TEST(GuardPages, AReadPastAGuardedBlockFaults) {
  // The guard itself: one float past a vector's end is a fault.
  EXPECT_DEATH(
      {
        GuardPages on;
        std::vector<float> v(4096, 1.0f);
        const float* volatile end = v.data() + v.size();  // volatile: the compiler cannot see the bound
        volatile float past = *end;
        (void)past;
      },
      "");
}

TEST(GuardPages, SurfaceOnALatticeReadsNothingPastItsPlanes) {
  // The large-frame FPFH tests' surface (the 640x480 analytic table-top on the 1 cm lattice of
  // every 2nd pixel) and the same at 320x240: every plane's last row ends at a guard page.
  for (const int width : {640, 320}) {
    const CameraModel cam = test::analyticCamera(width, width * 3 / 4);
    const cv::Mat points = test::analyticCloud(cam);
    geometry::SurfaceEvaluation e;
    e.latticeSpacing = 0.01;
    e.step = 2;
    geometry::SurfaceGeometry g;
    {
      GuardPages on;
      g = geometry::computeSurface(points, cam, geometry::SurfaceSettings{}, e);
    }
    EXPECT_GT(cv::countNonZero(g.normals.reshape(1) == g.normals.reshape(1)), 0) << width << ": no normal computed";
  }
}

}  // namespace
}  // namespace tof
