#pragma once
// The hidden folder a recording, a project copy or a crops dataset is built in before one rename
// puts it in place (`.NAME.partial-TAG` beside the target NAME), and the removal of those that a
// killed writer left behind.
//
// While a staging folder exists its writer holds an exclusive lock (flock) on the sibling file
// `.NAME.partial-TAG.lock`. The kernel drops the lock with the process, however it ends, so a
// folder whose lock nobody holds belongs to no running writer: removeAbandonedStaging removes it
// (and puts back a target that a writer killed between its two renames had moved aside).
#include <filesystem>

namespace tof::serial {

class StagingFolder {
 public:
  /// Removes what killed writers to `target` left (removeAbandonedStaging), then creates a new
  /// `.NAME.partial-TAG` beside `target` (its parent must exist) and takes its lock; throws
  /// WriteError naming the parent folder when it cannot.
  explicit StagingFolder(const std::filesystem::path& target);
  /// Removes the folder (unless kept) and then the lock file.
  ~StagingFolder();
  StagingFolder(const StagingFolder&) = delete;
  StagingFolder& operator=(const StagingFolder&) = delete;

  const std::filesystem::path& path() const { return path_; }
  /// The folder was renamed into place: the destructor leaves what is at path() alone (after a
  /// rename exchange that is the old target, which the writer removes itself).
  void keep() { keep_ = true; }

 private:
  std::filesystem::path path_, lock_;
  int lockFd_ = -1;
  bool keep_ = false;
};

/// Removes the staging folders beside `target` whose writers are gone (every one left by a killed
/// import, save or export to that target), and their lock files; a target that a killed writer had
/// moved aside (`.NAME.partial-TAG.old`) while none is in its place is put back instead. Best
/// effort: what cannot be removed (a read-only folder) stays. Returns how many it removed or put
/// back.
int removeAbandonedStaging(const std::filesystem::path& target);
/// The same for every target in `folder` (a project's recordings folder when the project opens).
int removeAbandonedStagingIn(const std::filesystem::path& folder);

}  // namespace tof::serial
