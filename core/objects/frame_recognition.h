#pragma once
// Recognition of one frame, as the workbench's Objects workspace shows it: the objects found by
// segmentation, each classified by an object model when one is given, with the time each step
// took; and what the views draw of them: an object's outline in any image of the rig (the depth
// grid or a colour camera, through the calibration) and the edges of its oriented box in 3D.
#include <Eigen/Core>
#include <array>
#include <utility>
#include <vector>
#include <opencv2/core/types.hpp>

#include "core/objects/object.h"
#include "core/objects/segmentation.h"

namespace tof::objects {

class ObjectClassifier;
struct ObjectPrediction;

struct FrameRecognition {
  FrameObjects found;                        ///< objects[i].classId / className / confidence set when classified
  std::vector<ObjectPrediction> predictions;  ///< one per object when a classifier was given, else empty
  double segmentMs = 0, classifyMs = 0;       ///< wall time of segmentation and of describing + classifying
};

/// Segments `frame` and, with a classifier, describes and classifies every object (classId is the
/// 1-based index into classifier->classes(), 0 when it could not decide). Same refusals as
/// segmentObjects; a cancelled job throws CancelledError.
FrameRecognition recogniseFrame(const io::Frame& frame, const Rig& rig, const SegmentationSettings& settings,
                                const ObjectClassifier* classifier = nullptr, const JobControl& job = {});

/// The object's outline(s) in an image of the rig, in that image's pixels: on the depth grid for
/// `colourCamera` < 0 (from its mask), else in colour camera `colourCamera`'s image (its points
/// projected through the rig's calibration, gaps of up to `gap` pixels between projected points
/// closed). Empty when it does not appear there (or the camera does not exist).
std::vector<std::vector<cv::Point>> objectOutline(const SegmentedObject& object, const Rig& rig, int colourCamera, int gap = 3);

/// The 12 edges of the object's oriented box (boxCentre, axes, halfExtent), in the depth camera's
/// frame (metres).
std::array<std::pair<Eigen::Vector3f, Eigen::Vector3f>, 12> boxEdges(const SegmentedObject& object);
/// The same for the box standing on `table` (when found, else boxEdges): one axis the table's
/// normal, from the table up to the object's highest point, the other two the principal axes of
/// its points seen from above. What a user expects to see around a thing on a table (the
/// principal axes of the visible half of a bin lean with the camera's view).
std::array<std::pair<Eigen::Vector3f, Eigen::Vector3f>, 12> boxEdgesOnTable(const SegmentedObject& object, const Plane& table);

}  // namespace tof::objects
