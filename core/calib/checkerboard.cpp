#include "core/calib/checkerboard.h"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error/errors.h"
#include "core/imaging/colour_map.h"

namespace tof::calib {

void CheckerboardSpec::validate() const {
  if (cols < 2 || rows < 2) throw InvalidArgumentError("a checkerboard needs at least 2x2 inner corners");
  if (!(square > 0) || !std::isfinite(square)) throw InvalidArgumentError("the checkerboard square size must be positive");
}

std::vector<cv::Point3f> CheckerboardSpec::objectPoints() const {
  std::vector<cv::Point3f> pts;
  pts.reserve(static_cast<size_t>(cols * rows));
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      pts.emplace_back(static_cast<float>(c * square), static_cast<float>(r * square), 0.0f);
  return pts;
}

cv::Mat normaliseForDetection(const cv::Mat& image, double lowPercentile, double highPercentile) {
  cv::Mat grey;
  if (image.channels() == 3)
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else if (image.channels() == 1)
    grey = image;
  else
    throw InvalidArgumentError("checkerboard detection needs a grey or BGR image");
  if (grey.depth() == CV_8U && lowPercentile <= 0 && highPercentile >= 100) return grey;
  const DisplayWindow w = percentileWindow(grey, lowPercentile, highPercentile);
  cv::Mat out;
  grey.convertTo(out, CV_8U, 255.0 / (w.high - w.low), -w.low * 255.0 / (w.high - w.low));
  return out;
}

namespace {

/// Mean grey value in a small patch.
double patchMean(const cv::Mat& grey, cv::Point2f at, float radius) {
  const cv::Rect r(cv::Point(static_cast<int>(at.x - radius), static_cast<int>(at.y - radius)),
                   cv::Size(static_cast<int>(2 * radius) + 1, static_cast<int>(2 * radius) + 1));
  const cv::Rect clipped = r & cv::Rect(0, 0, grey.cols, grey.rows);
  return clipped.area() > 0 ? cv::mean(grey(clipped))[0] : 128.0;
}

/// One ordering for every camera that sees the board. Detectors may start from either end (a
/// 180-degree relabelling). On boards with an even number of squares one way and odd the
/// other (9x6 inner corners = 10x7 squares) the square outside the first corner is dark at
/// one end and light at the other, which fixes the order from the board itself; on symmetric
/// boards the first corner is taken nearer the image's top-left.
void orderCorners(std::vector<cv::Point2f>& corners, const cv::Mat& grey, const CheckerboardSpec& spec) {
  const bool asymmetric = ((spec.cols + 1) % 2) != ((spec.rows + 1) % 2);
  if (asymmetric) {
    const size_t cols = static_cast<size_t>(spec.cols);
    const cv::Point2f c0 = corners[0], along = corners[1] - c0, down = corners[cols] - c0;
    const float radius = 0.15f * std::min(std::hypot(along.x, along.y), std::hypot(down.x, down.y));
    const double outside = patchMean(grey, c0 - 0.5f * (along + down), radius);
    const double beside = patchMean(grey, c0 + 0.5f * (along - down), radius);  // its neighbour in the first row
    if (outside > beside) std::reverse(corners.begin(), corners.end());  // start at the dark-cornered end
  } else if (corners.front().x + corners.front().y > corners.back().x + corners.back().y) {
    std::reverse(corners.begin(), corners.end());
  }
}

}  // namespace

BoardDetection detectCheckerboard(const cv::Mat& image, const CheckerboardSpec& spec, const DetectionOptions& options) {
  spec.validate();
  BoardDetection d;
  d.imageSize = image.size();
  if (image.empty()) {
    d.failure = "empty image";
    return d;
  }
  cv::Mat grey = normaliseForDetection(image, options.lowPercentile, options.highPercentile);
  const int side = std::min(grey.cols, grey.rows);
  const int scale = side >= options.minDetectionSide ? 1 : static_cast<int>(std::ceil(options.minDetectionSide / double(side)));
  if (scale > 1) cv::resize(grey, grey, cv::Size(), scale, scale, cv::INTER_CUBIC);
  const cv::Size pattern(spec.cols, spec.rows);
  std::vector<cv::Point2f> corners;
  if (options.sectorBased &&
      cv::findChessboardCornersSB(grey, pattern, corners,
                                  cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_EXHAUSTIVE | cv::CALIB_CB_ACCURACY)) {
    d.method = "sector-based";
  } else if (cv::findChessboardCorners(grey, pattern, corners,
                                       cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
    const int half = std::max(2, options.subPixHalfWindow);
    cv::cornerSubPix(grey, corners, cv::Size(half, half), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 30, 1e-4));
    d.method = "classic + subpixel";
  } else {
    d.failure = "no " + std::to_string(spec.cols) + "x" + std::to_string(spec.rows) +
                " board found (is all of it in view, and the corner count right?)";
    return d;
  }
  orderCorners(corners, grey, spec);
  // Back to the original pixel grid: resize maps pixel centres as x' = (x + 0.5) s - 0.5.
  for (auto& c : corners) c = (c + cv::Point2f(0.5f, 0.5f)) / static_cast<float>(scale) - cv::Point2f(0.5f, 0.5f);
  d.found = true;
  d.corners = std::move(corners);
  return d;
}

}  // namespace tof::calib
