#pragma once
// 64-bit digests, not cryptographic: FNV-1a for the integrity checks of stored documents (small,
// and the stored values must stay comparable), XXH3 for fingerprints of large buffers such as a
// model's training data (FNV-1a takes one dependent multiply per byte: ~40 ms for a 32 MB
// feature matrix, XXH3 ~2 ms).
#include <cstddef>
#include <cstdint>
#include <string>

namespace tof::serial {

/// FNV-1a 64's offset basis.
constexpr std::uint64_t kFnvOffset = 14695981039346656037ull;
/// The basis the model files' content digests have used from the first one on: a digit short of
/// FNV-1a's (an old slip), kept so that every stored model still verifies.
constexpr std::uint64_t kModelDigestBasis = 1469598103934665603ull;

/// Continues the digest `h` over `bytes` bytes.
std::uint64_t fnv1a(const void* data, size_t bytes, std::uint64_t h = kFnvOffset);
/// XXH3-64 (xxHash 0.8) of `bytes` bytes with `seed`.
std::uint64_t xxh3(const void* data, size_t bytes, std::uint64_t seed = 0);
/// 16 lower-case hex digits.
std::string hex64(std::uint64_t v);

}  // namespace tof::serial
