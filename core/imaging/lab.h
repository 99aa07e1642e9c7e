#pragma once
// Colour to CIELab, the space the texture features and the occlusion check compare colours in.
#include <opencv2/core/mat.hpp>

namespace tof::imaging {

/// OpenCV's BGR to CIELab (cv::COLOR_BGR2Lab; 8-bit or float, as the input is), safe to call from
/// several threads at once. OpenCV 4.6 builds its Lab tables on the first conversion behind a
/// plain bool (initLabTabs, color_lab.cpp): conversions racing to be first each built a set and
/// all but one leaked (LeakSanitizer: 4.7 MB in the SweepTest entries, frames prepared in
/// parallel; the background colour registration converts beside them). The first conversion of
/// the process is made here under a static's guard.
void bgrToLab(const cv::Mat& bgr, cv::Mat& lab);

}  // namespace tof::imaging
