#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "core/error/errors.h"
#include "core/geometry/detail/pcl_peers.h"

namespace tof::geometry::detail {
namespace {

constexpr const char* kModule = "libtof_pcl_peers.so";

/// Where the module may be: $TOF_MODULE_DIR, beside the program (installed layout: bin/ and
/// LIBDIR/tofworkbench/ under one prefix, LIBDIR being lib, or lib/x86_64-linux-gnu when Debian's
/// GNUInstallDirs configured for /usr), the build tree, the configured install prefix.
std::vector<std::string> candidates() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("TOF_MODULE_DIR"); env && *env) dirs.emplace_back(env);
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
#ifdef TOF_MODULE_RELATIVE_DIR
  if (!ec) dirs.push_back((exe.parent_path().parent_path() / TOF_MODULE_RELATIVE_DIR).string());
#endif
  if (!ec) dirs.push_back((exe.parent_path().parent_path() / "lib" / "tofworkbench").string());
#ifdef TOF_MODULE_BUILD_DIR
  dirs.emplace_back(TOF_MODULE_BUILD_DIR);
#endif
#ifdef TOF_MODULE_INSTALL_DIR
  dirs.emplace_back(TOF_MODULE_INSTALL_DIR);
#endif
  return dirs;
}

const PclPeers* load(std::string& error) {
  std::string tried;
  for (const std::string& dir : candidates()) {
    const std::string path = (std::filesystem::path(dir) / kModule).string();
    if (!std::filesystem::exists(path)) {
      tried += (tried.empty() ? "" : ", ") + dir;
      continue;
    }
    void* lib = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
      const char* e = dlerror();
      error = "cannot load the PCL reference module " + path + ": " + (e ? e : "dlopen failed");
      return nullptr;
    }
    using Entry = const PclPeers* (*)();
    const auto entry = reinterpret_cast<Entry>(dlsym(lib, "tof_pcl_peers_v1"));
    const PclPeers* peers = entry ? entry() : nullptr;
    if (!peers || peers->version != PclPeers::kVersion) {
      error = path + " is not this build's PCL reference module";
      return nullptr;
    }
    return peers;  // stays loaded for the rest of the process
  }
  error = std::string("the PCL reference module ") + kModule + " was not found (looked in " + tried +
          "; set TOF_MODULE_DIR to its folder)";
  return nullptr;
}

}  // namespace

const PclPeers& pclPeers() {
  static std::string error;
  static const PclPeers* peers = load(error);
  if (!peers) throw Error(error);
  return *peers;
}

}  // namespace tof::geometry::detail
