// Class merges and deletions over every label file of a project, all or nothing: a bad file,
// a failed write or a cancel anywhere leaves every file as it was; undo and redo restore
// the pixels exactly.
#include "core/project/class_edits.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/core.hpp>

#include "core/error/errors.h"
#include "core/project/project.h"
#include "tests/support/test_support.h"

namespace fs = std::filesystem;

namespace tof {
namespace {

constexpr std::uint16_t kBackground = 1, kCup = 2, kLid = 3;

/// A project with recordings a and b and a removed one, old, whose labels are kept; a and old
/// have two painted frames, b three. Cup is painted on every frame but b's frame 1.
project::Project paintedProject(const test::TempDir& dir) {
  project::Project p;
  p.folder = dir.str("project");
  p.name = "edits";
  p.recordings = {{"a", "../a"}, {"b", "../b"}};
  p.removedRecordings = {{"old", "../old"}};
  p.classes.add(labels::ClassInfo{kBackground, "background", {90, 90, 90}});
  p.classes.add(labels::ClassInfo{kCup, "cup", {200, 30, 30}});
  p.classes.add(labels::ClassInfo{kLid, "lid", {30, 30, 200}});
  project::saveProject(p);
  const std::map<std::string, std::vector<int>> frames{{"a", {0, 4}}, {"b", {0, 1, 2}}, {"old", {3, 7}}};
  for (const auto& [id, list] : frames)
    for (int f : list) {
      cv::Mat l(12, 16, CV_16UC1, cv::Scalar(kBackground));
      l(cv::Rect(f, 1, 3, 2)).setTo(kLid);
      if (!(id == "b" && f == 1)) l(cv::Rect(2 + f, 5, 4, 3)).setTo(kCup);
      project::saveLabels(p, id, f, l);
    }
  return p;
}

/// Every file under the project (hidden ones too) with its bytes.
std::map<std::string, std::string> snapshot(const project::Project& p) {
  std::map<std::string, std::string> files;
  for (const auto& f : test::listFiles(p.folder)) files[f] = test::fileBytes(fs::path(p.folder) / f);
  return files;
}

int count(const cv::Mat& labels, std::uint16_t value) { return cv::countNonZero(labels == value); }

TEST(ClassEdits, MergeRelabelsEveryPaintedFrameOfEveryRecordingRemovedOnesIncluded) {
  test::TempDir dir;
  const project::Project p = paintedProject(dir);
  const std::string untouched = test::fileBytes(fs::path(project::labelFolder(p, "b")) / "000001.png");
  std::vector<long> done;
  JobControl job;
  job.progress = [&](long d, long total, const std::string&) {
    EXPECT_EQ(total, 7);
    done.push_back(d);
  };
  const project::ClassEdit edit = project::mergeClass(p, kCup, kLid, job);
  EXPECT_EQ(done.front(), 0);
  EXPECT_EQ(done.back(), 7);

  ASSERT_EQ(edit.labels.size(), 6u);  // every frame but b's frame 1
  EXPECT_EQ(edit.labels.front().recordingId, "old");
  EXPECT_EQ(edit.labels.front().edit.frame, 3);
  EXPECT_EQ(edit.changedPixels(), 6 * 12);
  EXPECT_EQ(edit.before, p.classes);
  EXPECT_FALSE(edit.after.find(kCup));
  EXPECT_TRUE(edit.after.find(kLid));
  for (const auto& id : {"a", "b", "old"})
    for (int f : project::paintedFrames(p, id)) {
      const cv::Mat l = project::loadPaintedLabels(p, id, f);
      EXPECT_EQ(count(l, kCup), 0) << id << " frame " << f;
      EXPECT_EQ(count(l, kLid), std::string(id) == "b" && f == 1 ? 6 : 18) << id << " frame " << f;
    }
  EXPECT_EQ(test::fileBytes(fs::path(project::labelFolder(p, "b")) / "000001.png"), untouched);  // nothing to change: not rewritten
  EXPECT_EQ(project::loadProject(p.folder).classes, edit.after);
  EXPECT_EQ(p.classes, edit.before);  // the caller's project is the caller's to update

  // Undo gives back every pixel and the table; redo does the edit again.
  project::Project now = p;
  now.classes = edit.after;
  const auto merged = snapshot(now);
  project::applyClassEdit(now, edit, true);
  EXPECT_EQ(project::loadProject(p.folder).classes, p.classes);
  for (const auto& id : {"a", "old"})
    for (int f : project::paintedFrames(p, id)) EXPECT_EQ(count(project::loadPaintedLabels(p, id, f), kCup), 12) << id << " frame " << f;
  project::applyClassEdit(p, edit, false);
  EXPECT_EQ(snapshot(now), merged);
}

TEST(ClassEdits, DeleteLeavesTheClassPixelsUnlabelled) {
  test::TempDir dir;
  const project::Project p = paintedProject(dir);
  const project::ClassEdit edit = project::deleteClass(p, kCup);
  EXPECT_EQ(edit.labels.size(), 6u);
  const cv::Mat l = project::loadPaintedLabels(p, "a", 4);
  EXPECT_EQ(count(l, kCup), 0);
  EXPECT_EQ(count(l, labels::kUnlabelled), 12);
  EXPECT_EQ(count(l, kLid), 6);
  EXPECT_EQ(project::loadProject(p.folder).classes.size(), 2u);
}

TEST(ClassEdits, RefusesClassesTheProjectDoesNotHaveBeforeAnyWork) {
  test::TempDir dir;
  const project::Project p = paintedProject(dir);
  const auto before = snapshot(p);
  EXPECT_THROW(project::mergeClass(p, 9, kLid), InvalidArgumentError);
  EXPECT_THROW(project::mergeClass(p, kCup, kCup), InvalidArgumentError);
  EXPECT_THROW(project::mergeClass(p, kCup, 9), InvalidArgumentError);
  EXPECT_THROW(project::deleteClass(p, labels::kUnlabelled), InvalidArgumentError);
  EXPECT_EQ(snapshot(p), before);
}

TEST(ClassEdits, ACorruptLabelFileHalfwayLeavesEveryFileUnchanged) {
  test::TempDir dir;
  const project::Project p = paintedProject(dir);
  // b's frame 0: the fifth of seven, after old's and a's frames have been relabelled.
  const fs::path bad = fs::path(project::labelFolder(p, "b")) / "000000.png";
  const std::string bytes = test::fileBytes(bad);
  std::ofstream(bad, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 2);
  const auto before = snapshot(p);
  try {
    project::mergeClass(p, kCup, kLid);
    FAIL() << "a truncated label file was relabelled";
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find("b/000000.png"), std::string::npos) << e.what();
  }
  EXPECT_EQ(snapshot(p), before);  // no file changed, none left behind
}

TEST(ClassEdits, AFailedWriteHalfwayLeavesEveryFileUnchanged) {
  test::TempDir dir;
  const project::Project p = paintedProject(dir);
  // Where a's frame 4 (the fourth of seven) would be written first: a folder, so that writing
  // it fails (as root too).
  const fs::path blocker = fs::path(project::labelFolder(p, "a")) / ".000004.png.class-edit";
  fs::create_directories(blocker / "x");
  const auto before = snapshot(p);
  EXPECT_THROW(project::mergeClass(p, kCup, kLid), WriteError);
  EXPECT_EQ(snapshot(p), before);
  EXPECT_TRUE(fs::is_directory(blocker));
}

TEST(ClassEdits, AFailedProjectWriteAtTheEndPutsTheOldLabelFilesBack) {
  test::TempDir dir;
  const project::Project p = paintedProject(dir);
  // project.json cannot be replaced: a folder of that name (the label files are swapped in by then).
  fs::remove(project::projectManifestPath(p.folder));
  fs::create_directories(fs::path(project::projectManifestPath(p.folder)) / "x");
  const auto before = snapshot(p);
  EXPECT_THROW(project::mergeClass(p, kCup, kLid), WriteError);
  EXPECT_EQ(snapshot(p), before);
}

TEST(ClassEdits, CancellingLeavesEveryFileUnchanged) {
  test::TempDir dir;
  const project::Project p = paintedProject(dir);
  const auto before = snapshot(p);
  CancelToken cancel;
  JobControl job;
  job.cancel = &cancel;
  job.progress = [&](long d, long, const std::string&) {
    if (d == 4) cancel.cancel();
  };
  EXPECT_THROW(project::mergeClass(p, kCup, kLid, job), CancelledError);
  EXPECT_EQ(snapshot(p), before);
}

TEST(ClassEdits, UndoOfAFileThatNoLongerFitsChangesNothing) {
  test::TempDir dir;
  project::Project p = paintedProject(dir);
  const project::ClassEdit edit = project::mergeClass(p, kCup, kLid);
  p.classes = edit.after;
  project::saveLabels(p, "b", 2, cv::Mat(2, 2, CV_16UC1, cv::Scalar(kLid)));  // repainted smaller by hand
  const auto before = snapshot(p);
  EXPECT_THROW(project::applyClassEdit(p, edit, true), BadInputError);
  EXPECT_EQ(snapshot(p), before);
}

}  // namespace
}  // namespace tof
