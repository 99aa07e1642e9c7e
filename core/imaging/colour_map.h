#pragma once
// Turning depth, amplitude and labels into pictures a person can read: windowing and colour
// maps. Pure image processing on cv::Mat; the GUI only converts the result to a QImage.
#include <opencv2/core/mat.hpp>

#include "core/labels/class_table.h"

namespace tof::imaging {

/// A display window: values at `low` map to the bottom of the colour scale, `high` to the top.
struct DisplayWindow {
  double low = 0, high = 1;
};

/// Window spanning the given percentiles (0..100) of the finite, nonzero-for-integers pixels
/// of a single-channel image. Returns {0, 1} for an image with no such pixel.
DisplayWindow percentileWindow(const cv::Mat& image, double lowPercent = 1, double highPercent = 99);

/// BGR8 picture of depth (metres) through a perceptual colour map; invalid pixels (NaN) get
/// `invalid` (BGR).
cv::Mat renderDepth(const cv::Mat& depth, DisplayWindow w, cv::Vec3b invalid = cv::Vec3b(255, 0, 255));

/// BGR8 grey picture of a single-channel image (amplitude, confidence) through the window.
cv::Mat renderGrey(const cv::Mat& image, DisplayWindow w);

/// BGR8 picture of a label image, each class in its colour, 0 (unlabelled) black.
cv::Mat renderLabels(const cv::Mat& labels, const labels::ClassTable& classes);

}  // namespace tof::imaging
