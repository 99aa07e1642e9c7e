#pragma once
// Hand-offs between threads that ThreadSanitizer cannot see, told to it (scripts/check-sanitizers.sh
// tsan, docs/reliability.md). A library that is not built with TSan (Debian's Qt, oneTBB) orders
// the threads it hands work between with futexes and atomics of its own, so TSan sees a worker
// write what another thread later reads with nothing between them and reports a data race that
// is not one. Where our code hands work through such a library, the sending side calls
// `tsanHandOver(key)` after the last write the receiver relies on and the receiving side
// `tsanTakeOver(key)` before its first read, with the same key (an address both know, one per
// hand-off where that is cheap, so that unrelated work stays unordered and real races between
// them are still found). `TsanIgnoredWrites` covers the library call itself (the closure it
// copies into its own task or event, which the receiver then reads): writes in its scope are not
// recorded, so neither side's access to that copy is reported.
//
// In a build without TSan every one of these is empty and costs nothing.

#if defined(__SANITIZE_THREAD__)
#define TOF_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define TOF_TSAN 1
#endif
#endif

#if defined(TOF_TSAN)
#include <sanitizer/tsan_interface.h>
extern "C" void AnnotateIgnoreWritesBegin(const char* file, int line);
extern "C" void AnnotateIgnoreWritesEnd(const char* file, int line);
#endif

namespace tof {

/// True in a ThreadSanitizer build.
#if defined(TOF_TSAN)
constexpr bool kTsanBuild = true;
#else
constexpr bool kTsanBuild = false;
#endif

/// The sending side of a hand-off: what this thread wrote so far happens before what a thread
/// reads after `tsanTakeOver` of the same key.
inline void tsanHandOver(const void* key) {
#if defined(TOF_TSAN)
  __tsan_release(const_cast<void*>(key));
#else
  (void)key;
#endif
}

/// The receiving side of a hand-off (see tsanHandOver).
inline void tsanTakeOver(const void* key) {
#if defined(TOF_TSAN)
  __tsan_acquire(const_cast<void*>(key));
#else
  (void)key;
#endif
}

/// While it lives, this thread's writes are not recorded by TSan: for the call into a library
/// that copies a closure into memory another thread reads through the library.
class TsanIgnoredWrites {
 public:
#if defined(TOF_TSAN)
  TsanIgnoredWrites() { AnnotateIgnoreWritesBegin(__FILE__, __LINE__); }
  ~TsanIgnoredWrites() { AnnotateIgnoreWritesEnd(__FILE__, __LINE__); }
#else
  TsanIgnoredWrites() {}  // user-provided: a scope object, not an unused variable
#endif
  TsanIgnoredWrites(const TsanIgnoredWrites&) = delete;
  TsanIgnoredWrites& operator=(const TsanIgnoredWrites&) = delete;
};

}  // namespace tof
