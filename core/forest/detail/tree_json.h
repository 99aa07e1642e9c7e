#pragma once
// Core-internal: a tree of the forest as JSON (node arrays and leaf distributions), the one form
// both model files write (pixel forests and object classifiers). Not a public header.
#include <nlohmann/json.hpp>
#include <string>

#include "core/forest/forest.h"

namespace tof::forest::detail {

nlohmann::json treeToJson(const forest::Tree& t);
/// BadInputError naming `path` where the arrays are missing or differ in length.
forest::Tree treeFromJson(const nlohmann::json& j, const std::string& path);

}  // namespace tof::forest::detail
