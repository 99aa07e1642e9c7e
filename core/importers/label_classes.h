#pragma once
// Core-internal: the classes of an import's label images - from a class-name file, or from the
// values the images hold - and label images turned into class ids.
#include <map>
#include <opencv2/core/mat.hpp>
#include <string>

#include "core/importers/import_plan.h"

namespace tof::importers {

/// A class-name file: JSON {"value": "name", ...} or lines "value name". BadInputError naming
/// the file (and line).
std::map<int, std::string> readClassFile(const std::string& path);

/// plan.info.classes and plan.labelClass from the class file of the options, or from the values
/// of every frame's label image. A two-valued image without a palette is a foreground mask:
/// 0 "background" and `maskClassName` ("object" if empty).
void planLabels(ImportPlan& plan, const ImportOptions& options, const std::string& maskClassName);

/// `labels` (a label image of the depth grid, from `path`) as class ids through plan.labelClass;
/// BadInputError naming the file and pixel for a value that has no class.
cv::Mat labelsAsClasses(const ImportPlan& plan, const cv::Mat& labels, const std::string& path);

}  // namespace tof::importers
