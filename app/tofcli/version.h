#pragma once
#include <string>

namespace tofcli {

/// What `tofcli --version` prints: version, build commit, the libraries tofcli runs with.
std::string versionText();

/// What the models tofcli makes name as their software: "tofworkbench X.Y.Z (tofcli COMMAND)",
/// the version from CMake's project version (only version.cpp includes the generated header).
std::string softwareVersion(const std::string& command);

}  // namespace tofcli
