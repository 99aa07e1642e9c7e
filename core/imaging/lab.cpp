#include "core/imaging/lab.h"

#include <opencv2/imgproc.hpp>

namespace tof::imaging {

void bgrToLab(const cv::Mat& bgr, cv::Mat& lab) {
  static const bool tablesBuilt = [] {
    cv::Mat one;
    cv::cvtColor(cv::Mat(1, 1, CV_8UC3, cv::Scalar::all(0)), one, cv::COLOR_BGR2Lab);
    return true;
  }();
  (void)tablesBuilt;
  cv::cvtColor(bgr, lab, cv::COLOR_BGR2Lab);
}

}  // namespace tof::imaging
