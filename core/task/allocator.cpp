#include "core/task/allocator.h"

#include <cstdlib>  // defines __GLIBC__ where glibc is the C library

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace tof {

void keepFreedFrameBuffers() {
#if defined(__GLIBC__)
  // Large blocks from the heap rather than mmap, freed memory kept at the heap's top, and the
  // heap grown in large steps (address space only: pages cost nothing until touched).
  mallopt(M_MMAP_THRESHOLD, 256 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024);
  mallopt(M_TOP_PAD, 256 * 1024 * 1024);
#endif
}

}  // namespace tof
