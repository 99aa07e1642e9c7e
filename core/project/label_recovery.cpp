#include "core/project/label_recovery.h"

#include <algorithm>
#include <filesystem>
#include <sstream>

#include <opencv2/core.hpp>

#include "core/error/errors.h"

namespace tof::project {
namespace fs = std::filesystem;

std::string LabelRecovery::summary() const {
  if (!recovered()) return {};
  std::ostringstream s;
  s << edits << (edits == 1 ? " label edit" : " label edits") << " on ";
  bool firstRecording = true;
  for (const auto& [id, list] : frames) {
    if (!firstRecording) s << "; ";
    firstRecording = false;
    s << (list.size() == 1 ? "frame " : "frames ");
    // At most eight frames named, then how many more.
    for (std::size_t i = 0; i < list.size() && i < 8; ++i) s << (i ? ", " : "") << list[i];
    if (list.size() > 8) s << " and " << list.size() - 8 << " more";
    s << " of " << id;
  }
  return s.str();
}

LabelRecovery recoverLabelJournal(const Project& project) {
  LabelRecovery r;
  const std::string path = labels::labelJournalPath(project.folder);
  if (!fs::exists(path)) return r;
  const labels::JournalLock lock(path);
  if (!lock.held()) {
    r.inUse = true;
    return r;
  }
  const labels::JournalContents c = labels::readLabelJournal(path);
  r.end = c.end;
  if (c.end == labels::JournalEnd::NoFile) return r;
  if (c.end != labels::JournalEnd::Clean) r.problem = c.problem;
  r.records = c.edits.size();

  auto known = [&](const std::string& id) {
    if (project.findRecording(id)) return true;
    return std::any_of(project.removedRecordings.begin(), project.removedRecordings.end(), [&](const ProjectRecording& x) { return x.id == id; });
  };
  // The records of each frame, in the journal's order (the order they were painted in).
  std::map<std::pair<std::string, int>, std::vector<const labels::JournalEdit*>> byFrame;
  for (const labels::JournalEdit& e : c.edits) {
    if (!known(e.recordingId)) {
      r.skipped.push_back("record " + std::to_string(e.sequence) + ": the project has no recording '" + e.recordingId + "'");
      continue;
    }
    byFrame[{e.recordingId, e.frame}].push_back(&e);
  }
  for (const auto& [key, edits] : byFrame) {
    const auto& [id, frame] = key;
    cv::Mat labels;
    try {
      labels = hasLabels(project, id, frame) ? loadPaintedLabels(project, id, frame)
                                            : cv::Mat::zeros(edits.front()->height, edits.front()->width, CV_16UC1);
    } catch (const BadInputError& e) {
      r.skipped.push_back(std::string("frame ") + std::to_string(frame) + " of " + id + ": " + e.what());
      continue;
    }
    const cv::Mat before = labels.clone();
    std::size_t changed = 0;
    std::int64_t newest = 0;
    for (const labels::JournalEdit* e : edits) {
      try {
        if (labels::applyJournalEdit(labels, *e)) ++changed, newest = std::max(newest, e->timeMs);
      } catch (const BadInputError& bad) {
        r.skipped.push_back("record " + std::to_string(e->sequence) + ": " + bad.what());
      }
    }
    if (changed == 0 || cv::countNonZero(labels != before) == 0) continue;  // already in the label file
    saveLabels(project, id, frame, labels);
    r.edits += changed;
    r.frames[id].push_back(frame);
    r.newestEditMs = std::max(r.newestEditMs, newest);
  }
  // Every whole record is in the label files now. What could not be read or applied is kept.
  const bool keep = !r.skipped.empty() || c.end == labels::JournalEnd::BadChecksum || c.end == labels::JournalEnd::NewerVersion ||
                    c.end == labels::JournalEnd::BadRecord;
  if (keep) {
    r.keptAside = labels::setJournalAside(path);
  } else {
    std::error_code ec;
    fs::remove(path, ec);
    if (ec) throw WriteError(path, "cannot empty the label journal: " + ec.message());
  }
  return r;
}

}  // namespace tof::project
