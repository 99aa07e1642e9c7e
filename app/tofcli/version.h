#pragma once
#include <string>

namespace tofcli {

/// What `tofcli --version` prints: version, build commit, the libraries tofcli runs with.
std::string versionText();

}  // namespace tofcli
