#pragma once
// Whole objects on a table (seeds 001 and 002): what segmentation finds in one frame and what
// descriptors, classifiers and tracking read. Plain data: no PCL type, no Qt.
#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>
#include <string>
#include <vector>

namespace tof::objects {

/// A plane n . p + d = 0 in the depth camera's frame (metres), n of unit length pointing
/// towards the camera (n . p < 0 ... the camera at the origin sees its front side).
struct Plane {
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();
  float d = 0;
  int inliers = 0;          ///< points within the fitting tolerance
  float rmsResidual = 0;    ///< metres, over the inliers
  bool found() const { return inliers > 0; }
  /// Signed distance of p above the plane (positive on the camera's side).
  float height(const Eigen::Vector3f& p) const { return normal.dot(p) + d; }
};

/// One object in one frame.
struct SegmentedObject {
  int id = 0;                 ///< 1-based within the frame, the value in the frame's label mask
  cv::Rect box;               ///< bounding box of the mask on the depth grid (pixels)
  cv::Mat mask;               ///< CV_8UC1 of box.size(), 255 on the object's depth pixels
  int pixelCount = 0;         ///< depth pixels of the object
  cv::Mat cloud;              ///< CV_32FC3, pixelCount x 1: the object's points (metres, depth camera frame)
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  Eigen::Matrix3f axes = Eigen::Matrix3f::Identity();  ///< columns: principal axes, largest variance first
  Eigen::Vector3f halfExtent = Eigen::Vector3f::Zero(); ///< oriented box: half sizes along the axes (metres)
  Eigen::Vector3f boxCentre = Eigen::Vector3f::Zero();  ///< oriented box: its centre (not the centroid for a lopsided object)
  /// The object in the full-resolution colour image of `colourCamera` (through the rig's
  /// calibration), empty when the frame has no colour or the object projects outside it.
  int colourCamera = 0;
  cv::Rect colourBox;         ///< in the colour image's pixels
  cv::Mat colourCrop;         ///< CV_8UC3 BGR, colourBox.size()
  cv::Mat colourMask;         ///< CV_8UC1 of colourBox.size(), 255 where the object is seen
  bool touchesBorder = false; ///< the mask reaches the depth image's border (the object may be cut)
  bool merged = false;        ///< flagged as likely several touching objects
  // Filled by a classifier:
  std::uint16_t classId = 0;  ///< 0: not classified
  std::string className;
  float confidence = 0;       ///< posterior of classId
};

/// What segmentation returns for a frame.
struct FrameObjects {
  Plane plane;                         ///< the table (not found: no objects by the plane methods)
  cv::Mat labels;                      ///< CV_16UC1 on the depth grid: 0 none, else the object's id
  std::vector<SegmentedObject> objects;
  std::string note;                    ///< why nothing was found, when nothing was ("no plane found: ...")
};

}  // namespace tof::objects
