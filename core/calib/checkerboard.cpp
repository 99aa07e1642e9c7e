#include "core/calib/checkerboard.h"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <utility>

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

/// True if the checker pattern carries on beyond the detected corners: the detector found a
/// part of a bigger board, so the board spec does not match the images. Squares one ring out
/// from the outermost corners belong to the board; the ring after that must be margin.
bool patternExtendsBeyond(const std::vector<cv::Point2f>& c, const cv::Mat& grey, const CheckerboardSpec& spec) {
  const int cols = spec.cols, rows = spec.rows;
  auto at = [&](int col, int row) { return c[static_cast<size_t>(row * cols + col)]; };
  // Board contrast from the squares inside.
  std::vector<double> inside;
  for (int col = 0; col + 1 < cols; ++col) inside.push_back(patchMean(grey, 0.5f * (at(col, 0) + at(col + 1, 1)), 1.5f));
  double contrast = 0;
  for (size_t i = 1; i < inside.size(); ++i) contrast += std::abs(inside[i] - inside[i - 1]);
  contrast /= std::max<size_t>(1, inside.size() - 1);
  // One side of the board: squares centred 1.5 squares outward from a row or column of
  // corners. Were the board bigger, they would repeat the squares just inside (same parity, two
  // squares apart): alternating with the board's contrast and in step with those squares.
  // Margin, background and clutter (a striped shirt behind the board) do not keep that step.
  auto sideAlternates = [&](int n, auto cornerAt, auto outward) {
    std::vector<double> out, in;
    for (int i = 0; i + 1 < n; ++i) {
      const cv::Point2f mid = 0.5f * (cornerAt(i) + cornerAt(i + 1));
      out.push_back(patchMean(grey, mid + 1.5f * outward(i), 1.5f));
      in.push_back(patchMean(grey, mid - 0.5f * outward(i), 1.5f));
    }
    if (out.size() < 3) return false;
    int inStep = 0;
    for (size_t i = 1; i < out.size(); ++i) {
      const double dOut = out[i] - out[i - 1], dIn = in[i] - in[i - 1];
      inStep += dOut * dIn > 0 && std::abs(dOut) > 0.6 * contrast;
    }
    return inStep >= static_cast<int>(0.8 * static_cast<double>(out.size() - 1));
  };
  const bool top = sideAlternates(cols, [&](int i) { return at(i, 0); }, [&](int i) { return at(i, 0) - at(i, 1); });
  const bool bottom = sideAlternates(cols, [&](int i) { return at(i, rows - 1); }, [&](int i) { return at(i, rows - 1) - at(i, rows - 2); });
  const bool left = sideAlternates(rows, [&](int i) { return at(0, i); }, [&](int i) { return at(0, i) - at(1, i); });
  const bool right = sideAlternates(rows, [&](int i) { return at(cols - 1, i); }, [&](int i) { return at(cols - 1, i) - at(cols - 2, i); });
  return contrast > 10 && (top || bottom || left || right);
}

/// True if the cells between neighbouring corners are alternately dark and light, as on a real
/// board. A detector that locked onto a sub-lattice of a bigger board (every second corner)
/// puts corners at cell centres instead, and fails this.
bool cellsAreChecked(const std::vector<cv::Point2f>& c, const cv::Mat& grey, const CheckerboardSpec& spec) {
  std::vector<double> even, odd;
  for (int r = 0; r + 1 < spec.rows; ++r)
    for (int col = 0; col + 1 < spec.cols; ++col) {
      const cv::Point2f centre = 0.25f * (c[static_cast<size_t>(r * spec.cols + col)] + c[static_cast<size_t>(r * spec.cols + col + 1)] +
                                          c[static_cast<size_t>((r + 1) * spec.cols + col)] +
                                          c[static_cast<size_t>((r + 1) * spec.cols + col + 1)]);
      ((r + col) % 2 ? odd : even).push_back(patchMean(grey, centre, 1.5f));
    }
  const auto [e0, e1] = std::minmax_element(even.begin(), even.end());
  const auto [o0, o1] = std::minmax_element(odd.begin(), odd.end());
  // Every cell of one parity darker than every cell of the other, by a clear margin.
  return (*e1 + 20 < *o0) || (*o1 + 20 < *e0);
}

/// Largest distance (pixels) of a corner from the homography that best maps the board's grid
/// onto the corners, and the mean square side in pixels. A real view fits a homography up to
/// lens distortion; a broken detection (corners off the board) does not.
std::pair<double, double> gridFit(const std::vector<cv::Point2f>& corners, const CheckerboardSpec& spec) {
  std::vector<cv::Point2f> grid;
  for (int r = 0; r < spec.rows; ++r)
    for (int c = 0; c < spec.cols; ++c) grid.emplace_back(static_cast<float>(c), static_cast<float>(r));
  const cv::Mat H = cv::findHomography(grid, corners, 0);
  if (H.empty()) return {1e9, 1};
  std::vector<cv::Point2f> mapped;
  cv::perspectiveTransform(grid, mapped, H);
  double worst = 0, side = 0;
  for (size_t i = 0; i < grid.size(); ++i) worst = std::max(worst, static_cast<double>(cv::norm(mapped[i] - corners[i])));
  for (int r = 0; r < spec.rows; ++r)
    for (int c = 0; c + 1 < spec.cols; ++c)
      side += cv::norm(corners[static_cast<size_t>(r * spec.cols + c + 1)] - corners[static_cast<size_t>(r * spec.cols + c)]);
  return {worst, side / (spec.rows * (spec.cols - 1))};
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
  if (const auto [worst, squareSide] = gridFit(corners, spec); worst > 0.3 * squareSide) {
    d.failure = "the detector's corners do not form a regular grid (off by " + std::to_string(worst / squareSide).substr(0, 4) +
                " squares); the view is unusable";
    return d;
  }
  if (!cellsAreChecked(corners, grey, spec)) {
    d.failure = "the corners found do not enclose black and white squares; does the board have " +
                std::to_string(spec.cols) + "x" + std::to_string(spec.rows) + " inner corners?";
    return d;
  }
  if (patternExtendsBeyond(corners, grey, spec)) {
    d.failure = "found " + std::to_string(spec.cols) + "x" + std::to_string(spec.rows) +
                " corners inside a bigger board: the board spec does not match this board (count its inner corners)";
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
