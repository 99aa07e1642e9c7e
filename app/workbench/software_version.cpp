#include "app/workbench/software_version.h"

#include "tof_build_info.h"

namespace tof::workbench {

std::string softwareVersion() { return "tofworkbench " TOF_VERSION; }

}  // namespace tof::workbench
