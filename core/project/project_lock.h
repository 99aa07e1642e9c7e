#pragma once
// One writer of a project at a time. A program that writes to a project (the workbench while it
// has the project open, tofcli's project commands while they run) holds its lock: an flock on
// PROJECT/.project.lock, which also names the holder (program, pid, host, since when) for the
// message the next one gets. The kernel lets go of an flock when its process ends in any way, a
// SIGKILL or a crash included, so a lock left by a killed program never blocks anyone: the file
// stays with the dead holder's name in it, the next program takes the lock and writes its own.
// A project folder that cannot be written gets no lock (ReadOnly): nothing can be written there
// by anyone who has it read-only either.
#include <memory>
#include <string>

#include "core/error/errors.h"

namespace tof::project {

/// Who holds (or held) a project's lock, as its lock file says.
struct ProjectLockHolder {
  std::string program;  ///< "tofworkbench", "tofcli project add"
  long long pid = 0;
  std::string host;
  std::string sinceUtc;  ///< ISO 8601 UTC ("2026-12-24T07:01:02Z")

  bool known() const { return pid > 0; }
  /// "tofworkbench (pid 4242 on host kiwi, since 2026-12-24T07:01:02Z)"; "another program" when
  /// the lock file says nothing readable.
  std::string text() const;
};

/// Refused: another program has the project open for writing. where() is the project folder.
class ProjectInUseError : public BadInputError {
 public:
  ProjectInUseError(const std::string& folder, ProjectLockHolder holder);
  const ProjectLockHolder& holder() const { return holder_; }

 private:
  ProjectLockHolder holder_;
};

/// PROJECT/.project.lock
std::string projectLockPath(const std::string& folder);

class ProjectLock {
 public:
  enum class Outcome {
    Taken,     ///< held by this object until it is destroyed
    InUse,     ///< another program holds it: holder() says who
    ReadOnly,  ///< the folder cannot be written (problem() says why): no lock, nothing to protect
  };
  /// Tries (without waiting) to take the lock of the project in `folder` for `program`.
  ProjectLock(const std::string& folder, const std::string& program);
  /// Lets go: the lock file is emptied (a file that still names a holder was left by a program
  /// that stopped without letting go) and closed.
  ~ProjectLock();
  ProjectLock(const ProjectLock&) = delete;
  ProjectLock& operator=(const ProjectLock&) = delete;

  Outcome outcome() const { return outcome_; }
  bool held() const { return outcome_ == Outcome::Taken; }
  const std::string& folder() const { return folder_; }
  /// InUse: who holds it. Taken: this process.
  const ProjectLockHolder& holder() const { return holder_; }
  /// Taken from a holder that stopped without letting go (killed, crashed): who it was
  /// (known() false when the lock was let go properly or never taken before).
  const ProjectLockHolder& previous() const { return previous_; }
  /// ReadOnly: the system's reason ("Read-only file system", "Permission denied").
  const std::string& problem() const { return problem_; }

 private:
  std::string folder_;
  Outcome outcome_ = Outcome::ReadOnly;
  ProjectLockHolder holder_, previous_;
  std::string problem_;
  int fd_ = -1;
};

/// For a command that writes to the project in `folder`: its lock, taken for `program` and held
/// while the returned object lives. Throws ProjectInUseError naming the holder if another
/// program has it. A read-only folder gives a lock not held: the write then fails naming what it
/// could not write. nullptr when `folder` holds no project.json (the command's read says so).
/// A project.json this build cannot read is refused as loadProject refuses it, before the lock
/// file is made.
std::unique_ptr<ProjectLock> lockProjectForWriting(const std::string& folder, const std::string& program);

}  // namespace tof::project
