#pragma once
// A frame's cloud as PLY or PCD, with the fields users take into other tools: colour, the
// labels (painted, ground truth or predicted) and the forest's posterior per class.
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

namespace tof::exporters {

struct CloudFields {
  cv::Mat points;                       ///< CV_32FC3 on the depth grid, NaN where invalid
  cv::Mat colour;                       ///< CV_8UC3 BGR on the grid, optional
  cv::Mat labels;                       ///< CV_16UC1 class ids on the grid, optional
  cv::Mat posterior;                    ///< CV_32FC(C) on the grid, optional
  std::vector<std::string> classNames;  ///< one per posterior channel (field names p_<name>)
};

enum class CloudFormat { Ply, Pcd };

/// By the file's extension (.ply, .pcd); InvalidArgumentError for any other.
CloudFormat cloudFormatOf(const std::string& path);

/// Writes binary little-endian, atomically. PLY keeps the valid points only; PCD stays
/// organized (WIDTH x HEIGHT = the depth grid, NaN points where invalid), as PCL expects of
/// sensor clouds, with colour as PCL's packed "rgb" float and the label as "label" (uint32).
/// Returns the number of valid points. InvalidArgumentError for grids of different sizes.
long writeCloud(const std::string& path, const CloudFields& fields);

}  // namespace tof::exporters
