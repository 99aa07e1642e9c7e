#include "core/labels/label_edit.h"

#include <algorithm>
#include <cmath>
#include <deque>

#include <opencv2/imgproc.hpp>
#include <string>

#include "core/error/errors.h"

namespace tof::labels {
namespace {

void requireLabels(const cv::Mat& labels) {
  if (labels.empty() || labels.type() != CV_16UC1) throw InvalidArgumentError("a label image must be a non-empty CV_16UC1 image");
}

void set(cv::Mat& labels, int index, std::uint16_t value, LabelEdit& e) {
  std::uint16_t& v = reinterpret_cast<std::uint16_t*>(labels.data)[index];
  if (v == value) return;
  e.pixels.push_back(index);
  e.before.push_back(v);
  e.after.push_back(value);
  v = value;
}

/// Calls `dab` at every pixel of the polyline `path`, one step per pixel along each segment.
template <class Dab>
void alongPath(const std::vector<cv::Point>& path, Dab&& dab) {
  for (size_t i = 0; i < path.size(); ++i) {
    const cv::Point a = path[i], b = i + 1 < path.size() ? path[i + 1] : path[i];
    const int steps = std::max(1, std::max(std::abs(b.x - a.x), std::abs(b.y - a.y)));
    for (int s = 0; s <= steps; ++s)
      dab(cv::Point(static_cast<int>(std::lround(a.x + (b.x - a.x) * s / static_cast<double>(steps))),
                    static_cast<int>(std::lround(a.y + (b.y - a.y) * s / static_cast<double>(steps)))));
  }
}

}  // namespace

LabelEdit paintStroke(cv::Mat& labels, const std::vector<cv::Point>& path, int radius, std::uint16_t value) {
  requireLabels(labels);
  if (!labels.isContinuous()) throw InvalidArgumentError("a label image must be continuous");
  if (radius < 0) throw InvalidArgumentError("the brush radius must not be negative");
  LabelEdit e;
  cv::Mat done = cv::Mat::zeros(labels.size(), CV_8UC1);  // each pixel recorded once per stroke
  auto dab = [&](cv::Point c) {
    for (int dy = -radius; dy <= radius; ++dy)
      for (int dx = -radius; dx <= radius; ++dx) {
        if (dx * dx + dy * dy > radius * radius + radius) continue;  // a round brush
        const int x = c.x + dx, y = c.y + dy;
        if (x < 0 || y < 0 || x >= labels.cols || y >= labels.rows || done.at<unsigned char>(y, x)) continue;
        done.at<unsigned char>(y, x) = 1;
        set(labels, y * labels.cols + x, value, e);
      }
  };
  alongPath(path, dab);
  return e;
}

namespace {

void requireCloud(const cv::Mat& labels, const cv::Mat& points, const char* what) {
  if (points.type() != CV_32FC3 || points.size() != labels.size())
    throw InvalidArgumentError(std::string(what) + " needs the organized cloud of the label image's grid");
}

/// Pixels the metric radius spans at `c` (pinhole estimate from the neighbouring points).
double pixelsPerMetre(const cv::Mat& points, cv::Point c) {
  const cv::Vec3f p = points.at<cv::Vec3f>(c);
  double sum = 0;
  int n = 0;
  for (const cv::Point q : {cv::Point(c.x + 1, c.y), cv::Point(c.x - 1, c.y), cv::Point(c.x, c.y + 1), cv::Point(c.x, c.y - 1)}) {
    if (q.x < 0 || q.y < 0 || q.x >= points.cols || q.y >= points.rows) continue;
    const cv::Vec3f r = points.at<cv::Vec3f>(q);
    if (!std::isfinite(r[2]) || std::abs(r[2] - p[2]) > 0.02f * p[2]) continue;
    // Lateral spacing of neighbouring rays at this depth (not along the surface, so that a
    // slanted surface does not shrink the window).
    const double lateral = std::hypot(r[0] / r[2] - p[0] / p[2], r[1] / r[2] - p[1] / p[2]) * p[2];
    if (lateral > 0) {
      sum += 1.0 / lateral;
      ++n;
    }
  }
  return n ? sum / n : 0;
}

}  // namespace

LabelEdit paintSurfaceStroke(cv::Mat& labels, const cv::Mat& points, const std::vector<cv::Point>& path, double radiusMetres,
                             std::uint16_t value) {
  requireLabels(labels);
  requireCloud(labels, points, "a brush in metres");
  if (!(radiusMetres > 0) || radiusMetres > 10) throw InvalidArgumentError("the brush radius in metres must be in (0, 10]");
  LabelEdit e;
  cv::Mat done = cv::Mat::zeros(labels.size(), CV_8UC1);
  const float r2 = static_cast<float>(radiusMetres * radiusMetres);
  auto dab = [&](cv::Point c) {
    if (c.x < 0 || c.y < 0 || c.x >= labels.cols || c.y >= labels.rows) return;
    const cv::Vec3f centre = points.at<cv::Vec3f>(c);
    if (!std::isfinite(centre[2])) return;
    const double ppm = pixelsPerMetre(points, c);
    // The window the ball can reach in the image (at most half the image each way).
    const int reach = std::min(std::max(labels.cols, labels.rows) / 2, static_cast<int>(std::ceil(radiusMetres * (ppm > 0 ? ppm : 0) * 1.5)) + 1);
    for (int y = std::max(0, c.y - reach); y <= std::min(labels.rows - 1, c.y + reach); ++y)
      for (int x = std::max(0, c.x - reach); x <= std::min(labels.cols - 1, c.x + reach); ++x) {
        if (done.at<unsigned char>(y, x)) continue;
        const cv::Vec3f d = points.at<cv::Vec3f>(y, x) - centre;
        if (!(d.dot(d) <= r2)) continue;  // NaN: no depth, not painted
        done.at<unsigned char>(y, x) = 1;
        set(labels, y * labels.cols + x, value, e);
      }
  };
  alongPath(path, dab);
  return e;
}

int surfaceBrushPixels(const cv::Mat& points, cv::Point pixel, double radiusMetres) {
  if (points.type() != CV_32FC3 || pixel.x < 0 || pixel.y < 0 || pixel.x >= points.cols || pixel.y >= points.rows) return -1;
  if (!std::isfinite(points.at<cv::Vec3f>(pixel)[2])) return -1;
  const double ppm = pixelsPerMetre(points, pixel);
  return ppm > 0 ? static_cast<int>(std::lround(radiusMetres * ppm)) : -1;
}

LabelEdit fillPolygon(cv::Mat& labels, const std::vector<cv::Point>& vertices, std::uint16_t value) {
  requireLabels(labels);
  if (vertices.size() < 3) throw InvalidArgumentError("a polygon needs at least three corners");
  cv::Mat inside = cv::Mat::zeros(labels.size(), CV_8UC1);
  const std::vector<std::vector<cv::Point>> polygons{vertices};
  cv::fillPoly(inside, polygons, cv::Scalar(255));
  cv::polylines(inside, polygons, true, cv::Scalar(255));  // the outline itself belongs to it
  LabelEdit e;
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x)
      if (inside.at<unsigned char>(y, x)) set(labels, y * labels.cols + x, value, e);
  return e;
}

LabelEdit labelThroughOwners(cv::Mat& labels, const cv::Mat& owners, const cv::Mat& mask, std::uint16_t value) {
  requireLabels(labels);
  if (owners.type() != CV_32SC1 || mask.type() != CV_8UC1 || owners.size() != mask.size())
    throw InvalidArgumentError("painting through another image needs its pixel owners (CV_32SC1) and a mask of the same size");
  const int n = static_cast<int>(labels.total());
  std::vector<char> done(static_cast<size_t>(n), 0);
  LabelEdit e;
  for (int v = 0; v < mask.rows; ++v) {
    const unsigned char* m = mask.ptr<unsigned char>(v);
    const int* o = owners.ptr<int>(v);
    for (int u = 0; u < mask.cols; ++u) {
      if (!m[u] || o[u] < 0 || o[u] >= n || done[static_cast<size_t>(o[u])]) continue;
      done[static_cast<size_t>(o[u])] = 1;
      set(labels, o[u], value, e);
    }
  }
  return e;
}

LabelEdit surfaceFill(cv::Mat& labels, const cv::Mat& points, cv::Point seed, double tolerance, std::uint16_t value, int maxPixels) {
  requireLabels(labels);
  if (points.type() != CV_32FC3 || points.size() != labels.size())
    throw InvalidArgumentError("the fill needs the organized cloud of the label image's grid");
  if (!(tolerance > 0)) throw InvalidArgumentError("the fill tolerance must be positive");
  LabelEdit e;
  if (seed.x < 0 || seed.y < 0 || seed.x >= labels.cols || seed.y >= labels.rows) return e;
  if (!std::isfinite(points.at<cv::Vec3f>(seed)[2])) return e;  // no depth here: nothing to follow
  const float tol2 = static_cast<float>(tolerance * tolerance);
  cv::Mat seen = cv::Mat::zeros(labels.size(), CV_8UC1);
  std::deque<cv::Point> queue{seed};
  seen.at<unsigned char>(seed) = 1;
  int filled = 0;
  while (!queue.empty() && filled < maxPixels) {
    const cv::Point p = queue.front();
    queue.pop_front();
    set(labels, p.y * labels.cols + p.x, value, e);
    ++filled;
    const cv::Vec3f a = points.at<cv::Vec3f>(p);
    const cv::Point next[4] = {{p.x + 1, p.y}, {p.x - 1, p.y}, {p.x, p.y + 1}, {p.x, p.y - 1}};
    for (const cv::Point& q : next) {
      if (q.x < 0 || q.y < 0 || q.x >= labels.cols || q.y >= labels.rows || seen.at<unsigned char>(q)) continue;
      const cv::Vec3f d = points.at<cv::Vec3f>(q) - a;
      if (!(d.dot(d) < tol2)) continue;  // NaN (no depth) stops the fill too
      seen.at<unsigned char>(q) = 1;
      queue.push_back(q);
    }
  }
  return e;
}

void applyEdit(cv::Mat& labels, const LabelEdit& e, bool undo) {
  requireLabels(labels);
  auto* v = reinterpret_cast<std::uint16_t*>(labels.data);
  const auto n = static_cast<int>(labels.total());
  for (size_t i = 0; i < e.pixels.size(); ++i) {
    if (e.pixels[i] < 0 || e.pixels[i] >= n) throw InvalidArgumentError("the edit does not fit this label image");
    v[e.pixels[i]] = undo ? e.before[i] : e.after[i];
  }
}

LabelEdit remapLabels(cv::Mat& labels, const std::vector<std::uint16_t>& from, std::uint16_t to) {
  requireLabels(labels);
  LabelEdit e;
  const auto* v = reinterpret_cast<const std::uint16_t*>(labels.data);
  for (int i = 0; i < static_cast<int>(labels.total()); ++i)
    if (std::find(from.begin(), from.end(), v[i]) != from.end()) set(labels, i, to, e);
  return e;
}

}  // namespace tof::labels
