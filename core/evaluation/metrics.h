#pragma once
// Segmentation metrics as the first seed reports them: global accuracy (fraction of pixels
// right) and class-average accuracy (mean per-class recall), each with and without the
// background class; plus per-class IoU and the confusion matrix. Tables as text, JSON and CSV.
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "core/labels/class_table.h"

namespace tof::evaluation {

class ConfusionMatrix {
 public:
  /// Rows: true class, columns: predicted class, both in the order of `classes`. The class named
  /// "background" (case-insensitive), if any, is the one left out by the "w/o background" figures.
  explicit ConfusionMatrix(labels::ClassTable classes);

  /// Counts the pixels where both images have a class of the table (CV_16UC1 ids, same size).
  /// Truth pixels of classes outside the table are counted in skipped(). Throws
  /// InvalidArgumentError if the sizes or types differ.
  void add(const cv::Mat& truth, const cv::Mat& predicted);
  void add(int truthIndex, int predictedIndex, long n = 1);

  const labels::ClassTable& classes() const { return classes_; }
  int size() const { return static_cast<int>(classes_.size()); }
  long at(int truth, int predicted) const { return counts_[static_cast<size_t>(truth * size() + predicted)]; }
  long total() const;
  long skipped() const { return skipped_; }
  int background() const { return background_; }  ///< index, or -1

 private:
  labels::ClassTable classes_;
  std::vector<long> counts_;
  long skipped_ = 0;
  int background_ = -1;
};

struct Metrics {
  double globalAccuracy = 0, averageAccuracy = 0;                  ///< with background
  double globalAccuracyNoBackground = 0, averageAccuracyNoBackground = 0;
  std::vector<double> classAccuracy;  ///< recall per class (NaN if the class has no true pixel)
  std::vector<double> iou;            ///< per class (NaN if neither true nor predicted)
  double meanIou = 0;
  long pixels = 0;
};

Metrics computeMetrics(const ConfusionMatrix& m);

/// A fixed-width table: the four accuracy figures, then per class accuracy and IoU, then the
/// confusion matrix.
std::string formatMetrics(const ConfusionMatrix& m, const Metrics& metrics);
/// JSON with the figures, per-class values and the matrix; CSV of the confusion matrix with a
/// header row of class names. Both atomic.
void writeMetricsJson(const std::string& path, const ConfusionMatrix& m, const Metrics& metrics);
void writeConfusionCsv(const std::string& path, const ConfusionMatrix& m);

}  // namespace tof::evaluation
