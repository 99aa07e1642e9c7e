#include "core/project/project_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/project/project.h"
#include "core/serial/json_file.h"

namespace fs = std::filesystem;

namespace tof::project {
namespace {

constexpr std::size_t kMaxLockFileBytes = 4096;  // a holder's line is about 120 bytes

std::string hostName() {
  char name[HOST_NAME_MAX + 1] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "unknown host";
  return name;
}

/// The holder the lock file names; not known() when it names none (emptied, torn, foreign).
ProjectLockHolder readHolder(int fd) {
  ProjectLockHolder h;
  std::string text(kMaxLockFileBytes, '\0');
  const ssize_t n = ::pread(fd, text.data(), text.size(), 0);
  if (n <= 0) return h;
  text.resize(static_cast<std::size_t>(n));
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    if (!j.is_object()) return h;
    h.program = j.value("program", std::string());
    h.pid = j.value("pid", 0LL);
    h.host = j.value("host", std::string());
    h.sinceUtc = j.value("since", std::string());
  } catch (const nlohmann::json::exception&) {
    return {};  // being written this moment, or not ours: the holder is not known
  }
  return h;
}

}  // namespace

std::string ProjectLockHolder::text() const {
  if (!known()) return "another program";
  std::string t = (program.empty() ? std::string("a program") : program) + " (pid " + std::to_string(pid);
  if (!host.empty()) t += " on host " + host;
  if (!sinceUtc.empty()) t += ", since " + sinceUtc;
  return t + ")";
}

ProjectInUseError::ProjectInUseError(const std::string& folder, ProjectLockHolder holder)
    : BadInputError(folder, "the project is open in " + holder.text() +
                                ": close it there first (two programs writing one project would overwrite each other's work)"),
      holder_(std::move(holder)) {}

std::string projectLockPath(const std::string& folder) { return (fs::path(folder) / ".project.lock").string(); }

ProjectLock::ProjectLock(const std::string& folder, const std::string& program) : folder_(folder) {
  const std::string path = projectLockPath(folder);
  // A folder the user cannot write: root passes access() on a folder without write permission
  // but not on a read-only mount; an ordinary user's open() of an existing lock file may succeed
  // where the folder itself is closed to them. Either says: nothing can be written here.
  if (::access(folder.c_str(), W_OK) != 0) {
    problem_ = std::strerror(errno);
    return;
  }
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    problem_ = std::strerror(errno);
    return;
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    if (err == EWOULDBLOCK) {
      outcome_ = Outcome::InUse;
      holder_ = readHolder(fd);
    } else {
      problem_ = std::strerror(err);  // a file system without locks: treated as one nobody may write
    }
    ::close(fd);
    return;
  }
  fd_ = fd;
  outcome_ = Outcome::Taken;
  previous_ = readHolder(fd);  // a holder that let go empties the file
  holder_.program = program;
  holder_.pid = static_cast<long long>(::getpid());
  holder_.host = hostName();
  holder_.sinceUtc = serial::utcNow();
  const std::string text = nlohmann::json{{"program", holder_.program},
                                          {"pid", holder_.pid},
                                          {"host", holder_.host},
                                          {"since", holder_.sinceUtc}}
                               .dump() +
                           "\n";
  // Written whole at the start, then cut to its length: a reader sees the old holder, the new
  // one, or (for a moment) a mix it cannot parse and calls "another program".
  if (::pwrite(fd_, text.data(), text.size(), 0) == static_cast<ssize_t>(text.size()))
    (void)::ftruncate(fd_, static_cast<off_t>(text.size()));
  // A lock file that cannot be written (a full disk) still locks: only the holder's name is lost.
}

ProjectLock::~ProjectLock() {
  if (fd_ < 0) return;
  (void)::ftruncate(fd_, 0);  // let go properly: the next holder finds no name in it
  ::close(fd_);               // releases the flock
}

std::unique_ptr<ProjectLock> lockProjectForWriting(const std::string& folder, const std::string& program) {
  std::error_code ec;
  if (!fs::is_regular_file(projectManifestPath(folder), ec)) return nullptr;  // not a project: no lock file dropped there
  (void)loadProject(folder);  // one this build cannot read (a newer version) is refused before anything is made in it
  auto lock = std::make_unique<ProjectLock>(folder, program);
  if (lock->outcome() == ProjectLock::Outcome::InUse) throw ProjectInUseError(folder, lock->holder());
  return lock;
}

}  // namespace tof::project
