#pragma once
// Process-wide memory tuning for programs that process frame after frame.
#include <cstddef>

namespace tof::memory {

/// Frame-sized buffers (tens of MB at 640x480) are allocated and freed for every frame. By
/// default glibc serves them with fresh mmap'ed pages and returns them on free, so each frame
/// pays for tens of thousands of page faults (measured: a quarter of the time of preparing a
/// 640x480 frame on this machine). This serves blocks up to 256 MB from the heap, keeps freed ones there and grows the heap in 256 MB steps
/// of address space (measured: preparing a 640x480 frame 195 -> 70 ms).
/// Call once at the start of main(); it does nothing where glibc's mallopt is not available.
void keepFreedFrameBuffers();

/// The process's resident memory now, in bytes (Linux /proc/self/statm; 0 where unknown).
std::size_t residentBytes();

/// How much a frame cache may hold so that the whole process stays under `processLimit`
/// bytes of resident memory: the limit less what the process holds already (`baseline`) and
/// less a reserve of 15 % of the limit plus 160 MiB. The reserve is for what the process uses
/// beside the cached frames: decoding buffers and the allocator's slack, which grow with the
/// cache, and, in the workbench while it scrubs, colour registration's buffers, the label images
/// it keeps and GL buffers. Measured in the workbench scrubbing 640x480 frames: 120 to 290 MiB
/// besides a cache of 64 to 1,450 MiB (tof_workbench_latency --memory-limit, docs/reliability.md).
/// At least 64 MiB.
std::size_t frameCacheBudget(std::size_t processLimit, std::size_t baseline);

}  // namespace tof::memory
