#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "core/imaging/colour_map.h"

namespace tof {
namespace {

TEST(ColourMap, PercentileWindowIgnoresInvalidDepth) {
  cv::Mat depth(10, 10, CV_32FC1);
  for (int i = 0; i < 100; ++i) depth.at<float>(i / 10, i % 10) = 1.0f + 0.01f * i;  // 1.00 .. 1.99
  depth.at<float>(0, 0) = NAN;
  const imaging::DisplayWindow w = imaging::percentileWindow(depth, 0, 100);
  EXPECT_FLOAT_EQ(static_cast<float>(w.low), 1.01f);
  EXPECT_FLOAT_EQ(static_cast<float>(w.high), 1.99f);
}

TEST(ColourMap, InvalidDepthIsMarkedAndTheScaleRunsCoolToWarm) {
  cv::Mat depth(1, 3, CV_32FC1);
  depth.at<float>(0, 0) = 1.0f;
  depth.at<float>(0, 1) = NAN;
  depth.at<float>(0, 2) = 2.0f;
  const cv::Mat img = imaging::renderDepth(depth, {1.0, 2.0});
  EXPECT_EQ(img.at<cv::Vec3b>(0, 1), cv::Vec3b(255, 0, 255));
  // Turbo: near is blue-ish (B > R), far is red-ish (R > B).
  EXPECT_GT(img.at<cv::Vec3b>(0, 0)[0], img.at<cv::Vec3b>(0, 0)[2]);
  EXPECT_GT(img.at<cv::Vec3b>(0, 2)[2], img.at<cv::Vec3b>(0, 2)[0]);
}

TEST(ColourMap, LabelsTakeTheirClassColour) {
  labels::ClassTable t;
  t.add(labels::ClassInfo{4, "cup", labels::Rgb{10, 20, 30}});
  cv::Mat l(1, 2, CV_16UC1, cv::Scalar(0));
  l.at<std::uint16_t>(0, 1) = 4;
  const cv::Mat img = imaging::renderLabels(l, t);
  EXPECT_EQ(img.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(img.at<cv::Vec3b>(0, 1), cv::Vec3b(30, 20, 10));
}

}  // namespace
}  // namespace tof
