#pragma once
// Feature rows kept across retrainings: when a user paints a stroke, only the new pixels' node
// functions are evaluated; every pixel labelled before is read from here. The cache belongs to
// one pool (one FeatureSpec) and one list of frames: a pixel is keyed by its position in that
// list and its index on the ToF grid.
#include <cstdint>
#include <mutex>
#include <unordered_map>
#include <vector>

#include "core/features/frame_features.h"
#include "core/memory/huge_pages.h"

namespace tof::features {

class FeatureCache {
 public:
  explicit FeatureCache(const FeatureSpec& spec);

  const FeatureSpec& spec() const { return spec_; }
  const std::vector<NodeFunction>& pool() const { return pool_; }
  /// True if this cache serves `spec` (same groups, radii, pool size and seed).
  bool serves(const FeatureSpec& spec) const;

  /// The feature matrix of `pixels` (rows in their order), evaluating only the pixels not yet
  /// cached. `frames` must be the same list (same order) on every call; clear() otherwise.
  cv::Mat rows(const std::vector<FrameFeatures>& frames, const PixelSet& pixels, const JobControl& job = {});

  /// Forgets the rows of frame `frame` (its depth or preprocessing changed) or of everything.
  void dropFrame(int frame);
  void clear();
  size_t cachedPixels() const { return index_.size(); }

 private:
  FeatureSpec spec_;
  std::vector<NodeFunction> pool_;
  std::unordered_map<std::uint64_t, std::int64_t> index_;  ///< (frame << 32 | pixel) -> row in values_
  std::vector<float, memory::HugePageAllocator<float>> values_;    ///< rows of pool_.size() floats
  std::mutex mutex_;
};

}  // namespace tof::features
