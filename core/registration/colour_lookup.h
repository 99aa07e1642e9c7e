#pragma once
// The plain forward mapping of the second seed (its equations 1-3): each ToF point projected
// into a colour camera, with distortion, and the colour there sampled. No occlusion handling
// yet: a point hidden from the colour camera gets the colour of whatever hides it.
#include <opencv2/core/mat.hpp>

#include "core/camera/rig.h"

namespace tof {

/// For an organized cloud (CV_32FC3, ToF frame), the BGR colour (CV_8UC3) each point has in
/// colour camera `camera` of the rig, and a mask (CV_8UC1, 255 where the point projects inside
/// that image). Nearest-pixel sampling.
void lookUpColour(const cv::Mat& points, const ColourCamera& camera, const cv::Mat& colourImage, cv::Mat& colourOut,
                  cv::Mat& validOut);

}  // namespace tof
