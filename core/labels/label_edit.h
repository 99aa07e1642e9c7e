#pragma once
// Edits of a label image as records: which pixels changed, from what, to what. The GUI's undo
// stack holds them; applying or reverting one restores the image exactly.
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

namespace tof::labels {

struct LabelEdit {
  int frame = -1;
  std::vector<int> pixels;              ///< row-major indices on the label image
  std::vector<std::uint16_t> before, after;
  bool empty() const { return pixels.empty(); }
};

/// Paints a round brush of `radius` pixels (0: one pixel) along the polyline `path` with
/// `value` (kUnlabelled erases). Only pixels that change are recorded. Throws
/// InvalidArgumentError for a label image that is not CV_16UC1.
LabelEdit paintStroke(cv::Mat& labels, const std::vector<cv::Point>& path, int radius, std::uint16_t value);

/// Paints a brush of `radiusMetres` on the surface along `path`: at each point of the path
/// (with depth), every pixel whose 3D point lies within that distance of the point under the
/// brush. The brush keeps its size in the scene at any distance, and stops at depth
/// discontinuities as a ball would (a stroke along an object's edge leaves the table behind it
/// alone). Points of the path without depth paint nothing. `points` is the organized cloud
/// (CV_32FC3) of the label image's grid.
LabelEdit paintSurfaceStroke(cv::Mat& labels, const cv::Mat& points, const std::vector<cv::Point>& path, double radiusMetres,
                             std::uint16_t value);

/// The brush radius in pixels that `radiusMetres` spans at `pixel` of the cloud (for drawing
/// the brush outline), or -1 where there is no depth.
int surfaceBrushPixels(const cv::Mat& points, cv::Point pixel, double radiusMetres);

/// Fills the closed polygon `vertices` (pixel centres, at least three) with `value`, its
/// outline included.
LabelEdit fillPolygon(cv::Mat& labels, const std::vector<cv::Point>& vertices, std::uint16_t value);

/// Labels with `value` every pixel of the label image that shows under `mask` on another
/// image: `owners` (CV_32SC1, as tofPixelsOnColour gives) holds for each pixel of that image
/// the row-major index of its label pixel, -1 for none; `mask` (CV_8UC1, same size) is what
/// was painted there. A label pixel is labelled once however many of its pixels were painted.
LabelEdit labelThroughOwners(cv::Mat& labels, const cv::Mat& owners, const cv::Mat& mask, std::uint16_t value);

/// Fills the surface around `seed` with `value`: the region grows to 4-neighbours whose 3D
/// points are closer than `tolerance` metres to their neighbour's, so it stops at depth
/// discontinuities (object outlines) rather than at colour or label borders. `points` is the
/// organized cloud (CV_32FC3) of the label image's grid. At most `maxPixels` change.
LabelEdit surfaceFill(cv::Mat& labels, const cv::Mat& points, cv::Point seed, double tolerance, std::uint16_t value,
                      int maxPixels = 1 << 30);

/// Sets every pixel of `edit` to its `after` value (or `before`, when undoing).
void applyEdit(cv::Mat& labels, const LabelEdit& edit, bool undo = false);

/// A class merge or deletion as an edit: every pixel with a label in `from` becomes `to`.
LabelEdit remapLabels(cv::Mat& labels, const std::vector<std::uint16_t>& from, std::uint16_t to);

}  // namespace tof::labels
