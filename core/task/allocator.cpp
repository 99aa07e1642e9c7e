#include "core/task/allocator.h"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace tof {

void keepFreedFrameBuffers() {
#if defined(__GLIBC__)
  // 32 MB is the largest threshold glibc accepts on 64-bit (larger values are refused).
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024);
#endif
}

}  // namespace tof
