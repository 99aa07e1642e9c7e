#pragma once
#include <QImage>
#include <opencv2/core/mat.hpp>

namespace tof::widgets {

/// A deep copy of a BGR8 (CV_8UC3) or grey (CV_8UC1) cv::Mat as a QImage.
QImage toQImage(const cv::Mat& bgrOrGrey);

}  // namespace tof::widgets
