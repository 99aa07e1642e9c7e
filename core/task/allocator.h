#pragma once
// Process-wide memory tuning for programs that process frame after frame.
namespace tof {

/// Frame-sized buffers (tens of MB at 640x480) are allocated and freed for every frame. By
/// default glibc serves them with fresh mmap'ed pages and returns them on free, so each frame
/// pays for tens of thousands of page faults (measured: a quarter of the time of preparing a
/// 640x480 frame on this machine). This keeps freed blocks up to 32 MB (glibc's limit) in the heap for reuse.
/// Call once at the start of main(); it does nothing where glibc's mallopt is not available.
void keepFreedFrameBuffers();

}  // namespace tof
