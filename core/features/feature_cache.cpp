#include "core/features/feature_cache.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstring>

#include "core/error/errors.h"
#include "core/memory/huge_pages.h"

namespace tof::features {
namespace {

bool sameSpec(const FeatureSpec& a, const FeatureSpec& b) {
  if (a.groups.size() != b.groups.size()) return false;
  for (size_t i = 0; i < a.groups.size(); ++i)
    if (a.groups[i].kind != b.groups[i].kind || a.groups[i].radius != b.groups[i].radius || a.groups[i].share != b.groups[i].share)
      return false;
  return a.poolSize == b.poolSize && a.seed == b.seed && a.subsampling == b.subsampling && a.fpfhRadius == b.fpfhRadius &&
         a.surface.radius == b.surface.radius && a.surface.neighbourhood == b.surface.neighbourhood &&
         a.surface.minNeighbours == b.surface.minNeighbours && a.surface.maxWindowHalf == b.surface.maxWindowHalf &&
         a.textureCamera == b.textureCamera && a.largeFrames == b.largeFrames;
}

}  // namespace

FeatureCache::FeatureCache(const FeatureSpec& spec) : spec_(spec), pool_(drawPool(spec)) {}

bool FeatureCache::serves(const FeatureSpec& spec) const { return sameSpec(spec_, spec); }

cv::Mat FeatureCache::rows(const std::vector<FrameFeatures>& frames, const PixelSet& pixels, const JobControl& job) {
  std::lock_guard<std::mutex> lock(mutex_);
  const size_t F = pool_.size();
  auto keyOf = [&](size_t i) {
    const int w = frames[static_cast<size_t>(pixels.frame[i])].width();
    return (static_cast<std::uint64_t>(pixels.frame[i]) << 32) | static_cast<std::uint32_t>(pixels.y[i] * w + pixels.x[i]);
  };
  // The pixels not seen before get rows at the end of the store, computed in parallel.
  for (size_t i = 0; i < pixels.size(); ++i)  // before any key is added
    if (pixels.frame[i] < 0 || pixels.frame[i] >= static_cast<int>(frames.size()))
      throw InvalidArgumentError("a pixel refers to a frame outside the list");
  PixelSet fresh;
  std::vector<std::int64_t> rowOf(pixels.size());
  for (size_t i = 0; i < pixels.size(); ++i) {
    const auto [it, added] = index_.emplace(keyOf(i), static_cast<std::int64_t>(values_.size() / std::max<size_t>(1, F) + fresh.size()));
    if (added) fresh.add(pixels.frame[i], pixels.x[i], pixels.y[i]);
    rowOf[i] = it->second;
  }
  cv::Mat computed;
  if (fresh.size() > 0) {
    try {
      computed = featureMatrix(pool_, frames, fresh, job);
      const auto* first = reinterpret_cast<const float*>(computed.data);
      values_.insert(values_.end(), first, first + fresh.size() * F);  // one pass, no zero-fill first
    } catch (...) {
      // Cancelled or failed: the new keys have no rows; forget them so the cache stays consistent.
      for (size_t i = 0; i < fresh.size(); ++i) {
        const int w = frames[static_cast<size_t>(fresh.frame[i])].width();
        index_.erase((static_cast<std::uint64_t>(fresh.frame[i]) << 32) | static_cast<std::uint32_t>(fresh.y[i] * w + fresh.x[i]));
      }
      throw;
    }
  }
  // Every pixel new (a first training): the computed rows are already the answer, in order.
  if (pixels.size() > 0 && fresh.size() == pixels.size()) return computed;
  cv::Mat out = memory::hugePageMat(static_cast<int>(pixels.size()), static_cast<int>(F), CV_32FC1);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, pixels.size(), 4096), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i != r.end(); ++i)
      std::memcpy(out.ptr<float>(static_cast<int>(i)), values_.data() + static_cast<size_t>(rowOf[i]) * F, F * sizeof(float));
  });
  return out;
}

void FeatureCache::dropFrame(int frame) {
  std::lock_guard<std::mutex> lock(mutex_);
  // Rows stay in the store (compacting would renumber the rest); only their keys go, so they are
  // recomputed when asked for again.
  for (auto it = index_.begin(); it != index_.end();)
    it = (static_cast<int>(it->first >> 32) == frame) ? index_.erase(it) : std::next(it);
}

void FeatureCache::clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  index_.clear();
  values_.clear();
  values_.shrink_to_fit();
}

}  // namespace tof::features
