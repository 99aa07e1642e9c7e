#pragma once
// A folder made read-only for a test, as a read-only disk or another user's folder is: for an
// ordinary user by taking away the write permission of every folder and file under it; for root
// (who ignores permissions) by a read-only bind mount of the folder on itself. Both are undone on
// destruction. ok() is false (and why() says why) when neither can be done: the test skips.
#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>

namespace tof::test {

class ReadOnlyFolder {
 public:
  explicit ReadOnlyFolder(const std::filesystem::path& folder) : folder_(folder) {
    if (::geteuid() == 0) {
      const std::string f = folder.string();
      if (::mount(f.c_str(), f.c_str(), nullptr, MS_BIND | MS_REC, nullptr) != 0) {
        why_ = std::string("cannot bind-mount ") + f + ": " + std::strerror(errno);
        return;
      }
      mounted_ = true;
      if (::mount(nullptr, f.c_str(), nullptr, MS_REMOUNT | MS_BIND | MS_RDONLY, nullptr) != 0) {
        why_ = std::string("cannot remount ") + f + " read-only: " + std::strerror(errno);
        return;
      }
      ok_ = true;
      return;
    }
    namespace fs = std::filesystem;
    std::error_code ec;
    const auto noWrite = fs::perms::owner_write | fs::perms::group_write | fs::perms::others_write;
    for (auto it = fs::recursive_directory_iterator(folder, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
      fs::permissions(it->path(), noWrite, fs::perm_options::remove, ec);
    fs::permissions(folder, noWrite, fs::perm_options::remove, ec);
    ok_ = !ec;
    if (ec) why_ = "cannot take the write permission of " + folder.string() + " away: " + ec.message();
  }
  ~ReadOnlyFolder() {
    if (mounted_) {
      (void)::umount2(folder_.string().c_str(), MNT_DETACH);
      return;
    }
    if (::geteuid() == 0) return;
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::permissions(folder_, fs::perms::owner_write, fs::perm_options::add, ec);
    for (auto it = fs::recursive_directory_iterator(folder_, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
      fs::permissions(it->path(), fs::perms::owner_write, fs::perm_options::add, ec);
  }
  ReadOnlyFolder(const ReadOnlyFolder&) = delete;
  ReadOnlyFolder& operator=(const ReadOnlyFolder&) = delete;

  bool ok() const { return ok_; }
  const std::string& why() const { return why_; }

 private:
  std::filesystem::path folder_;
  bool ok_ = false, mounted_ = false;
  std::string why_;
};

}  // namespace tof::test
