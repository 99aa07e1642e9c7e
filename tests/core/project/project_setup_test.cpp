// Projects a user makes: new projects, class presets, adding, removing and relocating
// recordings, recordings that moved, two projects sharing a recording, Save As.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>

#include "core/error/errors.h"
#include "core/project/project.h"
#include "core/project/project_setup.h"
#include "core/synth/generator.h"
#include "core/synth/objects.h"
#include "tests/support/test_support.h"

namespace fs = std::filesystem;

namespace tof {
namespace {

void writeSmallRecording(const std::string& folder, int frames = 3) {
  synth::SynthSettings s;
  s.kind = synth::SceneKind::ObjectMix;
  s.frames = frames;
  s.seed = 5;
  synth::writeSyntheticRecording(s, folder);
}

cv::Mat someLabels(std::uint16_t cls) {
  cv::Mat l(144, 176, CV_16UC1, cv::Scalar(0));
  l(cv::Rect(10, 10, 20, 20)).setTo(cls);
  return l;
}

TEST(ProjectSetup, NewProjectHoldsTheChosenClassesAndNothingElse) {
  test::TempDir dir;
  const project::Project p = project::createProject(dir.str("mine"), "", project::classPreset("seed"));
  EXPECT_EQ(p.name, "mine");
  EXPECT_EQ(p.classes.size(), 8u);
  // The preset lives in labels (project does not include synth), the same table the synthetic
  // world and the demo project label with.
  EXPECT_EQ(p.classes, synth::tabletopClasses());
  ASSERT_TRUE(p.classes.idOf("background"));
  ASSERT_TRUE(p.classes.idOf("stapler"));
  const project::Project back = project::loadProject(dir.str("mine"));
  EXPECT_EQ(back.classes, p.classes);
  EXPECT_TRUE(back.recordings.empty());
  EXPECT_EQ(test::listFiles(dir.str("mine")), std::vector<std::string>{"project.json"});
  EXPECT_TRUE(std::filesystem::is_directory(dir.path() / "mine" / "recordings"));  // where imports go

  EXPECT_TRUE(project::createProject(dir.str("empty"), "Empty one", project::classPreset("empty")).classes.empty());
  EXPECT_EQ(project::loadProject(dir.str("empty")).name, "Empty one");

  const labels::ClassTable named = project::classesFromNames({"background", " cup ", "lid"});
  ASSERT_EQ(named.size(), 3u);
  EXPECT_EQ(named.classes()[1].name, "cup");
  EXPECT_EQ(named.classes()[1].id, 2);
  EXPECT_FALSE(named.classes()[0].colour == named.classes()[1].colour);
  EXPECT_THROW(project::classesFromNames({"a", "a"}), InvalidArgumentError);
  EXPECT_THROW(project::classesFromNames({"a", " "}), InvalidArgumentError);
  EXPECT_THROW(project::classPreset("nyu40"), InvalidArgumentError);
}

TEST(ProjectSetup, NewProjectRefusesFoldersThatHoldSomethingBeforeWriting) {
  test::TempDir dir;
  project::createProject(dir.str("p"), "p", {});
  const std::string before = test::fileBytes(dir.path() / "p" / "project.json");
  try {
    project::createProject(dir.str("p"), "other", project::classPreset("seed"));
    FAIL() << "a folder holding a project was overwritten";
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("already holds a project"), std::string::npos) << e.what();
  }
  EXPECT_EQ(test::fileBytes(dir.path() / "p" / "project.json"), before);

  fs::create_directories(dir.path() / "busy");
  std::ofstream(dir.path() / "busy" / "notes.txt") << "mine";
  EXPECT_NE(project::whyNoNewProject(dir.str("busy")).find("not empty"), std::string::npos);
  EXPECT_THROW(project::createProject(dir.str("busy"), "", {}), InvalidArgumentError);
  EXPECT_EQ(test::listFiles(dir.path() / "busy"), std::vector<std::string>{"notes.txt"});

  writeSmallRecording(dir.str("rec"), 1);
  EXPECT_NE(project::whyNoNewProject(dir.str("rec")).find("is a recording"), std::string::npos);
  EXPECT_NE(project::whyNoNewProject(dir.str("busy/notes.txt")).find("is a file"), std::string::npos);
  // /proc refuses new folders, even to root (access() lets root pass there, so the refusal may
  // come from the write itself: still an error, still nothing written).
  EXPECT_THROW(project::createProject("/proc/tofworkbench-project", "", {}), Error);
  EXPECT_TRUE(project::whyNoNewProject(dir.str("new/deeper")).empty());
}

// A folder the user cannot write (a read-only disk, another user's folder): refused with the
// reason before anything is written. Root ignores folder permissions, so under root the check runs
// in a child process that has become "nobody" first.
TEST(ProjectSetup, FolderThatCannotBeWrittenIsRefusedBeforeWriting) {
  test::TempDir dir;
  const fs::path ro = dir.path() / "ro";
  fs::create_directories(ro);
  fs::permissions(dir.path(), fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec | fs::perms::others_read |
                                  fs::perms::others_exec);
  fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read | fs::perms::group_exec |
                          fs::perms::others_read | fs::perms::others_exec);
  const auto attempt = [&] {
    if (::geteuid() == 0 && (::setgid(65534) != 0 || ::setuid(65534) != 0)) std::_Exit(3);
    if (project::whyNoNewProject((ro / "p").string()).find("is not writable") == std::string::npos) std::_Exit(1);
    try {
      project::createProject((ro / "p").string(), "", project::classPreset("seed"));
      std::_Exit(1);
    } catch (const InvalidArgumentError&) {
    }
    std::_Exit(fs::exists(ro / "p") ? 2 : 0);
  };
  EXPECT_EXIT(attempt(), ::testing::ExitedWithCode(0), "");
  fs::permissions(ro, fs::perms::owner_all);
  EXPECT_TRUE(fs::is_empty(ro));
}

TEST(ProjectSetup, RecordingsGetUniqueIdsAndRelativePathsInsideTheProject) {
  test::TempDir dir;
  project::Project p = project::createProject(dir.str("p"), "", project::classPreset("seed"));
  writeSmallRecording(dir.str("p/recordings/scene"));
  writeSmallRecording(dir.str("elsewhere/scene"));
  EXPECT_EQ(project::addRecording(p, dir.str("p/recordings/scene")), "scene");
  EXPECT_EQ(project::addRecording(p, dir.str("elsewhere/scene")), "scene-2");
  const project::Project back = project::loadProject(p.folder);
  ASSERT_EQ(back.recordings.size(), 2u);
  EXPECT_EQ(back.recordings[0].path, "recordings/scene");
  EXPECT_TRUE(fs::path(back.recordings[1].path).is_absolute()) << back.recordings[1].path;
  // The same recording again, under another spelling of its path: refused, nothing changed.
  const std::string manifest = test::fileBytes(dir.path() / "p" / "project.json");
  EXPECT_THROW(project::addRecording(p, dir.str("elsewhere/../elsewhere/scene/")), InvalidArgumentError);
  EXPECT_EQ(test::fileBytes(dir.path() / "p" / "project.json"), manifest);
  // Not a recording: the reader's message names the file.
  fs::create_directories(dir.path() / "nothing");
  try {
    project::addRecording(p, dir.str("nothing"));
    FAIL();
  } catch (const FileNotFoundError& e) {
    EXPECT_NE(std::string(e.what()).find("recording.json"), std::string::npos) << e.what();
  }
  EXPECT_EQ(test::fileBytes(dir.path() / "p" / "project.json"), manifest);
}

// Ids are ASCII ([A-Za-z0-9_.-]): a folder named in German, Polish or French gets its letters
// without their marks, not one '_' per UTF-8 byte ("Azure Kinect ü" was "Azure_Kinect___").
TEST(ProjectSetup, RecordingIdsSpellLatinLettersWithMarksInAscii) {
  test::TempDir dir;
  project::Project p = project::createProject(dir.str("p"), "", project::classPreset("seed"));
  const std::pair<const char*, const char*> cases[] = {
      {"Messungen Küche", "Messungen_Kuche"},
      {"Straße Łódź Œuvre ĳs", "Strasse_Lodz_OEuvre_ijs"},
      {"Café 台所 2", "Cafe____2"},  // each CJK character one '_', as each space
      {"naïve×2", "naive_2"},         // a sign among the Latin-1 letters: '_'
  };
  for (const auto& [folder, expected] : cases) {
    writeSmallRecording(dir.str(folder), 1);
    EXPECT_EQ(project::addRecording(p, dir.str(folder)), expected) << folder;
  }
}

// A folder whose name is not UTF-8 (Latin-1 "München" unpacked from an old archive) cannot be
// stored in project.json, which is UTF-8: refused naming the path and the byte, the manifest as
// it was (it used to stop on the JSON library's "invalid UTF-8 byte" from inside the save).
TEST(ProjectSetup, AFolderNamedInLatin1IsRefusedNamingTheByteAndTheManifestIsKept) {
  test::TempDir dir;
  project::Project p = project::createProject(dir.str("p"), "", project::classPreset("seed"));
  writeSmallRecording(dir.str("M\xfcnchen"), 1);
  const std::string manifest = test::fileBytes(dir.path() / "p" / "project.json");
  try {
    project::addRecording(p, dir.str("M\xfcnchen"));
    FAIL() << "added";
  } catch (const InvalidArgumentError& e) {
    const std::string what = e.what();
    for (const char* needle : {"M\xfcnchen: its path is not UTF-8 text (byte 0xFC)", "convmv"})
      EXPECT_NE(what.find(needle), std::string::npos) << needle << " not in: " << what;
  }
  EXPECT_EQ(test::fileBytes(dir.path() / "p" / "project.json"), manifest);
  EXPECT_TRUE(p.recordings.empty());
  // A project inside a Latin-1 folder stores its own recordings' paths relative, in UTF-8: those
  // are added.
  project::Project inner = project::createProject(dir.str("Projekte M\xfcnchen/q"), "", project::classPreset("seed"));
  writeSmallRecording(dir.str("Projekte M\xfcnchen/q/recordings/scene"), 1);
  EXPECT_EQ(project::addRecording(inner, dir.str("Projekte M\xfcnchen/q/recordings/scene")), "scene");
  EXPECT_EQ(project::loadProject(inner.folder).recordings.at(0).path, "recordings/scene");
}

TEST(ProjectSetup, RemovedRecordingKeepsItsLabelsAndGetsThemBackWhenAddedAgain) {
  test::TempDir dir;
  project::Project p = project::createProject(dir.str("p"), "", project::classPreset("seed"));
  writeSmallRecording(dir.str("rec"));
  const std::string id = project::addRecording(p, dir.str("rec"));
  project::saveLabels(p, id, 1, someLabels(3));
  project::removeRecording(p, id);
  EXPECT_TRUE(p.recordings.empty());
  EXPECT_TRUE(fs::exists(dir.path() / "p" / "labels" / id / "000001.png"));
  EXPECT_THROW(project::removeRecording(p, id), InvalidArgumentError);

  // Another recording with the same folder name must not inherit those labels.
  writeSmallRecording(dir.str("other/rec"));
  const std::string otherId = project::addRecording(p, dir.str("other/rec"));
  EXPECT_NE(otherId, id);
  EXPECT_FALSE(project::hasLabels(p, otherId, 1));

  EXPECT_EQ(project::addRecording(p, dir.str("rec")), id);
  const project::Project back = project::loadProject(p.folder);
  EXPECT_TRUE(back.removedRecordings.empty());
  EXPECT_EQ(cv::countNonZero(project::loadLabels(back, id, 1, 176, 144) != someLabels(3)), 0);
}

TEST(ProjectSetup, RecordingThatMovedIsReportedAndCanBeRelocated) {
  test::TempDir dir;
  project::Project p = project::createProject(dir.str("p"), "", project::classPreset("seed"));
  writeSmallRecording(dir.str("rec"), 3);
  const std::string id = project::addRecording(p, dir.str("rec"));
  project::saveLabels(p, id, 2, someLabels(4));
  fs::rename(dir.path() / "rec", dir.path() / "moved");

  const auto status = project::recordingStatus(project::loadProject(p.folder));
  ASSERT_EQ(status.size(), 1u);
  EXPECT_FALSE(status[0].found);
  EXPECT_NE(status[0].problem.find("moved"), std::string::npos) << status[0].problem;
  EXPECT_EQ(status[0].labelledFrames, 1);

  // A recording too short for the labels painted is refused.
  writeSmallRecording(dir.str("short"), 2);
  EXPECT_THROW(project::relocateRecording(p, id, dir.str("short")), InvalidArgumentError);
  project::relocateRecording(p, id, dir.str("moved"));
  const auto after = project::recordingStatus(project::loadProject(p.folder));
  EXPECT_TRUE(after[0].found);
  EXPECT_EQ(after[0].frames, 3);
  EXPECT_EQ(after[0].width, 176);
}

TEST(ProjectSetup, TwoProjectsSharingARecordingKeepTheirOwnLabels) {
  test::TempDir dir;
  writeSmallRecording(dir.str("shared"));
  project::Project a = project::createProject(dir.str("a"), "", project::classPreset("seed"));
  project::Project b = project::createProject(dir.str("b"), "", project::classPreset("seed"));
  const std::string ida = project::addRecording(a, dir.str("shared")), idb = project::addRecording(b, dir.str("shared"));
  project::saveLabels(a, ida, 0, someLabels(2));
  project::saveLabels(b, idb, 0, someLabels(5));
  EXPECT_EQ(project::loadLabels(project::loadProject(a.folder), ida, 0, 176, 144).at<std::uint16_t>(15, 15), 2);
  EXPECT_EQ(project::loadLabels(project::loadProject(b.folder), idb, 0, 176, 144).at<std::uint16_t>(15, 15), 5);
  project::removeRecording(a, ida);
  EXPECT_TRUE(fs::exists(dir.path() / "shared" / "recording.json"));
  EXPECT_EQ(project::loadProject(b.folder).recordings.size(), 1u);
}

TEST(ProjectSetup, SaveAsCopiesLabelsModelsAndInnerRecordingsAtomically) {
  test::TempDir dir;
  project::Project p = project::createProject(dir.str("p"), "first", project::classPreset("seed"));
  writeSmallRecording(dir.str("p/recordings/inner"));
  writeSmallRecording(dir.str("outer"));
  const std::string inner = project::addRecording(p, dir.str("p/recordings/inner"));
  const std::string outer = project::addRecording(p, dir.str("outer"));
  project::saveLabels(p, inner, 0, someLabels(2));
  fs::create_directories(dir.path() / "p" / "models");
  std::ofstream(dir.path() / "p" / "models" / "m.tofforest") << "model";

  const project::Project copy = project::saveProjectAs(p, dir.str("copy"), "second");
  EXPECT_EQ(copy.name, "second");
  const project::Project back = project::loadProject(dir.str("copy"));
  EXPECT_EQ(back.recordings[0].path, "recordings/inner");
  EXPECT_EQ(fs::path(back.recordingPath(back.recordings[1])), fs::canonical(dir.path() / "outer"));
  EXPECT_TRUE(fs::exists(dir.path() / "copy" / "recordings" / "inner" / "recording.json"));
  EXPECT_TRUE(fs::exists(dir.path() / "copy" / "models" / "m.tofforest"));
  EXPECT_EQ(cv::countNonZero(project::loadLabels(back, inner, 0, 176, 144) != someLabels(2)), 0);
  for (const auto& s : project::recordingStatus(back)) EXPECT_TRUE(s.found) << s.problem;
  (void)outer;

  // Into a folder that is not empty, or inside itself: refused, nothing written.
  EXPECT_THROW(project::saveProjectAs(p, dir.str("copy"), ""), InvalidArgumentError);
  EXPECT_THROW(project::saveProjectAs(p, dir.str("p/labels/copy"), ""), InvalidArgumentError);
  EXPECT_FALSE(fs::exists(dir.path() / "p" / "labels" / "copy"));
  // Nothing half-written beside the target after a success either.
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename().string().find(".copy.partial"), std::string::npos) << e.path();
}

TEST(ProjectSetup, ManifestWithARemovedRecordingTwiceIsRefused) {
  test::TempDir dir;
  fs::create_directories(dir.path() / "p");
  std::ofstream(dir.path() / "p" / "project.json")
      << R"({"format": "tofworkbench.project", "version": 1, "recordings": [{"id": "a", "path": "a"}],
            "removed_recordings": [{"id": "a", "path": "b"}]})";
  try {
    project::loadProject(dir.str("p"));
    FAIL();
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find("appears twice"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tof
