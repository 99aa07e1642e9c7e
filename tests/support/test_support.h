#pragma once
// Helpers shared by the core tests: temporary folders and the real data in ../shared/data.
#include <filesystem>
#include <string>
#include <vector>

namespace tof::test {

/// A fresh folder under the system temp dir, removed with everything in it on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::string str(const std::string& child = "") const { return child.empty() ? path_.string() : (path_ / child).string(); }

 private:
  std::filesystem::path path_;
};

/// ../shared/data relative to the project root, or "" when it is absent (as on a user's machine).
std::string sharedDataDir();

/// Every regular file under `root` (relative paths, sorted), for "nothing was written" checks.
std::vector<std::string> listFiles(const std::filesystem::path& root);

/// Byte contents of a file.
std::string fileBytes(const std::filesystem::path& p);

}  // namespace tof::test

/// Skips the current test unless ../shared/data/<relative> exists; names the file it needs.
#define TOF_REQUIRE_SHARED_DATA(relative, outPath)                                                   \
  do {                                                                                                \
    const std::string tof_dir_ = ::tof::test::sharedDataDir();                                       \
    if (tof_dir_.empty() || !std::filesystem::exists(std::filesystem::path(tof_dir_) / (relative)))   \
      GTEST_SKIP() << "needs ../shared/data/" << (relative) << " (absent here)";                     \
    outPath = (std::filesystem::path(tof_dir_) / (relative)).string();                               \
  } while (0)
