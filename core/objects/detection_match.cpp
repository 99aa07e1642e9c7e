#include "core/objects/detection_match.h"

#include <algorithm>
#include <map>
#include <tuple>

#include "core/error/errors.h"

namespace tof::objects {
namespace {

/// Greedy one-to-one assignment over candidate pairs (iou, detection, truth).
std::vector<BoxPair> assignPairs(std::vector<std::tuple<double, int, int>>& pairs, int detections, int truths, double minIoU) {
  std::sort(pairs.begin(), pairs.end(), [](const auto& a, const auto& b) { return std::get<0>(a) > std::get<0>(b); });
  std::vector<char> usedD(static_cast<size_t>(detections), 0), usedT(static_cast<size_t>(truths), 0);
  std::vector<BoxPair> out;
  for (const auto& [iou, d, t] : pairs) {
    if (iou < minIoU) break;
    if (usedD[static_cast<size_t>(d)] || usedT[static_cast<size_t>(t)]) continue;
    usedD[static_cast<size_t>(d)] = usedT[static_cast<size_t>(t)] = 1;
    out.push_back({d, t, iou});
  }
  return out;
}

int assign(std::vector<std::tuple<double, int, int>>& pairs, int detections, int truths, double minIoU) {
  return static_cast<int>(assignPairs(pairs, detections, truths, minIoU).size());
}

}  // namespace

double boxIoU(const cv::Rect& a, const cv::Rect& b) {
  const double inter = (a & b).area();
  const double uni = static_cast<double>(a.area()) + b.area() - inter;
  return uni > 0 ? inter / uni : 0.0;
}

std::vector<BoxPair> matchBoxPairs(const std::vector<cv::Rect>& detected, const std::vector<cv::Rect>& truth, double minIoU) {
  std::vector<std::tuple<double, int, int>> pairs;
  for (size_t d = 0; d < detected.size(); ++d)
    for (size_t t = 0; t < truth.size(); ++t) {
      const double iou = boxIoU(detected[d], truth[t]);
      if (iou > 0) pairs.emplace_back(iou, static_cast<int>(d), static_cast<int>(t));
    }
  return assignPairs(pairs, static_cast<int>(detected.size()), static_cast<int>(truth.size()), minIoU);
}

MatchCount matchBoxes(const std::vector<cv::Rect>& detected, const std::vector<cv::Rect>& truth, double minIoU) {
  MatchCount c;
  c.detections = static_cast<int>(detected.size());
  c.truths = static_cast<int>(truth.size());
  c.matched = static_cast<int>(matchBoxPairs(detected, truth, minIoU).size());
  return c;
}

MatchCount matchMasks(const cv::Mat& detected, const cv::Mat& truth, double minIoU, int truthMinPixels) {
  if (detected.type() != CV_16UC1 || truth.type() != CV_16UC1 || detected.size() != truth.size())
    throw InvalidArgumentError("matchMasks needs two CV_16UC1 label images of one size");
  std::map<int, long> areaD, areaT;
  std::map<std::pair<int, int>, long> overlap;
  for (int y = 0; y < truth.rows; ++y) {
    const auto* d = detected.ptr<std::uint16_t>(y);
    const auto* t = truth.ptr<std::uint16_t>(y);
    for (int x = 0; x < truth.cols; ++x) {
      if (d[x]) ++areaD[d[x]];
      if (t[x]) ++areaT[t[x]];
      if (d[x] && t[x]) ++overlap[{d[x], t[x]}];
    }
  }
  std::map<int, int> idxD, idxT;
  for (const auto& [id, a] : areaD) idxD.emplace(id, static_cast<int>(idxD.size()));
  for (const auto& [id, a] : areaT)
    if (a >= truthMinPixels) idxT.emplace(id, static_cast<int>(idxT.size()));
  MatchCount c;
  c.detections = static_cast<int>(idxD.size());
  c.truths = static_cast<int>(idxT.size());
  std::vector<std::tuple<double, int, int>> pairs;
  for (const auto& [key, inter] : overlap) {
    if (!idxT.count(key.second)) continue;
    const double iou = static_cast<double>(inter) / static_cast<double>(areaD[key.first] + areaT[key.second] - inter);
    pairs.emplace_back(iou, idxD[key.first], idxT[key.second]);
  }
  c.matched = assign(pairs, c.detections, c.truths, minIoU);
  return c;
}

}  // namespace tof::objects
