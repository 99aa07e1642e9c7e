#pragma once
// Colour onto depth (the second seed's section II): every ToF pixel's 3D point mapped into a
// colour camera with its distortion (equations 1-3), pixels the colour camera cannot see
// (occluded by something nearer to it) detected and left out, and filled from the other colour
// camera. Also the reverse: depth and labels drawn onto the full-resolution colour image.
#include <opencv2/core/mat.hpp>

#include "core/camera/rig.h"

namespace tof::registration {

enum class OcclusionMethod {
  ScanOrder,  ///< the seed's algorithm: along each epipolar line (the ToF rows when the cameras sit
              ///< exactly beside each other) the colour positions keep their order; a pixel that
              ///< something earlier on its line overtakes in the colour image is hidden
  ZBuffer,    ///< every pixel's footprint drawn into the colour image, nearest kept; farther ones are hidden
  None,
};

/// Where each ToF pixel lands in one colour camera.
struct ColourProjection {
  cv::Mat uv;       ///< CV_32FC2 colour-image coordinates, NaN where the point is invalid
  cv::Mat depth;    ///< CV_32FC1 z in the colour camera's frame, NaN where invalid
  cv::Mat inImage;  ///< CV_8UC1 255 where the point projects inside the colour image
};

ColourProjection projectIntoColour(const cv::Mat& points, const ColourCamera& camera);

/// How far (metres) the unseen body of an object is taken to reach behind its silhouette in
/// the ToF image. The ToF camera cannot see behind an object, but a colour camera beside it
/// sees past its flank: with no depth there (a thin shell) a detector misses what the flank
/// hides; with unlimited depth (a solid prism to the background) it invents matter behind
/// spheres and the rims of open containers. 5 cm is the scale of the table-top objects the
/// seeds work with; on the synthetic rig it balances the two (docs/registration.md has the sweep).
inline constexpr double kOccluderDepth = 0.05;

/// How much nearer (relative, plus a centimetre) something must be to hide a point: the
/// detectors' default, so that a surface never hides itself.
inline constexpr double kDepthTolerance = 0.02;

/// CV_8UC1, 255 where a ToF pixel projects inside the image but the colour camera sees
/// something else there: something nearer to the colour camera by `depthTolerance` (relative)
/// and a centimetre, so a surface never hides itself. `points` is the organized cloud `p` was
/// projected from, `tof` the camera it was taken with; `occluderDepth` as kOccluderDepth.
cv::Mat detectOcclusion(const cv::Mat& points, const CameraModel& tof, const ColourProjection& p,
                        const ColourCamera& camera, OcclusionMethod method, double depthTolerance = kDepthTolerance,
                        double occluderDepth = kOccluderDepth);

/// The colour distances refineOcclusionByColour works with (CIELab, OpenCV's 8-bit scale: about
/// 2.5 units a step of grey). Tuned on the synthetic rig's seed-5 scenes, checked on seeds 9 and 17
/// (docs/registration.md).
inline constexpr double kColourContrast = 10, kColourMatch = 25;

/// Second opinions from the colours, at the edges of the occluded regions (pixels whose 3 x 3
/// neighbourhood holds both answers), where the depth image cannot place an occluder's edge
/// closer than a ToF pixel. There, for camera a, two colours are known: the point's own (from
/// another camera that clearly sees it) and the would-be occluder's (the nearer surface drawn
/// next to the point's projection in a, where its own point lands in a). What a shows at the
/// point's projection decides: hidden if it is nearer the occluder's colour, seen if it is
/// within `match` of the point's own. Where the two colours differ by less than `contrast`, or
/// no camera witnesses the point, the masks stay as they are. Colour distances in CIELab on
/// OpenCV's 8-bit scale; masks CV_8UC1 per camera, 255 hidden. registerColour applies this
/// (with the defaults) whenever the rig has two colour cameras.
void refineOcclusionByColour(const cv::Mat& points, const Rig& rig, const std::vector<cv::Mat>& colourImages,
                             const std::vector<ColourProjection>& projections, std::vector<cv::Mat>& occluded,
                             double contrast = kColourContrast, double match = kColourMatch);

struct RegisteredColour {
  cv::Mat colour;    ///< CV_8UC3 BGR on the ToF grid
  cv::Mat valid;     ///< CV_8UC1 255 where a colour was assigned
  cv::Mat source;    ///< CV_8UC1 0 none, 1 + index of the colour camera that gave it
  cv::Mat occluded;  ///< CV_8UC1 per camera bit (1 << index): occluded in that camera
};

/// Colour for every ToF pixel from camera `main` where it sees the point, else from the
/// other colour camera where that one does (the seed's compensation). With two or more colour
/// cameras the occlusion masks get the colours' second opinion at their edges
/// (refineOcclusionByColour). The z-buffer is the default: it misses fewer hidden pixels than
/// the scan order, and a missed one gets a wrong colour, a false alarm only another camera's.
RegisteredColour registerColour(const cv::Mat& points, const Rig& rig, const std::vector<cv::Mat>& colourImages,
                                OcclusionMethod method = OcclusionMethod::ZBuffer, size_t main = 0);

/// The reverse mapping: the nearest ToF point's depth (CV_32FC1, NaN where none) and label
/// (CV_16UC1, 0 where none) at every pixel of colour camera `camera`, each point splatted over
/// its footprint in the colour image (the ToF pixel's square at its depth, so footprints of a
/// continuous surface close up and a silhouette ends half a ToF pixel past its last point).
/// The unseen flank behind a silhouette (kOccluderDepth deep) takes the near object's label.
void mapOntoColourImage(const cv::Mat& points, const CameraModel& tof, const cv::Mat& labels, const ColourCamera& camera,
                        cv::Mat& depthOut, cv::Mat& labelsOut);

/// Which ToF pixel each pixel of colour camera `camera` shows (the same footprints as
/// mapOntoColourImage): CV_32SC1, y * width + x of the ToF pixel, -1 where none. Painting on the
/// colour image lands on these pixels of the label image.
cv::Mat tofPixelsOnColour(const cv::Mat& points, const CameraModel& tof, const ColourCamera& camera);

/// Depth discontinuities (neighbouring depths differing by more than `jump` metres, marked on the near side) of the
/// depth drawn onto colour camera `camera`'s image: CV_8UC1, 255 on an edge. Lay it over the
/// colour image to check a registration: with a good calibration the lines follow the
/// colour image's own object outlines.
cv::Mat depthEdgesOnColour(const cv::Mat& points, const CameraModel& tof, const ColourCamera& camera, double jump = 0.03);

}  // namespace tof::registration
