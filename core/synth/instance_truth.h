#pragma once
// Instance ground truth for the table-top scenes: which object each ToF pixel's centre ray hits,
// for measuring object segmentation (precision and recall per object) against the scene itself,
// and the files tabletop-objects recordings keep it in:
//   instances/NNNNNN.png   CV_16UC1 per frame, the renderInstances ids (0: room)
//   instances.json         per frame, what each id is: class, category name, instance 0..3;
//                          object-track recordings also each object's visible-surface centroid,
//                          visible pixels and pose (ToF frame, metres)
#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "core/camera/camera_model.h"
#include "core/synth/scene.h"

namespace tof::synth {

/// CV_16UC1 on the camera's grid: 0 where the pixel's centre ray hits the room (background class)
/// or nothing, else 1 + the index of the hit object among the scene's non-background objects
/// (in Scene::objects order). `hitPoints`, when given, gets each pixel's exact hit point (CV_32FC3,
/// ToF frame, metres; NaN where the ray hit nothing).
cv::Mat renderInstances(const Scene& scene, const CameraModel& tof, cv::Mat* hitPoints = nullptr);

/// One object of a frame's instance truth.
struct TruthInstance {
  std::uint16_t id = 0;       ///< its value in the instance mask
  std::uint16_t classId = 0;  ///< its class in the ground truth (classIdOf)
  std::string className;      ///< categoryName
  int instance = 0;           ///< which of its category's instances (0..3)
  /// object-track recordings (hasPose): how many ToF pixels see the object, the mean of their exact
  /// hit points on it (its visible surface's centroid; zero when unseen) and its pose, the origin
  /// on the table and the rotation of its local frame, all in the ToF camera's frame (metres).
  bool hasPose = false;
  int pixels = 0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero(), position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
};

/// The scene's non-background objects in renderInstances' numbering.
std::vector<TruthInstance> truthInstances(const Scene& scene);
/// The same with their poses (hasPose), from renderInstances' mask and hit points of the scene.
std::vector<TruthInstance> truthInstancesWithPoses(const Scene& scene, const cv::Mat& instances, const cv::Mat& hitPoints);

/// `folder`/instances/NNNNNN.png
std::string instanceMaskPath(const std::string& folder, int frame);
/// True when `folder` (a recording) holds instances.json.
bool hasInstanceTruth(const std::string& folder);
/// Writes `folder`/instances.json (format tofworkbench.synthetic-instances, version 1).
void writeInstanceIndex(const std::string& folder, const std::vector<std::vector<TruthInstance>>& frames);
/// Reads it back: one list per frame. FileNotFoundError / BadInputError / UnsupportedFormatError
/// naming the file.
std::vector<std::vector<TruthInstance>> readInstanceIndex(const std::string& folder);
/// Frame `frame`'s instance mask (CV_16UC1 of `width` x `height`; BadInputError naming the file otherwise).
cv::Mat readInstanceMask(const std::string& folder, int frame, int width, int height);

}  // namespace tof::synth
