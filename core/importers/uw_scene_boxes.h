#pragma once
// The labelled object boxes of the UW RGB-D Scenes dataset v1 (Lai et al. 2011): a scene's
// <scene>.mat holds 'bboxes', a cell per frame of struct arrays {category, instance, top,
// bottom, left, right} (1-based inclusive pixel boxes on the 640x480 frames).
#include <opencv2/core/types.hpp>
#include <string>
#include <vector>

namespace tof::importers {

struct LabelledBox {
  std::string category;
  int instance = 0;
  cv::Rect box;  ///< 0-based, width = right - left + 1
};

/// One entry per frame (cell), in the file's order: frame k of the scene is table_1_{k+1}.
/// Throws FileNotFoundError / BadInputError naming the file (no 'bboxes', or not that layout).
std::vector<std::vector<LabelledBox>> readUwSceneBoxes(const std::string& matPath);

}  // namespace tof::importers
