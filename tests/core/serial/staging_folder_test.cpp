// Staging folders (core/serial/staging_folder.h): the folder a killed writer left is removed by
// the next writer to the same target, a running writer's folder never is, and a target that a
// writer killed between its two renames had moved aside is put back.
#include "core/serial/staging_folder.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/io/recording.h"
#include "core/project/project.h"
#include "core/project/project_setup.h"
#include "core/synth/generator.h"
#include "tests/support/test_support.h"

namespace tof {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> names(const fs::path& folder) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(folder)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

void touch(const fs::path& file) { std::ofstream(file) << "x"; }

TEST(StagingFolder, GoesWithItsWriterUnlessKept) {
  test::TempDir dir;
  const fs::path target = dir.path() / "rec";
  fs::path made;
  {
    serial::StagingFolder staging(target);
    made = staging.path();
    EXPECT_EQ(made.parent_path(), dir.path());
    EXPECT_EQ(made.filename().string().rfind(".rec.partial-", 0), 0u) << made;
    touch(made / "frame.png");
    ASSERT_EQ(names(dir.path()).size(), 2u) << "the folder and its lock file";
  }
  EXPECT_TRUE(names(dir.path()).empty()) << "a writer that did not finish leaves nothing";
  {
    serial::StagingFolder staging(target);
    touch(staging.path() / "frame.png");
    fs::rename(staging.path(), target);
    staging.keep();
  }
  EXPECT_EQ(names(dir.path()), std::vector<std::string>{"rec"});
  EXPECT_TRUE(fs::exists(target / "frame.png"));
}

TEST(StagingFolder, ARunningWritersFolderIsLeftAndAKilledOnesIsRemoved) {
  // A real writer in another process, killed with SIGKILL: its lock goes with it.
  test::TempDir dir;
  const fs::path target = dir.path() / "rec";
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {  // never returns into the test runner: a failure ends the child
    try {
      serial::StagingFolder staging(target);
      touch(staging.path() / "frame.png");
      const char said = 'r';
      (void)!::write(ready[1], &said, 1);
      for (;;) ::pause();
    } catch (...) {
      ::_exit(1);
    }
  }
  ::close(ready[1]);
  struct KillOnExit {  // a failed assertion below must not leave the writer paused forever
    pid_t pid;
    ~KillOnExit() {
      if (pid > 0 && ::kill(pid, SIGKILL) == 0) ::waitpid(pid, nullptr, 0);
    }
  } guard{child};
  char said = 0;
  ASSERT_EQ(::read(ready[0], &said, 1), 1) << "the writer did not start";
  ::close(ready[0]);
  EXPECT_EQ(serial::removeAbandonedStaging(target), 0);
  EXPECT_EQ(serial::removeAbandonedStagingIn(dir.path()), 0);
  EXPECT_EQ(names(dir.path()).size(), 2u) << "a running writer's folder and lock stay";
  ::kill(child, SIGKILL);
  ::waitpid(child, nullptr, 0);
  guard.pid = 0;
  EXPECT_EQ(names(dir.path()).size(), 2u) << "a killed writer leaves its folder";
  EXPECT_EQ(serial::removeAbandonedStaging(target), 1);
  EXPECT_TRUE(names(dir.path()).empty());
}

TEST(StagingFolder, WhatKilledWritersLeftIsRemovedAndAMovedAsideTargetPutBack) {
  test::TempDir dir;
  const fs::path d = dir.path();
  // A staging folder whose lock nobody holds, one without a lock (an older version's), a lock
  // file alone, and a staging folder of another target.
  fs::create_directory(d / ".rec.partial-1a");
  touch(d / ".rec.partial-1a" / "frame.png");
  touch(d / ".rec.partial-1a.lock");
  fs::create_directory(d / ".rec.partial-77");
  touch(d / ".rec.partial-9.lock");
  fs::create_directory(d / ".other.partial-5");
  fs::create_directory(d / ".rec.partial-");  // no tag: not a staging folder's name
  fs::create_directory(d / "rec");
  EXPECT_EQ(serial::removeAbandonedStaging(d / "rec"), 2);
  EXPECT_EQ(names(d), (std::vector<std::string>{".other.partial-5", ".rec.partial-", "rec"}));

  // Killed between moving the old recording aside and moving the new one in: no `rec`, the old
  // one in `.rec.partial-2b.old`. It comes back, and the new one's staging folder goes.
  fs::remove_all(d / "rec");
  fs::create_directory(d / ".rec.partial-2b.old");
  touch(d / ".rec.partial-2b.old" / "recording.json");
  fs::create_directory(d / ".rec.partial-2b");
  EXPECT_EQ(serial::removeAbandonedStagingIn(d), 2) << "the moved-aside recording and the other target's folder";
  EXPECT_EQ(names(d), (std::vector<std::string>{".rec.partial-", "rec"}));
  EXPECT_TRUE(fs::exists(d / "rec" / "recording.json")) << "the old recording is back in its place";

  // With a recording in place, a moved-aside one is the old one left over: it goes.
  fs::create_directory(d / ".rec.partial-3c.old");
  EXPECT_EQ(serial::removeAbandonedStaging(d / "rec"), 1);
  EXPECT_EQ(names(d), (std::vector<std::string>{".rec.partial-", "rec"}));
}

TEST(StagingFolder, OpeningAProjectRemovesWhatKilledImportsLeftInItsRecordings) {
  test::TempDir dir;
  const project::Project p = project::createProject(dir.str("project"), "p", {});
  const fs::path recordings = fs::path(p.folder) / "recordings";
  fs::create_directories(recordings / ".kinect.partial-4d" / "depth");
  touch(recordings / ".kinect.partial-4d" / "depth" / "00000.png");
  touch(recordings / ".kinect.partial-4d.lock");
  project::loadProject(p.folder);
  EXPECT_TRUE(names(recordings).empty());
}

TEST(StagingFolder, ARecordingWriterRemovesWhatKilledWritersToItsFolderLeft) {
  test::TempDir dir;
  const fs::path d = dir.path();
  fs::create_directories(d / ".rec.partial-5e" / "depth");
  touch(d / ".rec.partial-5e.lock");
  synth::SynthSettings s;
  s.frames = 2;
  synth::writeSyntheticRecording(s, (d / "rec").string());
  EXPECT_EQ(names(d), std::vector<std::string>{"rec"});
  EXPECT_EQ(io::RecordingReader((d / "rec").string()).frameCount(), 2);
}

}  // namespace
}  // namespace tof
