#include "core/serial/staging_folder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <random>
#include <set>
#include <string>

#include "core/error/errors.h"
#include "core/serial/unique_fd.h"

namespace fs = std::filesystem;

namespace tof::serial {

namespace {

constexpr const char* kPartial = ".partial-";
constexpr const char* kLock = ".lock";
constexpr const char* kOld = ".old";

bool endsWith(const std::string& s, const std::string& end) {
  return s.size() >= end.size() && s.compare(s.size() - end.size(), end.size(), end) == 0;
}

std::string randomTag() {
  std::random_device device;
  std::mt19937_64 rng((static_cast<std::uint64_t>(device()) << 32) ^ device());
  char tag[24];
  std::snprintf(tag, sizeof tag, "%016llx", static_cast<unsigned long long>(rng()));
  return tag;
}

/// `.NAME.partial-TAG` from a staging folder's, its lock file's or its moved-aside target's file
/// name, and NAME; false for any other name.
bool parseStaging(const std::string& file, std::string& base, std::string& name) {
  if (file.size() < 2 || file[0] != '.') return false;
  const size_t at = file.rfind(kPartial);
  if (at == std::string::npos || at < 2) return false;
  base = file;
  for (const char* suffix : {kLock, kOld})
    if (endsWith(base, suffix)) base.erase(base.size() - std::strlen(suffix));
  if (base.size() == at + std::strlen(kPartial)) return false;  // no tag
  name = file.substr(1, at - 1);
  return true;
}

/// Cleans one staging base if no running writer holds its lock.
bool cleanIfAbandoned(const fs::path& folder, const std::string& base, const std::string& name) {
  const fs::path staging = folder / base, lock = folder / (base + kLock), old = folder / (base + kOld);
  UniqueFd fd(::open(lock.c_str(), O_RDWR | O_CLOEXEC));
  if (fd.fd >= 0 && ::flock(fd.fd, LOCK_EX | LOCK_NB) != 0) return false;  // its writer is running
  if (fd.fd < 0 && errno != ENOENT) return false;  // cannot tell (a permission): leave it
  std::error_code ec;
  bool cleaned = false;
  if (fs::exists(old, ec)) {
    // Killed between moving the old target aside and moving the new one in: put the old one back.
    const fs::path target = folder / name;
    if (!fs::exists(target, ec)) {
      fs::rename(old, target, ec);
      cleaned = !ec;
    } else {
      cleaned = fs::remove_all(old, ec) > 0;
    }
  }
  if (fs::exists(staging, ec)) cleaned = fs::remove_all(staging, ec) > 0 || cleaned;
  if (fd.fd >= 0) ::unlink(lock.c_str());
  return cleaned;
}

int clean(const fs::path& folder, const std::string* onlyName) {
  std::set<std::pair<std::string, std::string>> bases;
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    std::string base, name;
    if (parseStaging(it->path().filename().string(), base, name) && (!onlyName || name == *onlyName)) bases.insert({base, name});
  }
  int cleaned = 0;
  for (const auto& [base, name] : bases) cleaned += cleanIfAbandoned(folder, base, name);
  return cleaned;
}

}  // namespace

StagingFolder::StagingFolder(const fs::path& target) {
  const fs::path absolute = fs::absolute(target).lexically_normal();
  const fs::path parent = absolute.parent_path();
  const std::string name = absolute.filename().string();
  clean(parent, &name);  // what writers to the same target that were killed left
  for (int attempt = 0; attempt < 100; ++attempt) {
    const std::string base = "." + name + kPartial + randomTag();
    const fs::path lock = parent / (base + kLock);
    // The lock first, so that a staging folder without one is never a running writer's.
    const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0) {
      if (errno == EEXIST) continue;
      throw WriteError(parent.string(), std::string("cannot create a staging folder's lock file: ") + std::strerror(errno));
    }
    UniqueFd held(fd);
    struct stat opened {}, named {};
    // A cleaner that opened the file before the lock was taken may have removed it: then the lock
    // is on a file nobody else can find, and the name is tried again.
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0 || ::fstat(fd, &opened) != 0 || ::stat(lock.c_str(), &named) != 0 ||
        opened.st_ino != named.st_ino || opened.st_dev != named.st_dev)
      continue;
    std::error_code ec;
    if (!fs::create_directory(parent / base, ec)) {
      ::unlink(lock.c_str());
      if (!ec) continue;  // there already (left by an older version)
      throw WriteError(parent.string(), "cannot create a staging folder: " + ec.message());
    }
    path_ = parent / base;
    lock_ = lock;
    lockFd_ = held.fd;
    held.fd = -1;
    return;
  }
  throw WriteError(parent.string(), "no free name for a staging folder after 100 tries");
}

StagingFolder::~StagingFolder() {
  std::error_code ec;
  if (!keep_) fs::remove_all(path_, ec);
  ::unlink(lock_.c_str());
  ::close(lockFd_);
}

int removeAbandonedStaging(const fs::path& target) {
  const fs::path absolute = fs::absolute(target).lexically_normal();
  const std::string name = absolute.filename().string();
  return clean(absolute.parent_path(), &name);
}

int removeAbandonedStagingIn(const fs::path& folder) { return clean(folder, nullptr); }

}  // namespace tof::serial
