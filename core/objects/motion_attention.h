#pragma once
// Seed 001's object detection by motion attention (section III-A-1): when a user shows an object
// to the sensor, a motion detector gives an initial region, which the colour and depth of that
// region then refine into the object. Here the motion detector is frame differencing on depth
// and amplitude between two frames of the depth grid: a pixel moved when it came nearer by
// depthChange (the object is in front of what it passes; where it was, the depth went away and
// is left out) or, at about the same depth, its amplitude changed by amplitudeChange of its
// value; opened, the largest region kept;
// the refinement keeps the pixels near that region whose depth lies within depthBand of the
// region's median depth and whose colour (registered onto the depth grid) the region's hue
// histogram backs (the object probability map), and takes the connected part that holds most of
// the moving pixels.
#include <string>
#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include "core/camera/rig.h"
#include "core/io/frame.h"

namespace tof::objects {

struct MotionSettings {
  double depthChange = 0.03;      ///< metres
  double amplitudeChange = 0.6;   ///< share of the larger of the two amplitudes
  int minPixels = 60;             ///< a smaller moving region is noise: nothing found
  double depthBand = 0.08;        ///< refinement: metres either side of the moving region's median depth
  int grow = 12;                  ///< refinement: pixels around the moving region's box that may join it
  double minProbability = 0.15;   ///< refinement: the hue histogram's back-projection (0..1) a pixel needs, with colour
  void validate() const;          ///< InvalidArgumentError naming the setting
};

struct MotionRegion {
  cv::Mat motion;     ///< CV_8UC1 on the depth grid: 255 where the frames differ
  cv::Mat mask;       ///< CV_8UC1 on the depth grid: 255 on the refined object region
  cv::Rect box;       ///< of `mask`
  int pixels = 0;     ///< of `mask`
  float depth = 0;    ///< median depth of the moving region (metres)
  bool found() const { return pixels > 0; }
  std::string note;   ///< why nothing was found, when nothing was
};

/// The moving object between `previous` and `current` (frames of one recording, same depth grid);
/// InvalidArgumentError when their depth images differ in size.
MotionRegion motionAttention(const io::Frame& previous, const io::Frame& current, const Rig& rig, const MotionSettings& settings = {});

}  // namespace tof::objects
