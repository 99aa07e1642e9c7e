#pragma once
// From a label image on the depth grid to the objects of a frame: each component's mask, cloud,
// centroid, principal axes, oriented box, border and merged flags, and its crop of the
// full-resolution colour image through the rig's calibration.
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "core/camera/rig.h"
#include "core/io/frame.h"
#include "core/objects/segmentation.h"

namespace tof::objects {

/// `labels` CV_32SC1 (0 none). Components under settings.minPoints are dropped; the rest get ids
/// 1..n in scan order of their first pixel, written to `out.labels` (CV_16UC1) and `out.objects`.
/// Anything worth saying (small components dropped, crops outside the image) is appended to `out.note`.
void buildObjects(const cv::Mat& points, const cv::Mat& labels, const io::Frame& frame, const Rig& rig,
                  const SegmentationSettings& settings, FrameObjects& out);

/// The merged rule of SegmentationSettings::mergedSolidity on one object (exposed for tests). With
/// the `table` plane, parts apart in 3D whose footprints on it overlap are one object (a bowl's
/// outside and its inside seen over the rim), not two; without it, any such parts flag it.
bool looksMerged(const cv::Mat& points, const SegmentedObject& object, const SegmentationSettings& settings, const Plane* table = nullptr);

}  // namespace tof::objects
