#pragma once
// ToF depth preprocessing (the first seed, section IV-A): drop low-amplitude measurements,
// median-filter depth, remove jump edges (neighbouring points nearly along one line of sight).
// Each step can be switched on or off; the result says which step removed which pixel so the
// workbench can show it.
#include <opencv2/core/mat.hpp>

#include "core/camera/camera_model.h"

namespace tof::preprocess {

struct PreprocessSettings {
  bool amplitudeFilter = true;
  double minAmplitude = 600;      ///< sensor units; below this a measurement is dropped
  bool medianFilter = true;
  int medianSize = 3;             ///< 3 or 5 (pixels); invalid pixels do not take part
  bool jumpEdgeFilter = true;
  double jumpEdgeAngleDeg = 10;   ///< a neighbour seen within this angle of the line of sight marks a jump edge

  /// Throws InvalidArgumentError naming the setting that is out of range.
  void validate() const;
  bool operator==(const PreprocessSettings& o) const;
};

/// Why a pixel was removed (values of PreprocessResult::removed).
enum class Removed : unsigned char { Kept = 0, NoDepth = 1, LowAmplitude = 2, JumpEdge = 3 };

struct PreprocessResult {
  cv::Mat depth;    ///< CV_32FC1 metres, NaN where invalid or removed
  cv::Mat removed;  ///< CV_8UC1, a Removed value per pixel
  int lowAmplitude = 0, jumpEdges = 0;
};

/// `amplitude` may be empty (no amplitude filter then). `camera` gives the lines of sight.
PreprocessResult preprocessDepth(const cv::Mat& depth, const cv::Mat& amplitude, const CameraModel& camera,
                                 const PreprocessSettings& settings);

}  // namespace tof::preprocess
