#include "core/project/class_edits.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <utility>

#include "core/error/errors.h"
#include "core/io/image_io.h"
#include "core/io/recording.h"
#include "core/serial/atomic_file.h"
#include "core/serial/folder_copy.h"

namespace fs = std::filesystem;

namespace tof::project {
namespace {

/// New label files written beside the old ones (hidden names paintedFrames ignores), swapped in
/// together. The old files stay as hard links (copies where the file system has none) until
/// destruction, so that rollback() can put them back; whatever is left over is removed then.
class LabelFileSwap {
 public:
  LabelFileSwap() = default;
  LabelFileSwap(const LabelFileSwap&) = delete;
  LabelFileSwap& operator=(const LabelFileSwap&) = delete;
  ~LabelFileSwap() {
    for (const File& f : files_) {
      std::error_code ec;
      if (!stagedGone_) fs::remove(f.staged, ec);
      fs::remove(f.backup, ec);  // the new file (or, after a rollback, the old one) is in place
    }
  }

  void stage(const std::string& target, const cv::Mat& labels) {
    const fs::path t(target);
    File f{target, (t.parent_path() / ("." + t.filename().string() + ".class-edit")).string(),
           (t.parent_path() / ("." + t.filename().string() + ".class-edit-old")).string()};
    files_.push_back(f);
    serial::writeFileAtomic(f.staged, io::encodeImage(labels, ".png", target));
    std::error_code ec;
    fs::remove(f.backup, ec);  // left over from an edit that was killed
    fs::create_hard_link(target, f.backup, ec);
    if (ec) {
      // No hard links here (FAT, some network shares): a copy, through folder_copy's file copy,
      // whose message on a full disk says "No space left on device" (std::filesystem::copy_file
      // says "Input/output error" and names the source).
      try {
        serial::copyFile(target, f.backup);
      } catch (const Error& e) {
        throw WriteError(target, std::string("cannot keep a copy of the old label file for the edit (") + e.what() +
                                     "); no label file was changed");
      }
    }
  }

  /// Renames every new file over its old one; puts the old ones back if one rename fails.
  void commit() {
    for (size_t i = 0; i < files_.size(); ++i) {
      if (std::rename(files_[i].staged.c_str(), files_[i].target.c_str()) != 0) {
        const std::string why = std::strerror(errno);
        restore(i);
        throw WriteError(files_[i].target, "cannot replace the label file: " + why + "; no label file was changed");
      }
    }
    stagedGone_ = true;
  }

  /// After commit(): the old files back in place.
  void rollback() {
    restore(files_.size());
  }

 private:
  struct File {
    std::string target, staged, backup;
  };

  /// Puts back the old versions of the first `n` files (those already replaced).
  void restore(size_t n) {
    std::string failed;
    for (size_t i = 0; i < n; ++i)
      if (std::rename(files_[i].backup.c_str(), files_[i].target.c_str()) != 0) failed += (failed.empty() ? "" : ", ") + files_[i].target;
    stagedGone_ = true;
    for (size_t i = n; i < files_.size(); ++i) {
      std::error_code ec;
      fs::remove(files_[i].staged, ec);
    }
    if (!failed.empty()) {
      // The old versions stay beside them: say where rather than lose them.
      for (size_t i = 0; i < n; ++i) files_[i].backup.clear();
      throw WriteError(failed, "cannot put the old label file(s) back; each old one is kept beside it as .NAME.class-edit-old");
    }
  }

  std::vector<File> files_;
  bool stagedGone_ = false;  // renamed into place or removed: the destructor leaves them alone
};

struct FrameRef {
  std::string recordingId;
  int frame;
};

/// Writes every changed label image (through `change`, which returns whether it changed the
/// image it is given) and then project.json with `table`, all or nothing.
template <class Change>
void rewriteLabels(const Project& project, const std::vector<FrameRef>& frames, const labels::ClassTable& table, const JobControl& job,
                   Change change) {
  LabelFileSwap swap;
  const long total = static_cast<long>(frames.size());
  for (long i = 0; i < total; ++i) {
    job.checkCancelled();
    job.report(i, total, "relabelling");
    const FrameRef& f = frames[static_cast<size_t>(i)];
    cv::Mat labels = loadPaintedLabels(project, f.recordingId, f.frame);
    if (change(static_cast<size_t>(i), labels)) swap.stage(labelPath(project, f.recordingId, f.frame), labels);
  }
  job.checkCancelled();  // the last moment to stop: from here on the edit completes or fails
  swap.commit();
  try {
    Project copy = project;
    copy.classes = table;
    saveProject(copy);
  } catch (...) {
    swap.rollback();
    throw;
  }
  job.report(total, total, "relabelling");
}

void checkFits(const cv::Mat& labels, const labels::LabelEdit& e, const std::string& where) {
  const auto n = static_cast<int>(labels.total());
  for (int p : e.pixels)
    if (p < 0 || p >= n) throw BadInputError(where, "the label file no longer matches the edit (it has " + std::to_string(labels.cols) +
                                                        "x" + std::to_string(labels.rows) + " pixels)");
}

}  // namespace

long ClassEdit::changedPixels() const {
  long n = 0;
  for (const auto& l : labels) n += static_cast<long>(l.edit.pixels.size());
  return n;
}

std::vector<std::string> labelledRecordingIds(const Project& project) {
  std::vector<std::string> ids;
  for (const auto& r : project.removedRecordings) ids.push_back(r.id);
  for (const auto& r : project.recordings) ids.push_back(r.id);
  return ids;
}

ClassEdit remapClasses(const Project& project, const std::vector<std::uint16_t>& from, std::uint16_t into, const labels::ClassTable& after,
                       const JobControl& job) {
  std::vector<FrameRef> frames;
  for (const auto& id : labelledRecordingIds(project))
    for (int f : paintedFrames(project, id)) frames.push_back({id, f});
  ClassEdit edit{project.classes, after, {}};
  rewriteLabels(project, frames, after, job, [&](size_t i, cv::Mat& labels) {
    labels::LabelEdit e = labels::remapLabels(labels, from, into);
    if (e.empty()) return false;
    e.frame = frames[i].frame;
    edit.labels.push_back({frames[i].recordingId, std::move(e)});
    return true;
  });
  return edit;
}

ClassEdit mergeClass(const Project& project, std::uint16_t from, std::uint16_t into, const JobControl& job) {
  const labels::ClassInfo* source = project.classes.find(from);
  if (!source) throw InvalidArgumentError("the project has no class with id " + std::to_string(from));
  if (from == into) throw InvalidArgumentError("cannot merge class '" + source->name + "' into itself");
  if (into != labels::kUnlabelled && !project.classes.find(into))
    throw InvalidArgumentError("cannot merge class '" + source->name + "' into class id " + std::to_string(into) +
                               ": the project has no such class");
  labels::ClassTable after = project.classes;
  after.remove(from);
  return remapClasses(project, {from}, into, after, job);
}

ClassEdit deleteClass(const Project& project, std::uint16_t id, const JobControl& job) {
  return mergeClass(project, id, labels::kUnlabelled, job);
}

void applyClassEdit(const Project& project, const ClassEdit& edit, bool undo, const JobControl& job) {
  std::vector<FrameRef> frames;
  for (const auto& l : edit.labels) frames.push_back({l.recordingId, l.edit.frame});
  rewriteLabels(project, frames, undo ? edit.before : edit.after, job, [&](size_t i, cv::Mat& labels) {
    const RecordingLabelEdit& l = edit.labels[i];
    checkFits(labels, l.edit, labelPath(project, l.recordingId, l.edit.frame));
    labels::applyEdit(labels, l.edit, undo);
    return true;
  });
}

}  // namespace tof::project
