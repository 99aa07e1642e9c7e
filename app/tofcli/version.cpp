// tofcli --version: the version and build commit (generated header) and the libraries'
// versions, those linked as the loader found them at run time, PCL as it was built against.
#include "app/tofcli/version.h"

#include <oneapi/tbb/version.h>

#include <Eigen/Core>
#include <opencv2/core/utility.hpp>
#include <sstream>

#include "tof_build_info.h"

namespace tofcli {

std::string versionText() {
  std::ostringstream s;
  s << "tofcli " << TOF_VERSION << "\n";
  s << "commit " << TOF_BUILD_COMMIT;
  if (*TOF_BUILD_COMMIT_DATE) s << " (" << TOF_BUILD_COMMIT_DATE << ")";
  s << "\nOpenCV " << cv::getVersionString() << ", Eigen " << EIGEN_WORLD_VERSION << '.' << EIGEN_MAJOR_VERSION << '.'
    << EIGEN_MINOR_VERSION << ", oneTBB " << TBB_runtime_version() << "\n";
  s << "PCL " << TOF_PCL_VERSION << " (in the reference module lib/tofworkbench/libtof_pcl_peers.so, loaded on demand)\n";
  s << "Qt: not linked (the workbench, tofworkbench, is the Qt program)";
  return s.str();
}

std::string softwareVersion(const std::string& command) { return "tofworkbench " TOF_VERSION " (tofcli " + command + ")"; }

}  // namespace tofcli
