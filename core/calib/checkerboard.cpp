#include "core/calib/checkerboard.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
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
  imaging::DisplayWindow w;
  if (grey.depth() == CV_8U || grey.depth() == CV_16U) {
    // Exact percentiles from the histogram of the nonzero pixels (zero: invalid ToF pixels).
    std::vector<size_t> hist(grey.depth() == CV_8U ? 256 : 65536, 0);
    for (int y = 0; y < grey.rows; ++y) {
      if (grey.depth() == CV_8U) {
        const auto* row = grey.ptr<std::uint8_t>(y);
        for (int x = 0; x < grey.cols; ++x) ++hist[row[x]];
      } else {
        const auto* row = grey.ptr<std::uint16_t>(y);
        for (int x = 0; x < grey.cols; ++x) ++hist[row[x]];
      }
    }
    hist[0] = 0;
    size_t total = 0;
    size_t top = 0;
    for (size_t v = 1; v < hist.size(); ++v) {
      total += hist[v];
      if (hist[v]) top = v;
    }
    // A clipped sensor piles its brightest pixels at one value (near objects, glare specks):
    // a cluster of at least 0.1 % of the pixels at the maximum. Left out, the percentiles
    // describe the scene instead of the clipping; the clipped pixels still map to white.
    if (top > 1 && hist[top] * 1000 >= total && hist[top] < total) {
      total -= hist[top];
      hist[top] = 0;
    }
    if (total == 0) return cv::Mat::zeros(grey.size(), CV_8UC1);
    auto at = [&](double pct) {
      const auto k = static_cast<size_t>(std::clamp(pct, 0.0, 100.0) / 100.0 * static_cast<double>(total - 1));
      size_t seen = 0;
      for (size_t v = 1; v < hist.size(); ++v) {
        seen += hist[v];
        if (seen > k) return static_cast<double>(v);
      }
      return static_cast<double>(hist.size() - 1);
    };
    w = {at(lowPercentile), at(highPercentile)};
    if (w.high <= w.low) w.high = w.low + 1;
  } else {
    w = imaging::percentileWindow(grey, lowPercentile, highPercentile);
  }
  cv::Mat out;
  grey.convertTo(out, CV_8U, 255.0 / (w.high - w.low), -w.low * 255.0 / (w.high - w.low));
  return out;
}

namespace {

/// Mean grey value in a small patch.
double patchMean(const cv::Mat& grey, cv::Point2f at, float radius) {
  const cv::Rect r(cv::Point(static_cast<int>(std::lround(at.x - radius)), static_cast<int>(std::lround(at.y - radius))),
                   cv::Size(static_cast<int>(2 * radius) + 1, static_cast<int>(2 * radius) + 1));
  const cv::Rect clipped = r & cv::Rect(0, 0, grey.cols, grey.rows);
  return clipped.area() > 0 ? cv::mean(grey(clipped))[0] : 128.0;
}

double length(cv::Point2f v) { return std::hypot(static_cast<double>(v.x), static_cast<double>(v.y)); }

/// Patch radius for sampling a cell next to corner `c0` whose sides are `a` and `b`: small
/// against the cell (blur and noise stay inside it), at least a few pixels.
float cellRadius(cv::Point2f a, cv::Point2f b) {
  return static_cast<float>(std::max(1.5, 0.15 * std::min(length(a), length(b))));
}

/// One ordering for every view and every camera that sees the board (see BoardDetection).
/// Detectors may hand back any of the grid's four relabellings. First the image handedness
/// of a front view; then, on boards with an even number of squares one way and odd the other
/// (9x6 inner corners = 10x7 squares), the square outside the first corner is dark at one end
/// and light at the other, which fixes the order from the board itself; on boards that look
/// the same turned by 180 degrees the first corner is taken nearer the image's top-left.
/// Returns true if the board is seen mirrored (only visible on boards of even x even squares,
/// whose dark corner squares then sit on the other diagonal).
bool orderCorners(std::vector<cv::Point2f>& corners, const cv::Mat& grey, const CheckerboardSpec& spec) {
  const auto cols = static_cast<size_t>(spec.cols), rows = static_cast<size_t>(spec.rows);
  auto handedness = [&] {
    const cv::Point2f along = corners[cols - 1] - corners[0], down = corners[(rows - 1) * cols] - corners[0];
    return along.x * down.y - along.y * down.x;  // > 0: rows follow clockwise in the image (y down)
  };
  if (handedness() < 0)
    for (size_t r = 0; r < rows; ++r) std::reverse(corners.begin() + static_cast<std::ptrdiff_t>(r * cols),
                                                   corners.begin() + static_cast<std::ptrdiff_t>((r + 1) * cols));
  // The outer square at a corner of the grid has the colour of the cell diagonally inside it:
  // read the cells between the corners, not the outer ring (boards are often trimmed there, or
  // the ring runs off the image).
  auto cell = [&](size_t col, size_t row) {
    const cv::Point2f c0 = corners[row * cols + col], c1 = corners[row * cols + col + 1], c2 = corners[(row + 1) * cols + col];
    return patchMean(grey, 0.25f * (c0 + c1 + c2 + corners[(row + 1) * cols + col + 1]), cellRadius(c1 - c0, c2 - c0));
  };
  const bool asymmetric = ((spec.cols + 1) % 2) != ((spec.rows + 1) % 2);
  if (asymmetric) {
    // The two end cells differ: start at the dark one.
    if (cell(0, 0) > cell(cols - 2, rows - 2)) std::reverse(corners.begin(), corners.end());
    return false;
  }
  if (corners.front().x + corners.front().y > corners.back().x + corners.back().y) std::reverse(corners.begin(), corners.end());
  // Even x even squares: both end cells of a front view are dark.
  if (spec.cols % 2 == 0 || spec.rows % 2 == 0) return false;
  return cell(0, 0) - cell(1, 0) + cell(cols - 2, rows - 2) - cell(cols - 3, rows - 2) > 0;
}

/// True if the checker pattern carries on beyond the detected corners: the detector found a
/// part of a bigger board, so the board spec does not match the images. Squares one ring out
/// from the outermost corners belong to the board; the ring after that must be margin.
bool patternExtendsBeyond(const std::vector<cv::Point2f>& c, const cv::Mat& grey, const CheckerboardSpec& spec) {
  const int cols = spec.cols, rows = spec.rows;
  auto at = [&](int col, int row) { return c[static_cast<size_t>(row * cols + col)]; };
  // Board contrast from the squares inside.
  std::vector<double> inside;
  for (int col = 0; col + 1 < cols; ++col)
    inside.push_back(patchMean(grey, 0.5f * (at(col, 0) + at(col + 1, 1)),
                               cellRadius(at(col + 1, 0) - at(col, 0), at(col, 1) - at(col, 0))));
  double contrast = 0;
  for (size_t i = 1; i < inside.size(); ++i) contrast += std::abs(inside[i] - inside[i - 1]);
  contrast /= static_cast<double>(std::max<size_t>(1, inside.size() - 1));
  // One side of the board: squares centred 1.5 squares outward from a row or column of
  // corners. Were the board bigger, they would repeat the squares just inside (same parity, two
  // squares apart): alternating with the board's contrast and in step with those squares.
  // Margin, background and clutter (a striped shirt behind the board) do not keep that step.
  auto sideAlternates = [&](int n, auto cornerAt, auto outward) {
    std::vector<double> out, in;
    for (int i = 0; i + 1 < n; ++i) {
      const cv::Point2f mid = 0.5f * (cornerAt(i) + cornerAt(i + 1));
      const float radius = cellRadius(cornerAt(i + 1) - cornerAt(i), outward(i));
      out.push_back(patchMean(grey, mid + 1.5f * outward(i), radius));
      in.push_back(patchMean(grey, mid - 0.5f * outward(i), radius));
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
/// board: every cell differs from each of its neighbours the same way round (by parity), by a
/// clear margin. Local comparisons, so vignetting and uneven light do not matter. A detector
/// that locked onto a sub-lattice of a bigger board (every second corner) puts corners at cell
/// centres instead, and fails this.
bool cellsAreChecked(const std::vector<cv::Point2f>& c, const cv::Mat& grey, const CheckerboardSpec& spec) {
  const int cols = spec.cols;
  auto at = [&](int col, int row) { return c[static_cast<size_t>(row * cols + col)]; };
  const int cellCols = spec.cols - 1, cellRows = spec.rows - 1;
  std::vector<double> v(static_cast<size_t>(cellCols * cellRows));
  for (int r = 0; r < cellRows; ++r)
    for (int col = 0; col < cellCols; ++col) {
      const cv::Point2f centre = 0.25f * (at(col, r) + at(col + 1, r) + at(col, r + 1) + at(col + 1, r + 1));
      v[static_cast<size_t>(r * cellCols + col)] = patchMean(grey, centre, cellRadius(at(col + 1, r) - at(col, r), at(col, r + 1) - at(col, r)));
    }
  std::vector<double> diffs;  // (even cell) - (odd cell) for every neighbouring pair
  for (int r = 0; r < cellRows; ++r)
    for (int col = 0; col < cellCols; ++col) {
      const double here = v[static_cast<size_t>(r * cellCols + col)];
      const double sign = (r + col) % 2 ? -1.0 : 1.0;
      if (col + 1 < cellCols) diffs.push_back(sign * (here - v[static_cast<size_t>(r * cellCols + col + 1)]));
      if (r + 1 < cellRows) diffs.push_back(sign * (here - v[static_cast<size_t>((r + 1) * cellCols + col)]));
    }
  if (diffs.empty()) return true;  // 2x2 corners: one cell, nothing to compare
  const auto [lo, hi] = std::minmax_element(diffs.begin(), diffs.end());
  // On the stretched 8-bit picture a real board's neighbours differ by tens of grey levels.
  return *hi < -12 || *lo > 12;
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

/// Largest step out of line of a corner: along every row and column, how far each corner lies
/// from the middle of its two neighbours, as a fraction of the local square side. Perspective
/// and lens distortion bend a real board's rows only gently (a few hundredths); a corner
/// pulled off by glare, a saturated speck or an edge in front of the board stands out.
double kink(const std::vector<cv::Point2f>& c, const CheckerboardSpec& spec) {
  double worst = 0;
  auto check = [&](size_t a, size_t b, size_t m) {
    const double side = 0.5 * length(c[b] - c[a]);
    worst = std::max(worst, length(c[a] + c[b] - 2.0f * c[m]) / std::max(side, 1e-9));
  };
  const auto cols = static_cast<size_t>(spec.cols), rows = static_cast<size_t>(spec.rows);
  for (size_t r = 0; r < rows; ++r)
    for (size_t k = 1; k + 1 < cols; ++k) check(r * cols + k - 1, r * cols + k + 1, r * cols + k);
  for (size_t k = 0; k < cols; ++k)
    for (size_t r = 1; r + 1 < rows; ++r) check((r - 1) * cols + k, (r + 1) * cols + k, r * cols + k);
  return worst;
}

/// Pixel coordinates (OpenCV convention, pixel centres at integers) from an image scaled by
/// `from` to one scaled by `to`: resize maps x' = (x + 0.5) s - 0.5.
cv::Point2f rescale(cv::Point2f p, double from, double to) {
  const auto k = static_cast<float>(to / from);
  return (p + cv::Point2f(0.5f, 0.5f)) * k - cv::Point2f(0.5f, 0.5f);
}

/// Why corners a detector returned are no board, as the end of "... found corners, but ":
/// empty if they pass.
Text boardSize(const CheckerboardSpec& spec) { return Text::verbatim(std::to_string(spec.cols) + "x" + std::to_string(spec.rows)); }

Text rejection(const std::vector<cv::Point2f>& corners, const cv::Mat& grey, const CheckerboardSpec& spec) {
  if (const auto [worst, squareSide] = gridFit(corners, spec); worst > 0.3 * squareSide)
    return "they do not lie on a regular grid";
  if (kink(corners, spec) > 0.2)
    return "a corner is off the line of its neighbours (glare, a saturated speck or something in front of the board)";
  if (!cellsAreChecked(corners, grey, spec))
    return Text("they do not enclose alternately black and white squares (does the board have %1 inner corners?)", {boardSize(spec)});
  if (patternExtendsBeyond(corners, grey, spec))
    return Text("the pattern carries on beyond them: they are %1 corners inside a bigger board (count its inner corners)",
                {boardSize(spec)});
  return {};
}

struct Attempt {
  Text label;   ///< e.g. "the sector-based detector at 2x after CLAHE"
  Text reason;  ///< empty: nothing found; otherwise why the corners were rejected
};

Text scaleLabel(int scale) { return Text::verbatim(std::to_string(scale) + "x"); }

/// "a, b and c" (last: " and ") or "a, b, c", as nested texts a GUI translates.
Text joined(const std::vector<Text>& items, const char* separator, const char* last) {
  Text out = items.empty() ? Text::verbatim("") : items[0];
  for (size_t i = 1; i < items.size(); ++i) out = Text(i + 1 == items.size() ? last : separator, {out, items[i]});
  return out;
}

/// The failure text: which detectors were tried, and why each failed or was rejected.
Text explainFailure(const std::vector<Attempt>& attempts, const CheckerboardSpec& spec, const DetectionOptions& o,
                    const std::vector<int>& scales) {
  std::vector<std::pair<Text, std::vector<Text>>> byReason;
  for (const auto& a : attempts) {
    if (a.reason.empty()) continue;
    auto it = std::find_if(byReason.begin(), byReason.end(), [&](const auto& r) { return r.first.str() == a.reason.str(); });
    if (it == byReason.end())
      byReason.push_back({a.reason, {a.label}});
    else
      it->second.push_back(a.label);
  }
  std::vector<Text> scaleLabels;
  for (const int scale : scales) scaleLabels.push_back(scaleLabel(scale));
  Text tried(o.sectorBased ? "OpenCV's sector-based and classic detectors at %1" : "OpenCV's classic detector at %1",
             {joined(scaleLabels, "%1, %2", "%1 and %2")});
  if (o.clahe) tried = Text("%1, with and without local contrast equalisation (CLAHE)", {tried});
  if (byReason.empty())
    return Text("no %1 board found (is all of it in view, and the corner count right?): %2 saw no board", {boardSize(spec), tried});
  std::vector<Text> found;
  for (const auto& [reason, labels] : byReason)
    found.push_back(Text("%1 found corners, but %2", {joined(labels, "%1, %2", "%1, %2"), reason}));
  Text s("no usable %1 board: %2", {boardSize(spec), joined(found, "%1; %2", "%1; %2")});
  const auto rejected = std::count_if(attempts.begin(), attempts.end(), [](const Attempt& a) { return !a.reason.empty(); });
  if (static_cast<size_t>(rejected) < attempts.size()) s = Text("%1; otherwise %2 saw no board", {s, tried});
  return s;
}

}  // namespace

BoardDetection detectCheckerboard(const cv::Mat& image, const CheckerboardSpec& spec, const DetectionOptions& options) {
  spec.validate();
  BoardDetection d;
  d.imageSize = image.size();
  if (image.empty()) {
    d.failureText = "empty image";
    d.failure = d.failureText.str();
    return d;
  }
  const cv::Mat stretched = normaliseForDetection(image, options.lowPercentile, options.highPercentile);
  // Scales: the image as it is, 2x, and the enlargement to minDetectionSide (the checks run at
  // that scale). Measured on the test sets: images under 160 px (ToF 176x144) give more
  // accurate corners enlarged (3x and more), so that comes first there; on larger ones the
  // image as it is does (upsampling spreads noise and saturated specks).
  const int side = std::min(stretched.cols, stretched.rows);
  const int checkScale =
      side >= options.minDetectionSide ? 1 : static_cast<int>(std::ceil(options.minDetectionSide / static_cast<double>(side)));
  std::vector<int> scales;
  if (checkScale >= 3) scales.push_back(checkScale);
  // 2x only where the image is smaller than the detection side: on larger ones no test set found
  // a board at 2x that 1x missed (docs/calibration.md), and the sector-based detector on a 2x
  // 640x480 image made a view without a board cost 6-13x what it did before the cascade.
  const bool twice = options.upsample2x && side < options.minDetectionSide;
  for (const int s : {1, 2, checkScale})
    if ((s != 2 || twice) && std::find(scales.begin(), scales.end(), s) == scales.end()) scales.push_back(s);
  const cv::Size pattern(spec.cols, spec.rows);
  std::vector<Attempt> attempts;
  for (const bool equalised : {false, true}) {
    if (equalised && !options.clahe) break;
    cv::Mat base = stretched;
    if (equalised) cv::createCLAHE(3.0, cv::Size(8, 8))->apply(stretched, base);
    cv::Mat check;  // the picture the checks look at
    if (checkScale > 1)
      cv::resize(base, check, cv::Size(), checkScale, checkScale, cv::INTER_CUBIC);
    else
      check = base;
    for (const int scale : scales) {
      cv::Mat grey;
      if (scale == checkScale)
        grey = check;
      else if (scale == 1)
        grey = base;
      else
        cv::resize(base, grey, cv::Size(), scale, scale, cv::INTER_CUBIC);
      for (const bool sector : {true, false}) {
        if (sector && !options.sectorBased) continue;
        std::vector<cv::Point2f> corners;
        std::string method = sector ? "sector-based" : "classic + subpixel";
        const Text label(sector ? (equalised ? "the sector-based detector at %1 after CLAHE" : "the sector-based detector at %1")
                                : (equalised ? "the classic detector at %1 after CLAHE" : "the classic detector at %1"),
                         {scaleLabel(scale)});
        if (scale != 1) method += ", " + scaleLabel(scale).str() + " upsampled";
        if (equalised) method += ", CLAHE";
        bool found = false;
        if (sector) {
          found = cv::findChessboardCornersSB(grey, pattern, corners,
                                              cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_EXHAUSTIVE | cv::CALIB_CB_ACCURACY);
        } else if (cv::findChessboardCorners(grey, pattern, corners, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
          found = true;
          // The search window must stay inside a square, or the corner slides to a neighbour's.
          const double squareSide = gridFit(corners, spec).second;
          const int half = std::clamp(static_cast<int>(0.4 * squareSide), 2, std::max(2, options.subPixHalfWindow));
          cv::cornerSubPix(grey, corners, cv::Size(half, half), cv::Size(-1, -1),
                           cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 30, 1e-4));
        }
        if (!found) {
          attempts.push_back({label, {}});
          continue;
        }
        for (auto& c : corners) c = rescale(c, scale, checkScale);
        const Text why = rejection(corners, check, spec);
        if (!why.empty()) {
          attempts.push_back({label, why});
          continue;
        }
        d.mirrored = orderCorners(corners, check, spec);
        for (auto& c : corners) c = rescale(c, checkScale, 1);
        d.found = true;
        d.method = method;
        d.corners = std::move(corners);
        return d;
      }
    }
  }
  d.failureText = explainFailure(attempts, spec, options, scales);
  d.failure = d.failureText.str();
  return d;
}

}  // namespace tof::calib
