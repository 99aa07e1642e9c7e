#include "core/experiments/detail/experiment_common.h"

#include <cmath>
#include <cstdio>

namespace tof::experiments::detail {

std::vector<cv::Mat> withoutClass(const std::vector<cv::Mat>& labels, std::uint16_t cls) {
  std::vector<cv::Mat> out;
  for (const cv::Mat& t : labels) {
    cv::Mat l = t.clone();
    l.setTo(0, t == cls);
    out.push_back(l);
  }
  return out;
}

features::FeatureSpec rowSpec(const std::string& preset, int poolSize, int subsampling, std::uint64_t seed) {
  features::FeatureSpec spec = features::presetSpec(preset);
  spec.poolSize = poolSize;
  spec.subsampling = subsampling;
  spec.seed = seed;
  return spec;
}

std::string cell(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

}  // namespace tof::experiments::detail
