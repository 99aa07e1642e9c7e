#pragma once
// Transparent huge pages for the big matrices of training (feature matrices of hundreds of MB).
#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>

namespace cv {
class Mat;
}

namespace tof::memory {

/// Asks the kernel to back the untouched 2 MiB-aligned pages of [data, data + bytes) with
/// transparent huge pages (Linux madvise MADV_HUGEPAGE; the system's setting here is "madvise").
/// A matrix touched 4 KiB at a time costs a page fault per 4 KiB and, read at scattered rows, a
/// TLB miss per row; with 2 MiB pages both are rare (measured: the seed's configuration on 224
/// frames trained 1.53x faster). Does nothing for blocks under 4 MiB or where unsupported.
void adviseHugePages(void* data, std::size_t bytes);

/// A rows x cols matrix of `type`, not initialised, its memory advised as above.
cv::Mat hugePageMat(int rows, int cols, int type);

/// For containers that grow to hundreds of MB (the feature cache's store): blocks of 4 MiB and
/// more aligned to 2 MiB and advised as above, smaller ones as std::allocator gives them.
template <class T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kHugeBlock) return std::allocator<T>().allocate(n);
    void* p = std::aligned_alloc(kHugePage, (bytes + kHugePage - 1) / kHugePage * kHugePage);
    if (!p) throw std::bad_alloc();
    adviseHugePages(p, bytes);
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kHugeBlock)
      std::allocator<T>().deallocate(p, n);
    else
      std::free(p);
  }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const noexcept { return true; }
  template <class U>
  bool operator!=(const HugePageAllocator<U>&) const noexcept { return false; }

 private:
  static constexpr std::size_t kHugePage = std::size_t{2} << 20, kHugeBlock = 2 * kHugePage;
};

}  // namespace tof::memory
