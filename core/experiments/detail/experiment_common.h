#pragma once
// Core-internal: pieces the experiments (seed1, real) share.
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

namespace tof::experiments::detail {

/// The label images with class `cls` made unlabelled (for models trained without background).
std::vector<cv::Mat> withoutClass(const std::vector<cv::Mat>& labels, std::uint16_t cls);

/// A table cell: `digits` decimals, "-" for NaN.
std::string cell(double v, int digits = 2);

}  // namespace tof::experiments::detail
