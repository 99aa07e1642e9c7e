// The project session the workbench and tofcli share (core/project/project_session.h): adding
// recordings with unique ids, choosing one, the class table, and a class edit that runs on the
// label writer after the label writes before it and reaches the frames in memory.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/error/errors.h"
#include "core/labels/label_edit.h"
#include "core/project/class_edits.h"
#include "core/project/project_session.h"
#include "core/project/project_setup.h"
#include "core/synth/generator.h"
#include "tests/support/test_support.h"

namespace fs = std::filesystem;

namespace tof::project {
namespace {

const cv::Size kGrid(176, 144);

void writeSmallRecording(const std::string& folder) {
  synth::SynthSettings s;
  s.kind = synth::SceneKind::ObjectMix;
  s.frames = 2;
  s.seed = 5;
  synth::writeSyntheticRecording(s, folder);
}

/// Holds its writes until run().
class HeldWriter final : public LabelWriter {
 public:
  void post(std::function<void()> work, std::function<void()> done) override { held_.emplace_back(std::move(work), std::move(done)); }
  void wait() override { run(); }
  void run() {
    auto held = std::move(held_);
    held_.clear();
    for (auto& [work, done] : held) work(), done();
  }
  std::size_t size() const { return held_.size(); }

 private:
  std::vector<std::pair<std::function<void()>, std::function<void()>>> held_;
};

TEST(ProjectSession, AddingARecordingWhoseIdIsTakenGetsANewUniqueId) {
  test::TempDir dir;
  for (const char* f : {"a/scene", "b/scene", "c/scene", "old"}) writeSmallRecording(dir.str(f));
  InlineWriter writer;
  ProjectSession session(createProject(dir.str("p"), "p", classesFromNames({"background", "cup"})), writer);
  EXPECT_EQ(session.addRecording(dir.str("a/scene")), "scene");
  EXPECT_EQ(session.addRecording(dir.str("b/scene")), "scene-2");
  // A label folder left on disk keeps its id too: its labels are not someone else's.
  fs::create_directories(labelFolder(session.project(), "scene-3"));
  EXPECT_EQ(session.addRecording(dir.str("c/scene")), "scene-4");
  // The same recording again is refused, and the project is as it was.
  EXPECT_THROW(session.addRecording(dir.str("b/../b/scene")), InvalidArgumentError);
  ASSERT_EQ(session.project().recordings.size(), 3u);
  EXPECT_EQ(loadProject(dir.str("p")).recordings.size(), 3u);

  // Removed, its id stays taken while its labels are kept, and comes back with it.
  const std::string old = session.addRecording(dir.str("old"));
  cv::Mat l = session.labels().labels(old, 0, kGrid);
  l(cv::Rect(0, 0, 4, 4)).setTo(2);
  session.labels().write(old, 0, l);
  session.removeRecording(old);
  EXPECT_EQ(session.project().findRecording(old), nullptr);
  EXPECT_EQ(session.addRecording(dir.str("old")), old);
  session.labels().forgetAll();
  EXPECT_EQ(cv::countNonZero(session.labels().labels(old, 0, kGrid) == 2), 16);
  const Project onDisk = loadProject(dir.str("p"));
  std::vector<std::string> ids;
  for (const auto& r : onDisk.recordings) ids.push_back(r.id);
  EXPECT_EQ(ids, (std::vector<std::string>{"scene", "scene-2", "scene-4", "old"}));
}

TEST(ProjectSession, ChoosesARecordingOrSaysWhichThereAre) {
  test::TempDir dir;
  writeSmallRecording(dir.str("one"));
  writeSmallRecording(dir.str("two"));
  InlineWriter writer;
  ProjectSession session(createProject(dir.str("p"), "p", classesFromNames({"background", "cup"})), writer);
  EXPECT_THROW(session.recording(""), InvalidArgumentError);  // none
  session.addRecording(dir.str("one"));
  EXPECT_EQ(session.recording("").id, "one");  // the only one
  session.addRecording(dir.str("two"));
  EXPECT_EQ(session.recording("two").id, "two");
  for (const std::string& asked : {std::string(), std::string("three")}) {
    try {
      (void)session.recording(asked);
      FAIL() << "chose a recording for '" << asked << "'";
    } catch (const InvalidArgumentError& e) {
      EXPECT_NE(std::string(e.what()).find("one, two"), std::string::npos) << e.what();
    }
  }
}

TEST(ProjectSession, AClassEditRunsAfterTheWritesBeforeItAndReachesTheFramesInMemory) {
  test::TempDir dir;
  writeSmallRecording(dir.str("rec"));
  HeldWriter writer;
  ProjectSession session(createProject(dir.str("p"), "p", classesFromNames({"background", "cup", "lid"})), writer);
  const std::string id = session.addRecording(dir.str("rec"));
  ASSERT_FALSE(session.labels().openJournal().journalFailed);
  cv::Mat shown = session.labels().labels(id, 1, kGrid);  // the frame on screen shares the store's pixels
  const LabelEdit stroke = paintStroke(shown, {cv::Point(20, 20)}, 4, 2);
  ASSERT_FALSE(session.labels().journal(id, LabelEdit{1, stroke.pixels, stroke.before, stroke.after}, false, kGrid));
  session.labels().write(id, 1, shown);
  // Merge cup into lid: queued behind the write of the stroke, which it must see.
  std::vector<std::pair<ClassEdit, std::exception_ptr>> ended;
  session.runClassEdit([](const Project& p, const JobControl& job) { return tof::mergeClass(p, 2, 3, job); },
                       [&](const ClassEdit& e, std::exception_ptr x) { ended.emplace_back(e, x); });
  EXPECT_TRUE(ended.empty());
  EXPECT_EQ(writer.size(), 2u);
  writer.run();
  ASSERT_EQ(ended.size(), 1u);
  ASSERT_FALSE(ended[0].second);
  const ClassEdit& merge = ended[0].first;
  EXPECT_EQ(merge.changedPixels(), static_cast<long>(stroke.pixels.size()));
  session.project().classes = merge.after;
  EXPECT_EQ(session.labels().applyToMemory(merge, false), (std::vector<LabelStore::Key>{{id, 1}}));
  EXPECT_EQ(cv::countNonZero(shown == 3), static_cast<int>(stroke.pixels.size()));
  EXPECT_EQ(cv::countNonZero(shown == 2), 0);
  const cv::Mat onDisk = loadLabels(session.project(), id, 1, kGrid.width, kGrid.height);
  EXPECT_EQ(cv::countNonZero(onDisk != shown), 0);
  // The journal is cut back past the stroke: replaying it would bring the cup back.
  EXPECT_TRUE(readLabelJournal(labelJournalPath(session.project().folder)).edits.empty());
  EXPECT_EQ(loadProject(dir.str("p")).classes.size(), 2u);

  // A refused edit says why and changes nothing.
  ended.clear();
  session.runClassEdit([](const Project& p, const JobControl& job) { return tof::mergeClass(p, 9, 3, job); },
                       [&](const ClassEdit& e, std::exception_ptr x) { ended.emplace_back(e, x); });
  writer.run();
  ASSERT_EQ(ended.size(), 1u);
  EXPECT_TRUE(ended[0].second);
  EXPECT_EQ(cv::countNonZero(loadLabels(session.project(), id, 1, kGrid.width, kGrid.height) != shown), 0);

  // The table alone, saved.
  ClassTable t = session.project().classes;
  t.rename(3, "cover");
  session.setClasses(t);
  EXPECT_EQ(loadProject(dir.str("p")).classes, t);
}

}  // namespace
}  // namespace tof::project
