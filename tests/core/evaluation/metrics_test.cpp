// Segmentation metrics against figures worked out by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error/errors.h"
#include "core/evaluation/metrics.h"
#include "tests/support/test_support.h"

namespace tof::evaluation {
namespace {

labels::ClassTable threeClasses() {
  labels::ClassTable t;
  t.add({1, "background", {0, 0, 0}});
  t.add({2, "cup", {255, 0, 0}});
  t.add({3, "apple", {0, 255, 0}});
  return t;
}

TEST(Metrics, AccuraciesWithAndWithoutBackgroundAndIou) {
  ConfusionMatrix m(threeClasses());
  ASSERT_EQ(m.background(), 0);
  // truth bg: 80 right, 20 -> cup; truth cup: 6 right, 4 -> apple; truth apple: 5 right, 5 -> bg.
  m.add(0, 0, 80), m.add(0, 1, 20), m.add(1, 1, 6), m.add(1, 2, 4), m.add(2, 2, 5), m.add(2, 0, 5);
  const Metrics r = computeMetrics(m);
  EXPECT_DOUBLE_EQ(r.globalAccuracy, 91.0 / 120.0);
  EXPECT_DOUBLE_EQ(r.averageAccuracy, (0.8 + 0.6 + 0.5) / 3);
  EXPECT_DOUBLE_EQ(r.globalAccuracyNoBackground, 11.0 / 20.0);
  EXPECT_DOUBLE_EQ(r.averageAccuracyNoBackground, (0.6 + 0.5) / 2);
  EXPECT_DOUBLE_EQ(r.iou[0], 80.0 / (100 + 85 - 80));
  EXPECT_DOUBLE_EQ(r.iou[1], 6.0 / (10 + 26 - 6));
  EXPECT_DOUBLE_EQ(r.iou[2], 5.0 / (10 + 9 - 5));
  const std::string table = formatMetrics(m, r);
  EXPECT_NE(table.find("0.758"), std::string::npos) << table;
  EXPECT_NE(table.find("apple"), std::string::npos);
}

TEST(Metrics, CountsImagesSkipsUnknownClassesAndWritesFiles) {
  ConfusionMatrix m(threeClasses());
  cv::Mat truth = (cv::Mat_<std::uint16_t>(1, 5) << 1, 2, 3, 9, 0);
  cv::Mat pred = (cv::Mat_<std::uint16_t>(1, 5) << 1, 3, 3, 1, 2);
  m.add(truth, pred);
  EXPECT_EQ(m.total(), 3);
  EXPECT_EQ(m.skipped(), 1);  // class 9 is not in the table; 0 is unlabelled and not counted
  EXPECT_EQ(m.at(1, 2), 1);
  EXPECT_THROW(m.add(truth, cv::Mat(2, 5, CV_16UC1)), InvalidArgumentError);
  test::TempDir dir;
  writeMetricsJson(dir.str("m.json"), m, computeMetrics(m));
  writeConfusionCsv(dir.str("m.csv"), m);
  EXPECT_NE(test::fileBytes(dir.path() / "m.json").find("\"globalAccuracy\""), std::string::npos);
  EXPECT_EQ(test::fileBytes(dir.path() / "m.csv").rfind("truth\\predicted,\"background\",\"cup\",\"apple\"\n\"background\",1,0,0\n", 0), 0u);
}

}  // namespace
}  // namespace tof::evaluation
