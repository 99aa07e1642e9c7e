#pragma once
// FNV-1a 64-bit digests: training-data fingerprints in model provenance and integrity checks of
// stored documents. Not cryptographic.
#include <cstddef>
#include <cstdint>
#include <string>

namespace tof {

constexpr std::uint64_t kFnvOffset = 1469598103934665603ull;

/// Continues the digest `h` over `bytes` bytes.
std::uint64_t fnv1a(const void* data, size_t bytes, std::uint64_t h = kFnvOffset);
/// 16 lower-case hex digits.
std::string hex64(std::uint64_t v);

}  // namespace tof
