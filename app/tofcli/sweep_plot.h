#pragma once
// The plot of a parameter sweep (tofcli sweep --svg / --png): for one parameter the accuracy
// figures, the training time and the prediction time against it; for two a heat map of the
// class-average accuracy. One drawing, written as SVG by hand or drawn with OpenCV into an image.
#include <opencv2/core/mat.hpp>
#include <string>

#include "core/forest/sweep.h"

namespace tofcli {

/// The SVG document (UTF-8, standalone).
std::string sweepPlotSvg(const tof::forest::SweepResult& result);
/// The same drawing as a BGR image.
cv::Mat sweepPlotImage(const tof::forest::SweepResult& result);

}  // namespace tofcli
