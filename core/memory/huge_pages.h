#pragma once
// Transparent huge pages for the big matrices of training (feature matrices of hundreds of MB).
#include <cstddef>

namespace cv {
class Mat;
}

namespace tof {

/// Asks the kernel to back the untouched 2 MiB-aligned pages of [data, data + bytes) with
/// transparent huge pages (Linux madvise MADV_HUGEPAGE; the system's setting here is "madvise").
/// A matrix touched 4 KiB at a time costs a page fault per 4 KiB and, read at scattered rows, a
/// TLB miss per row; with 2 MiB pages both are rare (measured: the seed's configuration on 224
/// frames trained 1.53x faster). Does nothing for blocks under 4 MiB or where unsupported.
void adviseHugePages(void* data, std::size_t bytes);

/// A rows x cols matrix of `type`, not initialised, its memory advised as above.
cv::Mat hugePageMat(int rows, int cols, int type);

}  // namespace tof
