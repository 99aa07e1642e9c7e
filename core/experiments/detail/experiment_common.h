#pragma once
// Core-internal: pieces the experiments (seed1, real) share.
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "core/features/feature_spec.h"

namespace tof::experiments::detail {

/// The label images with class `cls` made unlabelled (for models trained without background).
std::vector<cv::Mat> withoutClass(const std::vector<cv::Mat>& labels, std::uint16_t cls);

/// The spec of one table row: preset `preset` with the experiment's pool, subsampling and seed.
features::FeatureSpec rowSpec(const std::string& preset, int poolSize, int subsampling, std::uint64_t seed);

/// A table cell: `digits` decimals, "-" for NaN.
std::string cell(double v, int digits = 2);

}  // namespace tof::experiments::detail
