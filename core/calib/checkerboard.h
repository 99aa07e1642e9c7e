#pragma once
// Finding a checkerboard in colour and ToF amplitude / IR images.
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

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
  /// Stretch the image between these percentiles before detection: ToF amplitude and IR are
  /// 16-bit, dim and of very uneven brightness.
  double lowPercentile = 1, highPercentile = 99;
  /// Enlarge small images until their shorter side reaches this many pixels (ToF: 176x144 is
  /// upsampled 4x); the detectors need several pixels per square.
  int minDetectionSide = 480;
  /// Try OpenCV's sector-based detector first (most robust, sub-pixel by itself); off: only the
  /// classic detector with cornerSubPix, as OpenCV's calibration sample does it.
  bool sectorBased = true;
  /// Half the side of cornerSubPix's search window for the classic detector, in detection
  /// pixels (OpenCV's calibration sample uses 11, a 23x23 window).
  int subPixHalfWindow = 11;
};

/// The outcome for one view: the corners in the original image's pixel coordinates (OpenCV
/// convention) or the reason nothing was found.
struct BoardDetection {
  bool found = false;
  std::vector<cv::Point2f> corners;
  cv::Size imageSize;
  std::string method;   ///< "sector-based" or "classic + subpixel"
  std::string failure;  ///< why not found (empty if found)
};

/// Detects the board with OpenCV's sector-based detector, falling back to the classic one with
/// sub-pixel refinement. Accepts 8- or 16-bit, grey or BGR images.
BoardDetection detectCheckerboard(const cv::Mat& image, const CheckerboardSpec& spec, const DetectionOptions& options = {});

/// 8-bit grey picture of an image stretched between two percentiles of its nonzero values.
cv::Mat normaliseForDetection(const cv::Mat& image, double lowPercentile, double highPercentile);

}  // namespace tof::calib
