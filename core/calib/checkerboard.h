#pragma once
// Finding a checkerboard in colour and ToF amplitude / IR images.
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "core/error/text.h"

namespace tof::calib {

/// A planar checkerboard: inner corners counted along a row (cols) and a column (rows).
struct CheckerboardSpec {
  int cols = 9, rows = 6;
  double square = 0.04;  ///< metres

  /// Throws InvalidArgumentError for fewer than 2x2 corners or a non-positive square.
  void validate() const;
  /// Corner positions in the board frame (z = 0), row by row: OpenCV's object points.
  std::vector<cv::Point3f> objectPoints() const;
};

struct DetectionOptions {
  /// Stretch the image between these percentiles of its valid pixels before detection (zero
  /// pixels and a saturated cluster at the image's maximum are left out of the percentiles):
  /// ToF amplitude and IR are dim, long-tailed and of very uneven brightness.
  double lowPercentile = 1, highPercentile = 99;
  /// Also try the image enlarged until its shorter side reaches this many pixels (ToF:
  /// 176x144 is upsampled 4x); the detectors need several pixels per square.
  int minDetectionSide = 480;
  /// Use OpenCV's sector-based detector (most robust, sub-pixel by itself) besides the classic
  /// one; off: only the classic detector with cornerSubPix, as OpenCV's calibration sample.
  bool sectorBased = true;
  /// Also try each detector on the image upsampled 2x (small or blurred boards).
  bool upsample2x = true;
  /// When nothing is found on the stretched image, try again after local contrast
  /// equalisation (CLAHE): vignetting, a dark board next to bright or saturated objects.
  bool clahe = true;
  /// Half the side of cornerSubPix's search window for the classic detector, in detection
  /// pixels (OpenCV's calibration sample uses 11, a 23x23 window); smaller on small squares.
  int subPixHalfWindow = 11;
};

/// The outcome for one view: the corners in the original image's pixel coordinates (OpenCV
/// convention) or the reason nothing was found.
///
/// Corner order: row by row as CheckerboardSpec::objectPoints, always with the image's
/// handedness of a camera looking at the board's front (the second row lies clockwise of
/// the first). On boards whose two ends differ (9x6 inner corners: 10x7 squares) the first
/// corner is the one whose outer square is dark; on boards that look the same turned by 180
/// degrees, the end nearer the image's top-left. A mirrored image (the Kinect v2 SDK writes
/// them) thus gives the corners of the board's mirror image, the same way in every view, so
/// that a camera calibrated from mirrored images is the mirrored camera.
struct BoardDetection {
  bool found = false;
  std::vector<cv::Point2f> corners;
  cv::Size imageSize;
  /// Which detector found it, e.g. "sector-based", "classic + subpixel, 2x upsampled, CLAHE".
  std::string method;
  /// Why not found (empty if found): which detectors were tried and what each saw.
  std::string failure;
  /// The same as data, for a GUI to translate (core/error/text.h).
  Text failureText;
  /// The board is seen mirrored (a mirrored image, or a board printed mirror-wise). Only
  /// boards with an odd number of inner corners both ways (even numbers of squares, 7x5)
  /// show it; on others a mirror image looks like the board itself.
  bool mirrored = false;
};

/// Detects the board with a cascade of OpenCV's sector-based and classic (+ cornerSubPix)
/// detectors: on the percentile-stretched image at its size, then 2x upsampled (and enlarged
/// to minDetectionSide), then all of it again after CLAHE. The first board that passes the
/// checks (a regular grid, alternating black and white cells, not a part of a bigger board)
/// is taken. Accepts 8- or 16-bit, grey or BGR images.
BoardDetection detectCheckerboard(const cv::Mat& image, const CheckerboardSpec& spec, const DetectionOptions& options = {});

/// 8-bit grey picture of an image stretched between two percentiles of its nonzero values,
/// leaving a saturated cluster at the image's maximum (sensor clipping, specks of glare) out
/// of the percentiles. An 8-bit image with percentiles 0 and 100 is returned as it is.
cv::Mat normaliseForDetection(const cv::Mat& image, double lowPercentile, double highPercentile);

}  // namespace tof::calib
