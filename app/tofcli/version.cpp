// tofcli --version: the version and build commit (generated header) and the libraries'
// versions with their licences, the same list as the workbench's Help > About: those linked as
// the loader found them at run time; PCL, Qt and VTK as the build found them (tofcli does not
// load Qt or VTK; PCL is in the reference module, loaded on demand).
#include "app/tofcli/version.h"

#include <oneapi/tbb/version.h>

#include <Eigen/Core>
#include <opencv2/core/utility.hpp>
#include <sstream>

#include "tof_build_info.h"

namespace tofcli {

std::string versionText() {
  std::ostringstream s;
  s << "tofcli " << TOF_VERSION << " (" << TOF_LICENSE << ")\n";
  s << "commit " << TOF_BUILD_COMMIT;
  if (*TOF_BUILD_COMMIT_DATE) s << " (" << TOF_BUILD_COMMIT_DATE << ")";
  s << "\nOpenCV " << cv::getVersionString() << " (Apache-2.0)\n";
  s << "Eigen " << EIGEN_WORLD_VERSION << '.' << EIGEN_MAJOR_VERSION << '.' << EIGEN_MINOR_VERSION << " (MPL-2.0)\n";
  s << "oneTBB " << TBB_runtime_version() << " (Apache-2.0)\n";
  s << "PCL " << TOF_PCL_VERSION << " (BSD-3-Clause; built with, in the reference module lib/tofworkbench/libtof_pcl_peers.so, "
    << "loaded on demand)\n";
  s << "Qt " << TOF_QT_VERSION << " (LGPL-3.0; built with, linked by the workbench only)\n";
  s << "VTK " << TOF_VTK_VERSION << " (BSD-3-Clause; built with, linked by the workbench only)";
  return s.str();
}

std::string softwareVersion(const std::string& command) { return "tofworkbench " TOF_VERSION " (tofcli " + command + ")"; }

}  // namespace tofcli
