#pragma once
// Continuously Adaptive Mean Shift (Bradski 1998; seed 002 tracks with it), as OpenCV 4.6's
// cv::meanShift and cv::CamShift compute it (modules/video/src/camshift.cpp), step for step, on a
// single-channel probability image. Core carries its own copy because OpenCV's video module
// brings libopencv_dnn and protobuf into every program's start-up (issue 19); the tests check it
// against cv::CamShift on the same images.
#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

namespace tof::objects {

/// cv::meanShift: moves `window` to the centre of mass of `probability` under it until it moves
/// less than `epsilon` pixels or after `maxIterations`. Returns the iterations done.
int meanShiftWindow(const cv::Mat& probability, cv::Rect& window, int maxIterations = 10, double epsilon = 1.0);

/// cv::CamShift: mean shift, then the window's size and orientation from the second moments of
/// the probability in it (grown by 10 pixels a side). `window` becomes the box that holds the
/// returned rotated rectangle; an empty RotatedRect (size 0) when the window holds no mass.
cv::RotatedRect camShiftWindow(const cv::Mat& probability, cv::Rect& window, int maxIterations = 10, double epsilon = 1.0);

}  // namespace tof::objects
