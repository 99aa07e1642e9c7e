#pragma once
// Core-internal: the class table as it appears inside recording and project manifests.
#include <nlohmann/json.hpp>
#include <string>

#include "core/labels/class_table.h"

namespace tof::labels::detail {

nlohmann::json classTableToJson(const ClassTable& t);
ClassTable classTableFromJson(const nlohmann::json& j, const std::string& path);

}  // namespace tof::labels::detail
