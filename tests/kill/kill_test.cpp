// Kill tests (issue 21 item 2): a writer (kill_writer) paints into a project through the label
// journal, saves rigs, exports models or imports a recording without end; it is SIGKILLed at
// seeded random moments, and after each kill what a user would open next is checked: the
// project opens through the workbench's recovery (recoverLabelJournal), every edit the writer
// had finished is in the label files, every label file decodes, project.json parses; a rig, model
// or recording is the one before or the new one, whole, never half of one.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>
#include <sstream>
#include <thread>

#include <opencv2/core.hpp>

#include "core/camera/rig.h"
#include "core/error/errors.h"
#include "core/forest/model_card.h"
#include "core/forest/model_file.h"
#include "core/forest/model_history.h"
#include "core/io/image_io.h"
#include "core/io/recording.h"
#include "core/labels/label_journal.h"
#include "core/project/label_recovery.h"
#include "core/project/project.h"
#include "core/project/project_setup.h"
#include "core/serial/atomic_file.h"
#include "tests/kill/kill_support.h"
#include "tests/support/test_support.h"

namespace tof {
namespace {
namespace fs = std::filesystem;

std::int64_t nowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

/// One run of the writer: started, killed, and everything it said.
struct WriterRun {
  std::vector<std::string> lines;
  std::int64_t killMs = 0;
  bool ready = false;
  std::string stderrTail;
};

/// Starts kill_writer with `args`, kills it `delayMs` after it says "ready".
WriterRun runAndKill(const std::vector<std::string>& args, int delayMs) {
  WriterRun run;
  int out[2], err[2];
  if (::pipe2(out, O_CLOEXEC) != 0 || ::pipe2(err, O_CLOEXEC) != 0) throw std::runtime_error("pipe");
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(out[1], 1);
    ::dup2(err[1], 2);
    std::vector<char*> argv;
    static std::string exe = TOF_KILL_WRITER;
    argv.push_back(exe.data());
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(exe.c_str(), argv.data());
    std::_Exit(127);
  }
  ::close(out[1]);
  ::close(err[1]);
  std::string buffer;
  auto readSome = [&](int timeoutMs) {
    pollfd p{out[0], POLLIN, 0};
    if (::poll(&p, 1, timeoutMs) <= 0) return false;
    char b[65536];
    const ssize_t n = ::read(out[0], b, sizeof b);
    if (n <= 0) return false;
    buffer.append(b, static_cast<std::size_t>(n));
    return true;
  };
  const auto start = std::chrono::steady_clock::now();
  while (buffer.find("ready\n") == std::string::npos && std::chrono::steady_clock::now() - start < std::chrono::seconds(10))
    if (!readSome(100) && ::waitpid(pid, nullptr, WNOHANG) == pid) break;
  run.ready = buffer.find("ready\n") != std::string::npos;
  const auto killAt = std::chrono::steady_clock::now() + std::chrono::milliseconds(delayMs);
  while (run.ready && std::chrono::steady_clock::now() < killAt) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(killAt - std::chrono::steady_clock::now()).count();
    readSome(static_cast<int>(std::max<long long>(0, left)));  // keeps the pipe from filling
  }
  run.killMs = nowMs();
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  while (readSome(1000)) {
  }
  ::close(out[0]);
  char e[4096];
  const ssize_t n = ::read(err[0], e, sizeof e);
  if (n > 0) run.stderrTail.assign(e, static_cast<std::size_t>(n));
  ::close(err[0]);
  std::istringstream lines(buffer);
  for (std::string l; std::getline(lines, l);)
    if (!l.empty()) run.lines.push_back(l);
  return run;
}

/// The numbers after "W " (or "E ") in the lines said, in order.
std::vector<std::int64_t> numbersSaid(const WriterRun& r, char tag, std::vector<std::int64_t>* times = nullptr) {
  std::vector<std::int64_t> v;
  for (const std::string& l : r.lines) {
    if (l.size() < 3 || l[0] != tag) continue;
    std::istringstream s(l.substr(2));
    std::int64_t k = 0, t = 0;
    s >> k >> t;
    v.push_back(k);
    if (times) times->push_back(t);
  }
  return v;
}

int pixelsDiffering(const std::vector<cv::Mat>& a, const std::vector<cv::Mat>& b) {
  int n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) n += cv::countNonZero(a[i] != b[i]);
  return n;
}

TEST(LabelJournalKill, HundredKillsWhilePaintingLoseNoFinishedEdit) {
  test::TempDir dir;
  project::Project p;
  p.folder = dir.str("project");
  p.name = "kill";
  p.recordings = {{killtest::kRecording, "recordings/r1"}};
  p.classes = project::classesFromNames({"background", "cup", "book"});
  project::saveProject(p);
  const std::uint64_t seed = 21;
  std::mt19937 moments(2112);  // the kill moments: the same every run
  // Most kills within the first 0.4 s of painting, one in five after 1-1.6 s (edits older than
  // the journal's flush interval then).
  std::uniform_int_distribution<int> shortRun(20, 400), longRun(1000, 1600), which(0, 4);
  auto delay = [&](std::mt19937& g) { return which(g) == 0 ? longRun(g) : shortRun(g); };
  std::vector<cv::Mat> expected = killtest::blankFrames();  // the painting after `done` edits
  std::uint64_t done = 0;
  int kills = 0, tornTails = 0, recoveries = 0;
  std::size_t recoveredEdits = 0, lastSecondEdits = 0, olderEdits = 0;
  std::int64_t maxLossMs = 0;
  for (int round = 0; round < 100; ++round) {
    const WriterRun run = runAndKill({"paint", p.folder, std::to_string(done), std::to_string(seed)}, delay(moments));
    ASSERT_TRUE(run.ready) << "round " << round << ": the writer did not start: " << run.stderrTail;
    ++kills;
    std::vector<std::int64_t> times;
    const std::vector<std::int64_t> said = numbersSaid(run, 'E', &times);
    for (std::size_t i = 0; i < said.size(); ++i) ASSERT_EQ(said[i], static_cast<std::int64_t>(done + 1 + i));
    for (std::int64_t t : times) (run.killMs - t < labels::LabelJournal::kSyncIntervalMs ? lastSecondEdits : olderEdits) += 1;

    // What the workbench does on opening the project.
    project::Project opened;
    ASSERT_NO_THROW(opened = project::loadProject(p.folder)) << "round " << round << ": project.json does not parse";
    project::LabelRecovery r;
    ASSERT_NO_THROW(r = project::recoverLabelJournal(opened)) << "round " << round;
    EXPECT_TRUE(r.keptAside.empty()) << "round " << round << ": " << r.problem;
    EXPECT_TRUE(r.skipped.empty()) << "round " << round;
    tornTails += r.end == labels::JournalEnd::TornTail;
    recoveries += r.recovered();
    recoveredEdits += r.edits;
    std::vector<cv::Mat> onDisk;
    for (int f = 0; f < killtest::kFrames; ++f) {
      cv::Mat l;
      ASSERT_NO_THROW(l = project::loadLabels(opened, killtest::kRecording, f, killtest::kGridW, killtest::kGridH))
          << "round " << round << ": the label file of frame " << f << " does not decode";
      onDisk.push_back(l);
    }
    // Every edit the writer finished is there; at most the one it was saying is there too.
    const std::uint64_t finished = done + said.size();
    for (; done < finished;) killtest::paintEdit(expected, seed, ++done);
    if (pixelsDiffering(onDisk, expected) != 0) {
      std::vector<cv::Mat> next;
      for (const cv::Mat& m : expected) next.push_back(m.clone());
      killtest::paintEdit(next, seed, done + 1);
      ASSERT_EQ(pixelsDiffering(onDisk, next), 0) << "round " << round << ": the labels are not those of edits 1.." << finished << " ("
                                                  << pixelsDiffering(onDisk, expected) << " pixels differ), nor of one more";
      expected = next;
      ++done;
    }
    if (!times.empty()) maxLossMs = std::max(maxLossMs, run.killMs - times.back());
  }
  // Figures for docs/reliability.md.
  std::printf("LabelJournalKill: %d kills, %llu edits painted and all present (%zu finished more than 1 s before their kill, %zu "
              "within its last second), %d recoveries applied %zu edits the label files did not hold yet, %d journals ended in a torn "
              "record; at most %lld ms between the newest edit the writer finished and its kill\n",
              kills, static_cast<unsigned long long>(done), olderEdits, lastSecondEdits, recoveries, recoveredEdits, tornTails,
              static_cast<long long>(maxLossMs));
  EXPECT_EQ(kills, 100);
  EXPECT_GT(done, 1000u);     // it did paint between the kills
  EXPECT_GT(olderEdits, 1000u);  // and the interval the journal promises was crossed
  EXPECT_GT(recoveries, 50);  // and most kills left edits only the journal held
}

TEST(SaveRigKill, KilledWritesLeaveTheRigBeforeOrTheNewOneWhole) {
  test::TempDir dir;
  const std::string path = dir.str("rig.json");
  writeRig(killtest::rigNumber(0), path);
  std::mt19937 moments(2113);
  std::uniform_int_distribution<int> delay(2, 120);
  long long last = 0;
  int newer = 0;
  for (int round = 0; round < 40; ++round) {
    const WriterRun run = runAndKill({"rig", path, std::to_string(last)}, delay(moments));
    ASSERT_TRUE(run.ready) << run.stderrTail;
    const auto said = numbersSaid(run, 'W');
    const long long finished = said.empty() ? last : said.back();
    Rig r;
    ASSERT_NO_THROW(r = readRig(path)) << "round " << round << ": a half-written rig";
    const long long n = killtest::trailingNumber(r.name);
    ASSERT_TRUE(n == finished || n == finished + 1) << "round " << round << ": rig " << n << " after rig " << finished << " was saved";
    EXPECT_EQ(r, killtest::rigNumber(static_cast<std::uint64_t>(n)));  // whole, to the bit
    newer += n == finished + 1;
    last = n;
  }
  std::printf("SaveRigKill: 40 kills, %lld rigs saved, %d kills after the new rig was in place but before the writer said so\n", last, newer);
  EXPECT_GT(last, 40);
}

TEST(ModelExportKill, KilledExportsLeaveTheModelBeforeOrTheNewOneWhole) {
  test::TempDir dir;
  const std::string path = dir.str("model.tofforest");
  forest::exportModelWithCard(killtest::modelNumber(0), path);
  std::mt19937 moments(2114);
  std::uniform_int_distribution<int> delay(2, 150);
  long long last = 0, lastCard = 0;
  int cardBehind = 0;
  for (int round = 0; round < 40; ++round) {
    const WriterRun run = runAndKill({"model", path, std::to_string(last)}, delay(moments));
    ASSERT_TRUE(run.ready) << run.stderrTail;
    const auto said = numbersSaid(run, 'W');
    const long long finished = said.empty() ? last : said.back();
    forest::PixelModel m;
    ASSERT_NO_THROW(m = forest::readPixelModel(path)) << "round " << round << ": a half-written model";
    const long long n = killtest::trailingNumber(m.provenance.software);
    ASSERT_TRUE(n == finished || n == finished + 1) << "round " << round << ": model " << n << " after model " << finished << " was exported";
    EXPECT_EQ(m.forest.trees().size(), 16u);
    // The card beside it is a whole card: the one it was before this writer ran, or one written
    // since, up to the model's (a kill between the two files leaves the card behind the model).
    const std::string card = test::fileBytes(path + ".md");
    const std::string name = fs::path(path).filename().string();
    const auto cardOf = [&](long long i) { return forest::modelCardMarkdown(killtest::modelNumber(static_cast<std::uint64_t>(i)), name); };
    long long c = n;
    while (c >= lastCard && card != cardOf(c)) --c;
    ASSERT_GE(c, lastCard) << "round " << round << ": the model card is not a whole card of a model from " << lastCard << " to " << n << ":\n"
                           << card;
    cardBehind += c != n;
    lastCard = c;
    last = n;
  }
  std::printf("ModelExportKill: 40 kills, %lld models exported, %d kills left the card of an earlier export beside the new model (each file whole)\n", last,
              cardBehind);
  EXPECT_GT(last, 40);
}

TEST(ImportKill, KilledImportsLeaveTheRecordingBeforeOrTheNewOneWhole) {
  test::TempDir dir;
  // An image folder of 12 depth frames, 160 x 120, in millimetres.
  const fs::path source = dir.path() / "source";
  fs::create_directories(source / "depth");
  for (int i = 0; i < 12; ++i) {
    cv::Mat d(120, 160, CV_16UC1);
    cv::randu(d, cv::Scalar(600), cv::Scalar(2500));
    char name[32];
    std::snprintf(name, sizeof name, "%04d.png", i);
    io::writeImageAtomic((source / "depth" / name).string(), d);
  }
  const std::string dest = dir.str("recordings/imported");
  importers::importRecording(importers::planImport(source.string(), killtest::importOptions(0)), dest, true);
  std::mt19937 moments(2115);
  std::uniform_int_distribution<int> delay(5, 250);
  long long last = 0;
  int newer = 0;
  for (int round = 0; round < 40; ++round) {
    const WriterRun run = runAndKill({"import", source.string(), dest, std::to_string(last)}, delay(moments));
    ASSERT_TRUE(run.ready) << run.stderrTail;
    const auto said = numbersSaid(run, 'W');
    const long long finished = said.empty() ? last : said.back();
    ASSERT_TRUE(fs::exists(fs::path(dest) / "recording.json")) << "round " << round << ": no recording where import " << finished << " was";
    try {
      const io::RecordingReader r(dest);
      const long long n = killtest::trailingNumber(r.info().name);
      ASSERT_TRUE(n == finished || n == finished + 1) << "round " << round << ": import " << n << " after import " << finished << " finished";
      ASSERT_EQ(r.frameCount(), 12);
      for (int i = 0; i < r.frameCount(); ++i) ASSERT_FALSE(r.readFrame(i).depth.empty());
      newer += n == finished + 1;
      last = n;
    } catch (const Error& e) {
      FAIL() << "round " << round << ": the recording does not read whole: " << e.what();
    }
  }
  int partial = 0;
  for (const auto& f : fs::directory_iterator(fs::path(dest).parent_path()))
    partial += f.path().filename().string().find(".partial-") != std::string::npos;
  std::printf("ImportKill: 40 kills, %lld imports finished, %d kills after the new recording was in place but before the writer said so, "
              "%d staging folders of killed imports left beside it\n",
              last, newer, partial);
  EXPECT_GT(last, 10);
}

}  // namespace
}  // namespace tof
