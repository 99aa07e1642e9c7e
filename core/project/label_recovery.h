#pragma once
// Opening a project after the workbench stopped without saving: the label journal's edits
// (core/labels/label_journal.h) that are not in the label files yet are applied to them, the
// files written (atomically), and the journal emptied. The workbench does this on every project
// open; the kill tests do it after each kill.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/labels/label_journal.h"
#include "core/project/project.h"

namespace tof::project {

struct LabelRecovery {
  std::size_t records = 0;  ///< records the journal held (whole ones)
  std::size_t edits = 0;    ///< of them, those that changed labels: painted and not saved before
  /// The frames whose label files were written, per recording id, in order.
  std::map<std::string, std::vector<int>> frames;
  std::vector<std::string> skipped;  ///< records that could not be applied, and why (recording gone, damaged file)
  labels::JournalEnd end = labels::JournalEnd::NoFile;
  std::string problem;    ///< how the journal ended when not cleanly (a torn tail is the normal end of a kill)
  std::string keptAside;  ///< where the journal went when some of it could not be applied or read
  std::int64_t newestEditMs = 0;  ///< when the newest record applied was painted (ms since 1970)
  /// Another workbench has the project open and writes the journal: nothing was read or applied.
  bool inUse = false;

  bool recovered() const { return edits > 0; }
  /// "12 label edits on frames 3, 4 of r1" (empty when nothing was recovered).
  std::string summary() const;
};

/// Applies the journal of `project` (labelJournalPath) to its label files and empties it; a
/// journal that could not all be applied or read is kept aside (keptAside) instead, so nothing in
/// it is lost. No journal: nothing happens. Throws WriteError naming the file, the journal left
/// as it was, when a label file cannot be written. A journal another workbench holds (JournalLock)
/// is left alone (inUse).
LabelRecovery recoverLabelJournal(const Project& project);

}  // namespace tof::project
