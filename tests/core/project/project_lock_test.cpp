// The project lock (core/project/project_lock.h): a second program on the same project is told
// who has it (program, pid, host) and writes nothing; a holder that was SIGKILLed blocks nobody;
// a read-only project folder gets no lock and says why.
#include "core/project/project_lock.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <climits>
#include <fstream>

#include "core/project/project.h"
#include "core/project/project_setup.h"
#include "tests/support/read_only_folder.h"
#include "tests/support/test_support.h"

namespace fs = std::filesystem;

namespace tof {
namespace {

std::string thisHost() {
  char name[HOST_NAME_MAX + 1] = {};
  ::gethostname(name, sizeof name - 1);
  return name;
}

/// A child process that takes the lock of `folder` as `program`, says so through a pipe and
/// waits to be killed. Returns its pid once it holds the lock (or -1).
pid_t holdInAChild(const std::string& folder, const std::string& program) {
  int fds[2];
  if (::pipe(fds) != 0) return -1;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    project::ProjectLock lock(folder, program);
    const char said = lock.held() ? 'y' : 'n';
    (void)!::write(fds[1], &said, 1);
    for (;;) ::pause();
  }
  ::close(fds[1]);
  char said = 0;
  const bool held = ::read(fds[0], &said, 1) == 1 && said == 'y';
  ::close(fds[0]);
  if (!held && pid > 0) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    return -1;
  }
  return pid;
}

class ProjectLockTest : public ::testing::Test {
 protected:
  void SetUp() override { project_ = project::createProject(dir_.str("project with space ä"), "p", project::classPreset("seed")); }
  test::TempDir dir_;
  project::Project project_;
};

TEST_F(ProjectLockTest, ASecondProcessIsToldWhoHoldsItAndAKilledHolderBlocksNobody) {
  const std::string folder = project_.folder;
  const std::string manifestBefore = test::fileBytes(project::projectManifestPath(folder));
  const pid_t holder = holdInAChild(folder, "tofworkbench");
  ASSERT_GT(holder, 0);

  project::ProjectLock second(folder, "tofcli project add");
  EXPECT_EQ(second.outcome(), project::ProjectLock::Outcome::InUse);
  EXPECT_EQ(second.holder().pid, holder);
  EXPECT_EQ(second.holder().host, thisHost());
  EXPECT_EQ(second.holder().program, "tofworkbench");
  EXPECT_FALSE(second.holder().sinceUtc.empty());
  try {
    (void)project::lockProjectForWriting(folder, "tofcli project add");
    ADD_FAILURE() << "a held project was locked again";
  } catch (const project::ProjectInUseError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(folder), std::string::npos) << m;
    EXPECT_NE(m.find("tofworkbench (pid " + std::to_string(holder) + " on host " + thisHost()), std::string::npos) << m;
    EXPECT_NE(m.find("close it there first"), std::string::npos) << m;
    EXPECT_EQ(e.holder().pid, holder);
  }
  EXPECT_EQ(test::fileBytes(project::projectManifestPath(folder)), manifestBefore);

  // Killed without letting go: its name stays in the file, the lock does not.
  ASSERT_EQ(::kill(holder, SIGKILL), 0);
  ASSERT_EQ(::waitpid(holder, nullptr, 0), holder);
  EXPECT_NE(test::fileBytes(project::projectLockPath(folder)).find(std::to_string(holder)), std::string::npos);
  {
    const auto taken = project::lockProjectForWriting(folder, "tofcli project add");
    ASSERT_TRUE(taken->held());
    EXPECT_EQ(taken->previous().pid, holder);  // taken over from the killed holder
    EXPECT_EQ(taken->holder().pid, ::getpid());
    // And held now against the next one, with this process's name in the file.
    project::ProjectLock third(folder, "tofworkbench");
    EXPECT_EQ(third.outcome(), project::ProjectLock::Outcome::InUse);
    EXPECT_EQ(third.holder().pid, ::getpid());
    EXPECT_EQ(third.holder().program, "tofcli project add");
  }
  // Let go properly: the file names nobody, the next holder took over from nobody.
  EXPECT_TRUE(test::fileBytes(project::projectLockPath(folder)).empty());
  project::ProjectLock fourth(folder, "tofworkbench");
  EXPECT_TRUE(fourth.held());
  EXPECT_FALSE(fourth.previous().known());
}

TEST_F(ProjectLockTest, ALockFileThatIsNotOursIsTakenAndRewritten) {
  std::ofstream(project::projectLockPath(project_.folder)) << "{\"pid\": \"not a number\"";
  {
    project::ProjectLock lock(project_.folder, "tofworkbench");
    ASSERT_TRUE(lock.held());
    EXPECT_FALSE(lock.previous().known());
    EXPECT_NE(test::fileBytes(project::projectLockPath(project_.folder)).find("\"pid\":" + std::to_string(::getpid())), std::string::npos);
  }
  // Garbage while it is held: the holder is "another program", still refused.
  const pid_t holder = holdInAChild(project_.folder, "tofworkbench");
  ASSERT_GT(holder, 0);
  std::ofstream(project::projectLockPath(project_.folder)) << "garbage";
  project::ProjectLock lock(project_.folder, "tofcli project remove");
  EXPECT_EQ(lock.outcome(), project::ProjectLock::Outcome::InUse);
  EXPECT_EQ(lock.holder().text(), "another program");
  ::kill(holder, SIGKILL);
  ::waitpid(holder, nullptr, 0);
}

TEST_F(ProjectLockTest, AReadOnlyProjectFolderGetsNoLockSaysWhyAndWritesNothing) {
  const auto before = test::listFiles(project_.folder);
  test::ReadOnlyFolder ro(project_.folder);
  if (!ro.ok()) GTEST_SKIP() << ro.why();
  project::ProjectLock lock(project_.folder, "tofworkbench");
  EXPECT_EQ(lock.outcome(), project::ProjectLock::Outcome::ReadOnly);
  EXPECT_FALSE(lock.held());
  EXPECT_TRUE(lock.problem() == "Read-only file system" || lock.problem() == "Permission denied") << lock.problem();
  // A command writing to it: no lock to take, no refusal; its write then fails naming the file.
  EXPECT_FALSE(project::lockProjectForWriting(project_.folder, "tofcli project add")->held());
  project::Project p = project::loadProject(project_.folder);  // reading works
  p.name = "renamed";
  try {
    project::saveProject(p);
    ADD_FAILURE() << "wrote into a read-only folder";
  } catch (const WriteError& e) {
    EXPECT_NE(std::string(e.what()).find(project_.folder), std::string::npos) << e.what();
  }
  EXPECT_EQ(test::listFiles(project_.folder), before);
}

}  // namespace
}  // namespace tof
