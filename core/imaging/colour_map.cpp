#include "core/imaging/colour_map.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "core/error/errors.h"

namespace tof::imaging {
namespace {

std::vector<float> finiteValues(const cv::Mat& image) {
  std::vector<float> v;
  v.reserve(image.total());
  cv::Mat f;
  image.convertTo(f, CV_32F);
  const bool integer = CV_MAT_DEPTH(image.type()) < CV_32F;
  for (int y = 0; y < f.rows; ++y) {
    const float* row = f.ptr<float>(y);
    for (int x = 0; x < f.cols; ++x)
      if (std::isfinite(row[x]) && !(integer && row[x] == 0)) v.push_back(row[x]);
  }
  return v;
}

cv::Mat toUnit8(const cv::Mat& image, DisplayWindow w) {
  const double span = std::max(w.high - w.low, 1e-12);
  cv::Mat f;
  image.convertTo(f, CV_32F);
  cv::Mat out;
  f.convertTo(out, CV_8U, 255.0 / span, -w.low * 255.0 / span);  // saturates outside the window
  return out;
}

}  // namespace

DisplayWindow percentileWindow(const cv::Mat& image, double lowPercent, double highPercent) {
  if (image.channels() != 1) throw InvalidArgumentError("percentileWindow needs a single-channel image");
  std::vector<float> v = finiteValues(image);
  if (v.empty()) return {0, 1};
  auto at = [&](double pct) {
    const size_t k = static_cast<size_t>(std::clamp(pct, 0.0, 100.0) / 100.0 * static_cast<double>(v.size() - 1));
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    return static_cast<double>(v[k]);
  };
  DisplayWindow w{at(lowPercent), at(highPercent)};
  if (w.high <= w.low) w.high = w.low + 1e-3;
  return w;
}

cv::Mat renderDepth(const cv::Mat& depth, DisplayWindow w, cv::Vec3b invalid) {
  if (depth.type() != CV_32FC1) throw InvalidArgumentError("renderDepth needs a CV_32FC1 depth image");
  cv::Mat u8 = toUnit8(depth, w), out;
  cv::applyColorMap(u8, out, cv::COLORMAP_TURBO);
  for (int y = 0; y < depth.rows; ++y) {
    const float* d = depth.ptr<float>(y);
    auto* o = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < depth.cols; ++x)
      if (!std::isfinite(d[x])) o[x] = invalid;
  }
  return out;
}

cv::Mat renderGrey(const cv::Mat& image, DisplayWindow w) {
  if (image.channels() != 1) throw InvalidArgumentError("renderGrey needs a single-channel image");
  cv::Mat out;
  cv::cvtColor(toUnit8(image, w), out, cv::COLOR_GRAY2BGR);
  return out;
}

cv::Mat renderLabels(const cv::Mat& labels, const labels::ClassTable& classes) {
  if (labels.type() != CV_16UC1) throw InvalidArgumentError("renderLabels needs a CV_16UC1 label image");
  cv::Mat out(labels.size(), CV_8UC3, cv::Scalar(0, 0, 0));
  for (int y = 0; y < labels.rows; ++y) {
    const auto* l = labels.ptr<std::uint16_t>(y);
    auto* o = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < labels.cols; ++x)
      if (const labels::ClassInfo* c = l[x] ? classes.find(l[x]) : nullptr) o[x] = cv::Vec3b(c->colour.b, c->colour.g, c->colour.r);
  }
  return out;
}

}  // namespace tof::imaging
