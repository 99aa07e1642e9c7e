#pragma once
// Segmentation against ground truth: detections matched one-to-one to true objects at an
// intersection-over-union threshold (greedy, highest IoU first), as detection benchmarks count
// them. Precision = matched / detections, recall = matched / true objects.
#include <opencv2/core/mat.hpp>
#include <vector>

namespace tof::objects {

struct MatchCount {
  int detections = 0, truths = 0, matched = 0;
  double precision() const { return detections ? static_cast<double>(matched) / detections : 1.0; }  ///< 1 with nothing detected
  double recall() const { return truths ? static_cast<double>(matched) / truths : 1.0; }             ///< 1 with nothing to find
  MatchCount& operator+=(const MatchCount& o) {
    detections += o.detections, truths += o.truths, matched += o.matched;
    return *this;
  }
};

double boxIoU(const cv::Rect& a, const cv::Rect& b);

/// One matched pair: indices into the detected and true boxes, and their IoU.
struct BoxPair {
  int detection = -1, truth = -1;
  double iou = 0;
};
/// The pairs matchBoxes() counts (greedy by IoU, one-to-one, IoU >= minIoU), highest IoU first.
std::vector<BoxPair> matchBoxPairs(const std::vector<cv::Rect>& detected, const std::vector<cv::Rect>& truth, double minIoU = 0.5);

/// Boxes (pixels, inclusive extents as cv::Rect holds them).
MatchCount matchBoxes(const std::vector<cv::Rect>& detected, const std::vector<cv::Rect>& truth, double minIoU = 0.5);

/// Label images (CV_16UC1, 0 none, any ids): each detected region against each true instance by
/// mask IoU. `truthMinPixels` leaves out true instances with fewer visible pixels (hardly seen objects).
MatchCount matchMasks(const cv::Mat& detected, const cv::Mat& truth, double minIoU = 0.5, int truthMinPixels = 0);

}  // namespace tof::objects
