// The project session the workbench and tofcli share (core/session/project_session.h): adding
// recordings with unique ids, choosing one, the class table, a class edit that runs on the label
// writer after the label writes before it and reaches the frames in memory, and the model history
// (models added through the session are listed, named, pruned, written in order and restored).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/error/errors.h"
#include "core/labels/label_edit.h"
#include "core/project/class_edits.h"
#include "core/forest/model_file.h"
#include "core/project/project_setup.h"
#include "core/session/project_session.h"
#include "core/synth/generator.h"
#include "tests/support/test_support.h"

namespace fs = std::filesystem;

namespace tof::session {
namespace {

using project::InlineWriter;
using project::LabelStore;
using project::LabelWriter;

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
  ProjectSession session(project::createProject(dir.str("p"), "p", project::classesFromNames({"background", "cup"})), writer);
  EXPECT_EQ(session.addRecording(dir.str("a/scene")), "scene");
  EXPECT_EQ(session.addRecording(dir.str("b/scene")), "scene-2");
  // A label folder left on disk keeps its id too: its labels are not someone else's.
  fs::create_directories(project::labelFolder(session.project(), "scene-3"));
  EXPECT_EQ(session.addRecording(dir.str("c/scene")), "scene-4");
  // The same recording again is refused, and the project is as it was.
  EXPECT_THROW(session.addRecording(dir.str("b/../b/scene")), InvalidArgumentError);
  ASSERT_EQ(session.project().recordings.size(), 3u);
  EXPECT_EQ(project::loadProject(dir.str("p")).recordings.size(), 3u);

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
  const project::Project onDisk = project::loadProject(dir.str("p"));
  std::vector<std::string> ids;
  for (const auto& r : onDisk.recordings) ids.push_back(r.id);
  EXPECT_EQ(ids, (std::vector<std::string>{"scene", "scene-2", "scene-4", "old"}));
}

TEST(ProjectSession, ChoosesARecordingOrSaysWhichThereAre) {
  test::TempDir dir;
  writeSmallRecording(dir.str("one"));
  writeSmallRecording(dir.str("two"));
  InlineWriter writer;
  ProjectSession session(project::createProject(dir.str("p"), "p", project::classesFromNames({"background", "cup"})), writer);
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
      // Core names no program's options: tofcli adds its own hint (--recording).
      EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
    }
  }
}

TEST(ProjectSession, AClassEditRunsAfterTheWritesBeforeItAndReachesTheFramesInMemory) {
  test::TempDir dir;
  writeSmallRecording(dir.str("rec"));
  HeldWriter writer;
  ProjectSession session(project::createProject(dir.str("p"), "p", project::classesFromNames({"background", "cup", "lid"})), writer);
  const std::string id = session.addRecording(dir.str("rec"));
  ASSERT_FALSE(session.labels().openJournal().journalFailed);
  cv::Mat shown = session.labels().labels(id, 1, kGrid);  // the frame on screen shares the store's pixels
  const labels::LabelEdit stroke = labels::paintStroke(shown, {cv::Point(20, 20)}, 4, 2);
  ASSERT_FALSE(session.labels().journal(id, labels::LabelEdit{1, stroke.pixels, stroke.before, stroke.after}, false, kGrid));
  session.labels().write(id, 1, shown);
  // Merge cup into lid: queued behind the write of the stroke, which it must see.
  std::vector<std::pair<project::ClassEdit, std::exception_ptr>> ended;
  session.runClassEdit([](const project::Project& p, const JobControl& job) { return tof::project::mergeClass(p, 2, 3, job); },
                       [&](const project::ClassEdit& e, std::exception_ptr x) { ended.emplace_back(e, x); });
  EXPECT_TRUE(ended.empty());
  EXPECT_EQ(writer.size(), 2u);
  writer.run();
  ASSERT_EQ(ended.size(), 1u);
  ASSERT_FALSE(ended[0].second);
  const project::ClassEdit& merge = ended[0].first;
  EXPECT_EQ(merge.changedPixels(), static_cast<long>(stroke.pixels.size()));
  session.project().classes = merge.after;
  EXPECT_EQ(session.labels().applyToMemory(merge, false), (std::vector<LabelStore::Key>{{id, 1}}));
  EXPECT_EQ(cv::countNonZero(shown == 3), static_cast<int>(stroke.pixels.size()));
  EXPECT_EQ(cv::countNonZero(shown == 2), 0);
  const cv::Mat onDisk = project::loadLabels(session.project(), id, 1, kGrid.width, kGrid.height);
  EXPECT_EQ(cv::countNonZero(onDisk != shown), 0);
  // The journal is cut back past the stroke: replaying it would bring the cup back.
  EXPECT_TRUE(labels::readLabelJournal(labels::labelJournalPath(session.project().folder)).edits.empty());
  EXPECT_EQ(project::loadProject(dir.str("p")).classes.size(), 2u);

  // A refused edit says why and changes nothing.
  ended.clear();
  session.runClassEdit([](const project::Project& p, const JobControl& job) { return tof::project::mergeClass(p, 9, 3, job); },
                       [&](const project::ClassEdit& e, std::exception_ptr x) { ended.emplace_back(e, x); });
  writer.run();
  ASSERT_EQ(ended.size(), 1u);
  EXPECT_TRUE(ended[0].second);
  EXPECT_EQ(cv::countNonZero(project::loadLabels(session.project(), id, 1, kGrid.width, kGrid.height) != shown), 0);

  // The table alone, saved.
  labels::ClassTable t = session.project().classes;
  t.rename(3, "cover");
  session.setClasses(t);
  EXPECT_EQ(project::loadProject(dir.str("p")).classes, t);
}

constexpr std::int64_t kT0 = 1798060503042;  // 2026-12-23 21:15:03.042 UTC

/// A one-stump forest over the project's classes (1 background, 2 cup), trained on `pixels` pixels.
std::shared_ptr<const forest::PixelModel> stumpModel(long pixels) {
  auto m = std::make_shared<forest::PixelModel>();
  m->spec = features::presetSpec("texture-0.1");
  m->classes = project::classesFromNames({"background", "cup"});
  m->functions.resize(1);
  forest::Tree stump;
  stump.nodes = {forest::Node{0, 0.5f, 1, 2, -1}, forest::Node{-1, 0, -1, -1, 0}, forest::Node{-1, 0, -1, -1, 1}};
  stump.leaves = {{1, 0}, {0, 1}};
  m->forest = forest::RandomForest::fromTrees(2, 1, {stump});
  m->provenance.createdUtc = "2026-12-23T21:15:03Z";
  m->provenance.dataDigest = "xxh3:0000000000000000";
  m->provenance.trainingPixels = pixels;
  return m;
}

std::vector<std::string> modelFiles(const std::string& project) {
  std::vector<std::string> names;
  for (const auto& f : test::listFiles(fs::path(project) / "models")) names.push_back(f);
  return names;
}

TEST(ProjectSession, ModelsAddedThroughTheSessionAreListedNamedPrunedWrittenInOrderAndRestored) {
  test::TempDir dir;
  writeSmallRecording(dir.str("rec"));
  HeldWriter writer;
  const std::string folder = dir.str("p");
  std::vector<std::string> names;
  {
    ProjectSession session(project::createProject(folder, "p", project::classesFromNames({"background", "cup"})), writer);
    const std::string id = session.addRecording(dir.str("rec"));
    EXPECT_TRUE(session.models().empty());  // no models/ folder yet
    // A stroke, then a Train model and eleven of Live mode's, one a second.
    cv::Mat l = session.labels().labels(id, 0, kGrid);
    l(cv::Rect(0, 0, 8, 8)).setTo(2);
    session.labels().write(id, 0, l);
    std::vector<std::exception_ptr> kept;
    auto done = [&](std::exception_ptr e) { kept.push_back(e); };
    EXPECT_EQ(session.addModel(stumpModel(100), 812.0, false, "tofworkbench 9.9.9", done, kT0), 0);
    for (int i = 1; i <= 11; ++i) EXPECT_EQ(session.addModel(stumpModel(100 + i), 50.0 + i, true, {}, done, kT0 + 1000 * i), std::min(i, 10));
    // Listed at once, the oldest live one already pruned from the list; nothing on disk until
    // the writer runs, the label write first.
    ASSERT_EQ(session.models().size(), 11);
    EXPECT_EQ(session.models().entry(0).name, "20261223-211503-042");
    EXPECT_FALSE(session.models().entry(0).live);
    EXPECT_EQ(session.models().entry(1).name, "20261223-211505-042-live");  // 211504's went: ten live ones stay
    EXPECT_EQ(session.models().entries().back().name, "20261223-211514-042-live");
    EXPECT_TRUE(session.models().entries().back().live);
    EXPECT_DOUBLE_EQ(session.models().entry(0).trainMs, 812.0);
    EXPECT_EQ(writer.size(), 13u);
    EXPECT_FALSE(fs::exists(fs::path(folder) / "models"));
    writer.run();
    ASSERT_EQ(kept.size(), 12u);
    for (const auto& e : kept) EXPECT_FALSE(e);
    for (const auto& e : session.models().entries()) names.push_back(e.name + ".tofforest");
    EXPECT_EQ(modelFiles(folder), names);  // the pruned file removed after its successor was written
    EXPECT_EQ(forest::readPixelModel(session.models().entry(0).file).provenance.software, "tofworkbench 9.9.9");
    EXPECT_EQ(cv::countNonZero(project::loadLabels(session.project(), id, 0, kGrid.width, kGrid.height) == 2), 64);
  }
  // Opened again: the same list, oldest first, no model read until one is restored.
  ProjectSession again(project::loadProject(folder), writer);
  ASSERT_EQ(again.models().size(), 11);
  std::vector<std::string> listed;
  for (const auto& e : again.models().entries()) {
    listed.push_back(e.name + ".tofforest");
    EXPECT_EQ(e.model, nullptr);
  }
  EXPECT_EQ(listed, names);
  EXPECT_EQ(again.models().entry(3).trainedMs, kT0 + 4000);
  const auto restored = again.models().model(3);
  ASSERT_NE(restored, nullptr);
  EXPECT_EQ(restored->provenance.trainingPixels, 104);
  EXPECT_EQ(restored->classes, again.project().classes);
  // Another live model drops the oldest live file of the earlier session.
  std::exception_ptr problem;
  again.addModel(stumpModel(200), 10.0, true, {}, [&](std::exception_ptr e) { problem = e; }, kT0 + 100000);
  writer.run();
  EXPECT_FALSE(problem);
  EXPECT_FALSE(fs::exists(fs::path(folder) / "models" / names[1]));
  EXPECT_EQ(again.models().size(), 11);
  EXPECT_EQ(modelFiles(folder).size(), 11u);
}

TEST(ProjectSession, AModelThatCannotBeWrittenSaysWhichFile) {
  test::TempDir dir;
  InlineWriter writer;
  const std::string folder = dir.str("p");
  ProjectSession session(project::createProject(folder, "p", project::classesFromNames({"background", "cup"})), writer);
  { std::ofstream(fs::path(folder) / "models") << "not a folder"; }  // models/ cannot be made
  std::exception_ptr problem;
  bool ended = false;
  session.addModel(stumpModel(100), 5.0, false, {}, [&](std::exception_ptr e) { problem = e, ended = true; }, kT0);
  ASSERT_TRUE(ended);
  ASSERT_TRUE(problem);
  try {
    std::rethrow_exception(problem);
  } catch (const WriteError& e) {
    EXPECT_NE(std::string(e.what()).find("models"), std::string::npos) << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a WriteError: " << e.what();
  }
  EXPECT_TRUE(fs::is_regular_file(fs::path(folder) / "models"));  // left as it was
}

}  // namespace
}  // namespace tof::session
