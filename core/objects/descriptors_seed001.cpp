// Seed 001's descriptors: Histogram of Depth, Shape Distribution, hue-saturation histogram and
// dense SIFT quantised on a codebook (the codebook itself: codebook.cpp).
#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error/errors.h"
#include "core/objects/codebook.h"
#include "core/objects/descriptors.h"
#include "core/objects/detail/descriptor_parts.h"

namespace tof::objects {
namespace detail {

Description histogramOfDepth(const SegmentedObject& o, const DescriptorSettings& s) {
  const std::vector<cv::Vec3f> pts = finitePoints(o);
  if (pts.empty()) return noData(o, s.hodBins, "histogram of depth: no points with a finite depth");
  double mean = 0;
  for (const auto& p : pts) mean += p[2];
  mean /= static_cast<double>(pts.size());
  std::vector<float> h(static_cast<size_t>(s.hodBins), 0.0f);
  const int half = s.hodBins / 2;
  for (const auto& p : pts) {
    // Bin 'half' is [-w/2, w/2) around the mean; the end bins take everything beyond.
    const double rel = (static_cast<double>(p[2]) - mean) / s.hodBinMetres;
    const double b = std::floor(rel + 0.5) + half;
    const int bin = static_cast<int>(std::clamp(b, 0.0, static_cast<double>(s.hodBins - 1)));
    h[static_cast<size_t>(bin)] += 1.0f;
  }
  normaliseToSumOne(h);
  return {h, true, ""};
}

Description shapeDistribution(const SegmentedObject& o, const DescriptorSettings& s) {
  const std::vector<cv::Vec3f> all = finitePoints(o);
  std::vector<cv::Vec3f> pts;
  for (size_t i = 0; i < all.size(); i += static_cast<size_t>(s.sdDecimation)) pts.push_back(all[i]);
  if (pts.size() < 2)
    return noData(o, s.sdBins,
                  "shape distribution: decimation by " + std::to_string(s.sdDecimation) + " leaves " +
                      std::to_string(pts.size()) + " of " + std::to_string(all.size()) +
                      " points, and a distance needs two");
  std::vector<double> h(static_cast<size_t>(s.sdBins), 0.0);
  const double inv = 1.0 / s.sdBinMetres;
  const int last = s.sdBins - 1;
  const size_t n = pts.size();
  for (size_t i = 0; i + 1 < n; ++i) {
    const cv::Vec3f a = pts[i];
    for (size_t j = i + 1; j < n; ++j) {
      const float dx = a[0] - pts[j][0], dy = a[1] - pts[j][1], dz = a[2] - pts[j][2];
      const double d = std::sqrt(static_cast<double>(dx * dx + dy * dy + dz * dz));
      const int bin = std::min(last, static_cast<int>(d * inv));
      h[static_cast<size_t>(bin)] += 1.0;
    }
  }
  const double pairs = static_cast<double>(n) * static_cast<double>(n - 1) / 2.0;
  std::vector<float> out(h.size());
  for (size_t i = 0; i < h.size(); ++i) out[i] = static_cast<float>(h[i] / pairs);
  return {out, true, ""};
}

Description hueSaturation(const SegmentedObject& o, const DescriptorSettings& s) {
  const int length = s.hueBins * s.saturationBins;
  if (!hasColour(o)) return noData(o, length, "hue-saturation histogram: no colour crop");
  cv::Mat hsv;
  cv::cvtColor(o.colourCrop, hsv, cv::COLOR_BGR2HSV);  // 8-bit: H in [0, 180), S in [0, 255]
  std::vector<float> h(static_cast<size_t>(length), 0.0f);
  for (int y = 0; y < hsv.rows; ++y) {
    const auto* px = hsv.ptr<cv::Vec3b>(y);
    const auto* m = o.colourMask.ptr<uchar>(y);
    for (int x = 0; x < hsv.cols; ++x) {
      if (!m[x]) continue;
      const int hb = std::min(s.hueBins - 1, px[x][0] * s.hueBins / 180);
      const int sb = std::min(s.saturationBins - 1, px[x][1] * s.saturationBins / 256);
      h[static_cast<size_t>(hb * s.saturationBins + sb)] += 1.0f;
    }
  }
  normaliseToSumOne(h);
  return {h, true, ""};
}

Description denseSiftWords(const SegmentedObject& o, const DescriptorSettings& s, const Codebook* codebook) {
  if (!codebook || codebook->empty())
    throw InvalidArgumentError(objectName(o) +
                               ": dense SIFT needs a codebook (train one with trainCodebook on the training "
                               "objects' dense SIFT descriptors; it is kept with the model)");
  if (codebook->size() != s.codebookWords)
    throw InvalidArgumentError(objectName(o) + ": the codebook has " + std::to_string(codebook->size()) +
                               " words but the settings ask for codebookWords = " + std::to_string(s.codebookWords));
  if (codebook->dimensions() != 128 || codebook->words.type() != CV_32FC1)
    throw InvalidArgumentError(objectName(o) + ": the codebook's words are not 128 floats (SIFT): " +
                               std::to_string(codebook->dimensions()) + " columns");
  const cv::Mat desc = denseSiftDescriptors(o, s);
  if (desc.empty())
    return noData(o, s.codebookWords,
                  hasColour(o) ? "dense SIFT: no grid keypoint on the colour mask" : "dense SIFT: no colour crop");
  return {bagOfWords(desc, *codebook), true, ""};
}

double colourPixelsPerMetre(const SegmentedObject& o) {
  if (o.mask.empty() || o.mask.type() != CV_8UC1 || o.cloud.type() != CV_32FC3 ||
      static_cast<int>(o.cloud.total()) != cv::countNonZero(o.mask))
    return 0;
  // On a pinhole grid X/Z = (u - cx) / f: row neighbours differ by exactly 1/f in X/Z.
  const cv::Mat cloud = o.cloud.isContinuous() ? o.cloud : o.cloud.clone();
  const auto* c = cloud.ptr<cv::Vec3f>();
  std::vector<double> steps;
  double zSum = 0;
  int zCount = 0;
  size_t k = 0;
  for (int y = 0; y < o.mask.rows; ++y) {
    const uchar* m = o.mask.ptr<uchar>(y);
    bool prevOk = false;
    double prev = 0;
    for (int x = 0; x < o.mask.cols; ++x) {
      if (!m[x]) {
        prevOk = false;
        continue;
      }
      const cv::Vec3f p = c[k++];
      const bool ok = std::isfinite(p[0]) && std::isfinite(p[2]) && p[2] > 0;
      if (ok) {
        const double xz = static_cast<double>(p[0]) / p[2];
        if (prevOk) steps.push_back(xz - prev);
        prev = xz;
        zSum += p[2];
        ++zCount;
      }
      prevOk = ok;
    }
  }
  if (steps.size() < 3 || zCount == 0) return 0;
  std::nth_element(steps.begin(), steps.begin() + static_cast<long>(steps.size() / 2), steps.end());
  const double step = steps[steps.size() / 2];
  if (!(step > 0)) return 0;
  const double depthFocal = 1.0 / step;
  const double ratio = std::sqrt(static_cast<double>(cv::countNonZero(o.colourMask)) / zCount);
  return depthFocal * ratio / (zSum / zCount);
}

}  // namespace detail

cv::Mat denseSiftDescriptors(const SegmentedObject& o, const DescriptorSettings& s) {
  s.validate();
  if (!detail::hasColour(o)) return {};
  double patchPx = s.siftPatchSize, stepPx = s.siftStep;
  if (s.siftPatchMetres > 0) {
    const double ppm = detail::colourPixelsPerMetre(o);
    if (ppm > 0) {
      patchPx = std::clamp(s.siftPatchMetres * ppm, 4.0, 512.0);
      stepPx = std::max(1.0, s.siftStep * patchPx / s.siftPatchSize);
    }
  }
  cv::Mat grey;
  cv::cvtColor(o.colourCrop, grey, cv::COLOR_BGR2GRAY);
  // Padding by one patch (edge pixels repeated) gives every keypoint its whole support, and
  // lets SIFT run on crops smaller than its smallest pyramid level.
  const int pad = static_cast<int>(std::ceil(patchPx));
  cv::Mat padded;
  cv::copyMakeBorder(grey, padded, pad, pad, pad, pad, cv::BORDER_REPLICATE);
  std::vector<cv::KeyPoint> kps;
  // OpenCV's SIFT descriptor covers 4 cells of 1.5 x size each: size = width / 6.
  const float kpSize = static_cast<float>(patchPx / 6.0);
  const double start = stepPx / 2;
  for (double fy = start; fy < grey.rows; fy += stepPx) {
    const int y = static_cast<int>(fy);
    const auto* m = o.colourMask.ptr<uchar>(y);
    for (double fx = start; fx < grey.cols; fx += stepPx) {
      const int x = static_cast<int>(fx);
      if (m[x]) kps.emplace_back(static_cast<float>(x + pad), static_cast<float>(y + pad), kpSize, 0.0f);
    }
  }
  if (kps.empty()) {
    // A crop smaller than the grid step (or a mask between the grid points): one keypoint at the
    // mask's centroid.
    cv::Moments mo = cv::moments(o.colourMask, true);
    if (mo.m00 <= 0) return {};
    int cx = static_cast<int>(mo.m10 / mo.m00), cy = static_cast<int>(mo.m01 / mo.m00);
    cx = std::clamp(cx, 0, grey.cols - 1);
    cy = std::clamp(cy, 0, grey.rows - 1);
    kps.emplace_back(static_cast<float>(cx + pad), static_cast<float>(cy + pad), kpSize, 0.0f);
  }
  cv::Ptr<cv::SIFT> sift = cv::SIFT::create();
  cv::Mat desc;
  sift->compute(padded, kps, desc);
  if (!desc.empty() && desc.type() != CV_32F) desc.convertTo(desc, CV_32F);
  return desc;
}

}  // namespace tof::objects
