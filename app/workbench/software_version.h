#pragma once
// The name and version the workbench writes into what it makes (a model's provenance), from
// CMake's project version (the generated tof_build_info.h; only this file's .cpp includes it, so
// a new commit recompiles one file).
#include <string>

namespace tof::workbench {

/// "tofworkbench X.Y.Z".
std::string softwareVersion();

}  // namespace tof::workbench
