// Label edits: strokes paint round brushes, undo restores the image exactly, the surface fill
// stops at depth discontinuities, class remapping is one undoable edit.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "core/error/errors.h"
#include "core/labels/label_edit.h"

namespace tof {
namespace {

TEST(LabelEdit, StrokePaintsARoundBrushAndUndoRestoresExactly) {
  cv::Mat labels(60, 80, CV_16UC1, cv::Scalar(0));
  labels(cv::Rect(0, 0, 10, 10)).setTo(3);
  const cv::Mat original = labels.clone();
  const LabelEdit e = paintStroke(labels, {{10, 30}, {50, 30}}, 3, 2);
  // A 40-pixel line with a brush of radius 3 is 7 pixels wide.
  EXPECT_EQ(labels.at<std::uint16_t>(30, 30), 2);
  EXPECT_EQ(labels.at<std::uint16_t>(33, 30), 2);
  EXPECT_EQ(labels.at<std::uint16_t>(34, 30), 0);
  EXPECT_EQ(static_cast<int>(e.pixels.size()), cv::countNonZero(labels == 2));
  EXPECT_GT(e.pixels.size(), 40u * 7u);
  applyEdit(labels, e, true);
  EXPECT_EQ(cv::countNonZero(labels != original), 0);
  applyEdit(labels, e);
  // Erasing over a painted region records only what changes.
  const LabelEdit erase = paintStroke(labels, {{5, 5}}, 2, 0);
  EXPECT_EQ(labels.at<std::uint16_t>(5, 5), 0);
  EXPECT_EQ(erase.before[0], 3);
  const LabelEdit again = paintStroke(labels, {{5, 5}}, 2, 0);
  EXPECT_TRUE(again.empty());
  EXPECT_THROW(paintStroke(labels, {{1, 1}}, -1, 1), InvalidArgumentError);
  cv::Mat wrong(4, 4, CV_8UC1);
  EXPECT_THROW(paintStroke(wrong, {{1, 1}}, 1, 1), InvalidArgumentError);
}

TEST(LabelEdit, SurfaceFillStopsWhereDepthJumps) {
  // Left half a surface at 1 m, right half one at 1.5 m, a few pixels without depth.
  cv::Mat points(40, 60, CV_32FC3);
  for (int y = 0; y < points.rows; ++y)
    for (int x = 0; x < points.cols; ++x)
      points.at<cv::Vec3f>(y, x) = cv::Vec3f(0.003f * x, 0.003f * y, x < 30 ? 1.0f : 1.5f);
  points.at<cv::Vec3f>(5, 5) = cv::Vec3f(NAN, NAN, NAN);
  cv::Mat labels(points.size(), CV_16UC1, cv::Scalar(0));
  const LabelEdit e = surfaceFill(labels, points, {10, 20}, 0.01, 4);
  EXPECT_EQ(cv::countNonZero(labels.colRange(0, 30) == 4), 30 * 40 - 1);  // all of the near surface but the hole
  EXPECT_EQ(cv::countNonZero(labels.colRange(30, 60)), 0);
  EXPECT_EQ(static_cast<int>(e.pixels.size()), 30 * 40 - 1);
  // A seed without depth fills nothing; the cap bounds the fill.
  EXPECT_TRUE(surfaceFill(labels, points, {5, 5}, 0.01, 5).empty());
  cv::Mat fresh(points.size(), CV_16UC1, cv::Scalar(0));
  EXPECT_EQ(surfaceFill(fresh, points, {40, 20}, 0.01, 6, 100).pixels.size(), 100u);
}

TEST(LabelEdit, RemapIsOneUndoableEdit) {
  cv::Mat labels = (cv::Mat_<std::uint16_t>(2, 3) << 1, 2, 3, 3, 2, 0);
  const cv::Mat original = labels.clone();
  const LabelEdit e = remapLabels(labels, {2, 3}, 1);
  EXPECT_EQ(cv::countNonZero(labels == 1), 5);
  EXPECT_EQ(e.pixels.size(), 4u);
  applyEdit(labels, e, true);
  EXPECT_EQ(cv::countNonZero(labels != original), 0);
}

}  // namespace
}  // namespace tof
