// Label edits: strokes paint round brushes, undo restores the image exactly, the surface fill
// stops at depth discontinuities, class remapping is one undoable edit.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "core/error/errors.h"
#include "core/labels/label_edit.h"

namespace tof {
namespace {

TEST(LabelEdit, StrokePaintsARoundBrushAndUndoRestoresExactly) {
  cv::Mat labels(60, 80, CV_16UC1, cv::Scalar(0));
  labels(cv::Rect(0, 0, 10, 10)).setTo(3);
  const cv::Mat original = labels.clone();
  const labels::LabelEdit e = labels::paintStroke(labels, {{10, 30}, {50, 30}}, 3, 2);
  // A 40-pixel line with a brush of radius 3 is 7 pixels wide.
  EXPECT_EQ(labels.at<std::uint16_t>(30, 30), 2);
  EXPECT_EQ(labels.at<std::uint16_t>(33, 30), 2);
  EXPECT_EQ(labels.at<std::uint16_t>(34, 30), 0);
  EXPECT_EQ(static_cast<int>(e.pixels.size()), cv::countNonZero(labels == 2));
  EXPECT_GT(e.pixels.size(), 40u * 7u);
  labels::applyEdit(labels, e, true);
  EXPECT_EQ(cv::countNonZero(labels != original), 0);
  labels::applyEdit(labels, e);
  // Erasing over a painted region records only what changes.
  const labels::LabelEdit erase = labels::paintStroke(labels, {{5, 5}}, 2, 0);
  EXPECT_EQ(labels.at<std::uint16_t>(5, 5), 0);
  EXPECT_EQ(erase.before[0], 3);
  const labels::LabelEdit again = labels::paintStroke(labels, {{5, 5}}, 2, 0);
  EXPECT_TRUE(again.empty());
  EXPECT_THROW(labels::paintStroke(labels, {{1, 1}}, -1, 1), InvalidArgumentError);
  cv::Mat wrong(4, 4, CV_8UC1);
  EXPECT_THROW(labels::paintStroke(wrong, {{1, 1}}, 1, 1), InvalidArgumentError);
}

TEST(LabelEdit, SurfaceFillStopsWhereDepthJumps) {
  // Left half a surface at 1 m, right half one at 1.5 m, a few pixels without depth.
  cv::Mat points(40, 60, CV_32FC3);
  for (int y = 0; y < points.rows; ++y)
    for (int x = 0; x < points.cols; ++x)
      points.at<cv::Vec3f>(y, x) = cv::Vec3f(0.003f * x, 0.003f * y, x < 30 ? 1.0f : 1.5f);
  points.at<cv::Vec3f>(5, 5) = cv::Vec3f(NAN, NAN, NAN);
  cv::Mat labels(points.size(), CV_16UC1, cv::Scalar(0));
  const labels::LabelEdit e = labels::surfaceFill(labels, points, {10, 20}, 0.01, 4);
  EXPECT_EQ(cv::countNonZero(labels.colRange(0, 30) == 4), 30 * 40 - 1);  // all of the near surface but the hole
  EXPECT_EQ(cv::countNonZero(labels.colRange(30, 60)), 0);
  EXPECT_EQ(static_cast<int>(e.pixels.size()), 30 * 40 - 1);
  // A seed without depth fills nothing; the cap bounds the fill.
  EXPECT_TRUE(labels::surfaceFill(labels, points, {5, 5}, 0.01, 5).empty());
  cv::Mat fresh(points.size(), CV_16UC1, cv::Scalar(0));
  EXPECT_EQ(labels::surfaceFill(fresh, points, {40, 20}, 0.01, 6, 100).pixels.size(), 100u);
}

/// A pinhole cloud (f = 200 px, centre of the image) of a plane at `far` metres with a nearer
/// block at `near` metres over columns [blockFrom, width).
cv::Mat pinholeCloud(int w, int h, float far, float near, int blockFrom) {
  cv::Mat points(h, w, CV_32FC3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float z = x >= blockFrom ? near : far;
      points.at<cv::Vec3f>(y, x) = cv::Vec3f((x - w / 2.0f) / 200 * z, (y - h / 2.0f) / 200 * z, z);
    }
  return points;
}

TEST(LabelEdit, MetricBrushKeepsItsSizeInTheSceneAndStopsAtDepthSteps) {
  // 5 cm at 1 m with f = 200 px is 10 px: a disc of about pi 10^2 = 314 pixels; at 2 m half
  // the radius, a quarter of the pixels.
  for (const float z : {1.0f, 2.0f}) {
    const cv::Mat points = pinholeCloud(120, 100, z, z, 1000);
    cv::Mat labels(points.size(), CV_16UC1, cv::Scalar(0));
    const labels::LabelEdit e = labels::paintSurfaceStroke(labels, points, {{60, 50}}, 0.05, 2);
    const double expected = M_PI * std::pow(0.05 * 200 / z, 2);
    EXPECT_NEAR(static_cast<double>(e.pixels.size()), expected, 0.06 * expected) << z;
    EXPECT_EQ(labels::surfaceBrushPixels(points, {60, 50}, 0.05), static_cast<int>(std::lround(10 / z)));
  }
  // Next to a block 20 cm nearer, a stroke on the far plane leaves the block alone.
  const cv::Mat points = pinholeCloud(120, 100, 1.0f, 0.8f, 64);
  cv::Mat labels(points.size(), CV_16UC1, cv::Scalar(0));
  const labels::LabelEdit e = labels::paintSurfaceStroke(labels, points, {{60, 20}, {60, 80}}, 0.05, 3);
  EXPECT_EQ(cv::countNonZero(labels.colRange(64, 120)), 0);
  EXPECT_EQ(labels.at<std::uint16_t>(50, 63), 3);
  EXPECT_EQ(labels.at<std::uint16_t>(50, 51), 3);  // 9 px = 4.5 cm from the stroke
  EXPECT_EQ(labels.at<std::uint16_t>(50, 48), 0);  // 12 px = 6 cm
  labels::applyEdit(labels, e, true);
  EXPECT_EQ(cv::countNonZero(labels), 0);
  // No depth under the brush: nothing painted; bad radius or cloud refused.
  cv::Mat holes(points.size(), CV_32FC3, cv::Scalar(NAN, NAN, NAN));
  EXPECT_TRUE(labels::paintSurfaceStroke(labels, holes, {{10, 10}}, 0.05, 1).empty());
  EXPECT_EQ(labels::surfaceBrushPixels(holes, {10, 10}, 0.05), -1);
  EXPECT_THROW(labels::paintSurfaceStroke(labels, points, {{10, 10}}, 0, 1), InvalidArgumentError);
  EXPECT_THROW(labels::paintSurfaceStroke(labels, cv::Mat(3, 3, CV_32FC3), {{1, 1}}, 0.05, 1), InvalidArgumentError);
}

TEST(LabelEdit, PolygonFillsItsInsideAndOutline) {
  cv::Mat labels(50, 60, CV_16UC1, cv::Scalar(0));
  labels.at<std::uint16_t>(20, 20) = 5;
  const cv::Mat original = labels.clone();
  // A 21 x 11 rectangle given by its corners, outline included: 231 pixels.
  const labels::LabelEdit e = labels::fillPolygon(labels, {{10, 10}, {30, 10}, {30, 20}, {10, 20}}, 2);
  EXPECT_EQ(cv::countNonZero(labels == 2), 21 * 11);
  EXPECT_EQ(e.pixels.size(), 21u * 11u);
  EXPECT_EQ(labels.at<std::uint16_t>(21, 20), 0);
  labels::applyEdit(labels, e, true);
  EXPECT_EQ(cv::countNonZero(labels != original), 0);
  // A triangle: half the 20 x 20 square, give or take the outline.
  cv::Mat tri(50, 60, CV_16UC1, cv::Scalar(0));
  labels::fillPolygon(tri, {{0, 0}, {20, 0}, {0, 20}}, 1);
  EXPECT_NEAR(cv::countNonZero(tri), 231, 25);
  EXPECT_THROW(labels::fillPolygon(tri, {{0, 0}, {20, 0}}, 1), InvalidArgumentError);
}

TEST(LabelEdit, PaintingThroughOwnersLabelsEachShownPixelOnce) {
  // A 4x2 "colour image" showing a 2x1 label image: left half label pixel 0, right half pixel
  // 1, one pixel showing nothing.
  const cv::Mat owners = (cv::Mat_<int>(2, 4) << 0, 0, 1, 1, 0, -1, 1, 1);
  cv::Mat labels(1, 2, CV_16UC1, cv::Scalar(0));
  cv::Mat mask = (cv::Mat_<std::uint8_t>(2, 4) << 255, 255, 0, 0, 0, 255, 0, 0);
  const labels::LabelEdit e = labels::labelThroughOwners(labels, owners, mask, 3);
  EXPECT_EQ(e.pixels.size(), 1u);
  EXPECT_EQ(labels.at<std::uint16_t>(0, 0), 3);
  EXPECT_EQ(labels.at<std::uint16_t>(0, 1), 0);
  labels::applyEdit(labels, e, true);
  EXPECT_EQ(cv::countNonZero(labels), 0);
  EXPECT_THROW(labels::labelThroughOwners(labels, owners, cv::Mat(3, 3, CV_8UC1), 3), InvalidArgumentError);
}

TEST(LabelEdit, RemapIsOneUndoableEdit) {
  cv::Mat labels = (cv::Mat_<std::uint16_t>(2, 3) << 1, 2, 3, 3, 2, 0);
  const cv::Mat original = labels.clone();
  const labels::LabelEdit e = labels::remapLabels(labels, {2, 3}, 1);
  EXPECT_EQ(cv::countNonZero(labels == 1), 5);
  EXPECT_EQ(e.pixels.size(), 4u);
  labels::applyEdit(labels, e, true);
  EXPECT_EQ(cv::countNonZero(labels != original), 0);
}

}  // namespace
}  // namespace tof
