#pragma once
// Colour onto depth (the second seed's section II): every ToF pixel's 3D point mapped into a
// colour camera with its distortion (equations 1-3), pixels the colour camera cannot see
// (occluded by something nearer to it) detected and left out, and filled from the other colour
// camera. Also the reverse: depth and labels drawn onto the full-resolution colour image.
#include <opencv2/core/mat.hpp>

#include "core/camera/rig.h"

namespace tof {

enum class OcclusionMethod {
  ScanOrder,  ///< the seed's algorithm: along each ToF row the colour column must keep moving
              ///< away from the ToF camera's side; where it runs back, the pixel is hidden
  ZBuffer,    ///< splat every point into the colour image, keep the nearest; farther ones are hidden
  None,
};

/// Where each ToF pixel lands in one colour camera.
struct ColourProjection {
  cv::Mat uv;       ///< CV_32FC2 colour-image coordinates, NaN where the point is invalid
  cv::Mat depth;    ///< CV_32FC1 z in the colour camera's frame, NaN where invalid
  cv::Mat inImage;  ///< CV_8UC1 255 where the point projects inside the colour image
};

ColourProjection projectIntoColour(const cv::Mat& points, const ColourCamera& camera);

/// CV_8UC1, 255 where a ToF pixel projects inside the image but the colour camera sees
/// something else there. `cameraIsLeftOfToF` sets the scan direction of ScanOrder.
cv::Mat detectOcclusion(const ColourProjection& p, const ColourCamera& camera, OcclusionMethod method,
                        bool cameraIsLeftOfToF, double toleranceColourPx = 0.25, double depthTolerance = 0.02);

struct RegisteredColour {
  cv::Mat colour;    ///< CV_8UC3 BGR on the ToF grid
  cv::Mat valid;     ///< CV_8UC1 255 where a colour was assigned
  cv::Mat source;    ///< CV_8UC1 0 none, 1 + index of the colour camera that gave it
  cv::Mat occluded;  ///< CV_8UC1 per camera bit (1 << index): occluded in that camera
};

/// Colour for every ToF pixel from camera `main` where it sees the point, else from the
/// other colour camera where that one does (the seed's compensation).
RegisteredColour registerColour(const cv::Mat& points, const Rig& rig, const std::vector<cv::Mat>& colourImages,
                                OcclusionMethod method = OcclusionMethod::ScanOrder, size_t main = 0);

/// The reverse mapping: the nearest ToF point's depth (CV_32FC1, NaN where none) and label
/// (CV_16UC1, 0 where none) at every pixel of colour camera `camera`, each point splatted over
/// its footprint in the colour image.
void mapOntoColourImage(const cv::Mat& points, const cv::Mat& labels, const ColourCamera& camera, cv::Mat& depthOut,
                        cv::Mat& labelsOut);

/// Depth discontinuities (neighbouring depths differing by more than `jump` metres) of the
/// depth drawn onto colour camera `camera`'s image: CV_8UC1, 255 on an edge. Lay it over the
/// colour image to check a registration: with a good calibration the lines follow the
/// colour image's own object outlines.
cv::Mat depthEdgesOnColour(const cv::Mat& points, const ColourCamera& camera, double jump = 0.05);

/// Whether a colour camera sits left (-x) of the ToF camera in the ToF frame.
bool isLeftOfToF(const ColourCamera& camera);

}  // namespace tof
