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

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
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
  double writingMs = 0;  // from the writer's "ready" (by its clock) to the kill
  std::int64_t readyUs = 0;  // when the writer said "ready", by its steady clock
  bool ready = false;
  std::string stderrTail;
};

/// The command that starts the writer: TOF_KILL_WRITER_PREFIX (words split at spaces, e.g.
/// "valgrind --tool=none -q" to check the tests against a writer several times slower, as under
/// a sanitizer), then kill_writer and `args`.
std::vector<std::string> writerCommand(const std::vector<std::string>& args) {
  std::vector<std::string> cmd;
  if (const char* prefix = std::getenv("TOF_KILL_WRITER_PREFIX")) {
    std::istringstream words(prefix);
    for (std::string w; words >> w;) cmd.push_back(w);
  }
  cmd.emplace_back(TOF_KILL_WRITER);
  cmd.insert(cmd.end(), args.begin(), args.end());
  return cmd;
}

/// How long the writer may take to say "ready": only a failure waits this long.
constexpr auto kReadyTimeout = std::chrono::seconds(120);

/// Starts kill_writer with `args`, kills it `delayMs` after it says "ready", or earlier once it
/// has said `stopAfter` lines starting with `tag` (0: no such stop).
WriterRun runAndKill(const std::vector<std::string>& args, int delayMs, char tag = 0, int stopAfter = 0) {
  WriterRun run;
  int out[2], err[2];
  if (::pipe2(out, O_CLOEXEC) != 0 || ::pipe2(err, O_CLOEXEC) != 0) throw std::runtime_error("pipe");
  const std::vector<std::string> cmd = writerCommand(args);
  std::vector<char*> argv;
  for (const std::string& a : cmd) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(out[1], 1);
    ::dup2(err[1], 2);
    ::execvp(argv[0], argv.data());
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
  // "ready us": the writer's steady clock (the same monotonic clock as the test's), so the kill
  // falls `delayMs` after the writer was ready, however late the test read the line (on a loaded
  // machine it can read "ready" together with several writes' lines).
  auto readyLine = [&]() -> std::size_t {
    const std::size_t at = buffer.rfind("ready ", 0) == 0 ? 0 : buffer.find("\nready ");
    if (at == std::string::npos) return std::string::npos;
    const std::size_t from = at == 0 ? 0 : at + 1;
    return buffer.find('\n', from) == std::string::npos ? std::string::npos : from;
  };
  const auto start = std::chrono::steady_clock::now();
  while (readyLine() == std::string::npos && std::chrono::steady_clock::now() - start < kReadyTimeout)
    if (!readSome(100) && ::waitpid(pid, nullptr, WNOHANG) == pid) break;
  const std::size_t readyAtLine = readyLine();
  run.ready = readyAtLine != std::string::npos;
  auto readyAt = std::chrono::steady_clock::now();
  if (run.ready) {
    run.readyUs = std::atoll(buffer.c_str() + readyAtLine + 6);
    const std::chrono::steady_clock::time_point said{std::chrono::microseconds(run.readyUs)};
    if (run.readyUs > 0 && said <= readyAt) readyAt = said;
  }
  const auto killAt = readyAt + std::chrono::milliseconds(delayMs);
  const std::string said = std::string("\n") + tag + " ";
  auto enoughSaid = [&] {
    if (stopAfter <= 0) return false;
    int n = 0;
    for (auto at = buffer.find(said); at != std::string::npos && n < stopAfter; at = buffer.find(said, at + 1)) ++n;
    return n >= stopAfter;
  };
  bool exited = false;  // a writer that stopped by itself (it failed): not waited for until killAt
  while (run.ready && std::chrono::steady_clock::now() < killAt && !enoughSaid()) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(killAt - std::chrono::steady_clock::now()).count();
    if (!readSome(static_cast<int>(std::max<long long>(0, left))) && ::waitpid(pid, nullptr, WNOHANG) == pid) {  // keeps the pipe from filling
      exited = true;
      break;
    }
  }
  run.killMs = nowMs();
  run.writingMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - readyAt).count();
  if (!exited) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
  }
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

/// The writer's pace on this machine and in this build: milliseconds per write (lines it says
/// starting with `tag`) over its first `writes` writes, the median of three runs of its own, each
/// killed then. The first writes of a process are what the kills hit, and they are slower than
/// its later ones (about twice, for a rig: files and code not yet in the caches). The kill
/// tests draw their kill moments in these units, so a writer slowed 5 to 15 times (a sanitizer,
/// valgrind, a loaded machine) is killed at the same points of its writing as in the normal
/// build; only the test's time changes.
double measurePace(const std::vector<std::string>& args, char tag, int writes) {
  std::vector<double> paces;
  for (int i = 0; i < 3; ++i) {
    const WriterRun run = runAndKill(args, 600000, tag, writes);
    if (!run.ready) throw std::runtime_error("the writer did not start: " + run.stderrTail);
    std::vector<std::int64_t> times;
    const auto n = static_cast<double>(numbersSaid(run, tag, &times).size());
    if (n < 1) throw std::runtime_error("the writer wrote nothing (it stopped, or 10 minutes passed): " + run.stderrTail);
    // The rig, model and import writers say when each write ended by the clock their "ready" is
    // on: their own time from ready to the last write, however late the test read the lines (on
    // a loaded machine it can read "ready" with several writes' lines, which made the time per
    // write too short).
    const bool ownClock = tag == 'W' && run.readyUs > 0 && !times.empty() && times.back() > run.readyUs;
    paces.push_back(ownClock ? static_cast<double>(times.back() - run.readyUs) / 1000.0 / n : run.writingMs / n);
  }
  std::sort(paces.begin(), paces.end());
  return paces[1];
}

/// Kill moments in units of the writer's pace: `units` writes' time, in whole milliseconds.
int paced(double units, double paceMs) { return std::max(1, static_cast<int>(std::lround(units * paceMs))); }

/// The kills of the rig, model and import tests: `rounds` rounds of one writer each, killed after
/// `units` writes' time (drawn from `moments`) in the writer's pace. The pace is measured before
/// the first round, but the writer can slow down after that (another test's threads on both
/// CPUs; and by its own clock its pace has two modes, the disk's fsync behind them: a model 2 to
/// 5 ms or 9 to 18), and then the kills fall before it has written much: in 3 of the 15 repeated
/// runs of 2026-12-25 a model export test finished 19 to 32 exports where its moments gave it
/// time for 114, and failed on that. So the rounds go in batches of 10, and a batch whose writers
/// finished fewer than a third of the writes asked of them is run again, the pace measured anew,
/// up to 3 times. The kills then fall while the writer writes whatever the machine does
/// meanwhile; every round's kill is checked all the same, and what is asserted is a count of
/// writes, not a time.
struct PacedKills {
  double pace = 0;
  int kills = 0, batchesAgain = 0;
  double asked = 0;     ///< writes the counted batches' moments gave time for
  long long done = 0;   ///< writes their writers finished

  /// `round(index, delayMs)` runs one writer killed `delayMs` after it is ready and checks what it
  /// left, moving `last` (the number of the newest whole write) on.
  void run(int rounds, std::uint32_t seed, double minUnits, double maxUnits, const std::function<double()>& measure,
           const long long& last, const std::function<void(int, int)>& round) {
    std::mt19937 moments(seed);
    std::uniform_real_distribution<double> writes(minUnits, maxUnits);
    pace = measure();
    for (int batch = 0; batch * 10 < rounds; ++batch) {
      for (int attempt = 0;; ++attempt) {
        double batchAsked = 0;
        const long long before = last;
        for (int i = batch * 10; i < std::min(rounds, batch * 10 + 10); ++i) {
          const double units = writes(moments);
          batchAsked += units;
          round(kills++, paced(units, pace));
          if (::testing::Test::HasFatalFailure()) return;
        }
        if (static_cast<double>(last - before) > batchAsked / 3 || attempt == 3) {
          asked += batchAsked, done += last - before;
          break;
        }
        ++batchesAgain;
        pace = measure();
      }
    }
  }

  /// The kills fell while it wrote: more than a third of the writes the counted moments asked.
  void expectTheKillsFellWhileItWrote(const char* aWrite) const {
    EXPECT_GT(static_cast<double>(done), asked / 3) << "the pace measured: " << pace << " ms " << aWrite;
  }
};

int pixelsDiffering(const std::vector<cv::Mat>& a, const std::vector<cv::Mat>& b) {
  int n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) n += cv::countNonZero(a[i] != b[i]);
  return n;
}

TEST(LabelJournalKill, HundredKillsWhilePaintingLoseNoFinishedEdit) {
  test::TempDir dir;
  auto newProject = [&](const std::string& folder) {
    project::Project p;
    p.folder = dir.str(folder);
    p.name = "kill";
    p.recordings = {{killtest::kRecording, "recordings/r1"}};
    p.classes = project::classesFromNames({"background", "cup", "book"});
    project::saveProject(p);
    return p;
  };
  const project::Project p = newProject("project");
  const std::uint64_t seed = 21;
  // The writer's pace (about 1 ms an edit in ci, with its 0.7 ms mouse rhythm), in a project of
  // its own.
  const double pace = measurePace({"paint", newProject("pace").folder, "0", std::to_string(seed)}, 'E', 100);
  std::mt19937 moments(2112);  // the kill moments: the same every run
  // Most kills within the first 10-200 edits of painting (20-400 ms in ci); one in five after
  // the journal's flush interval (a time, not a pace) and 0-300 edits more, so that edits older
  // than the interval are there.
  std::uniform_real_distribution<double> shortRun(10, 200), longRun(0, 300);
  std::uniform_int_distribution<int> which(0, 4);
  double editsAskedFor = 0, olderEditsAskedFor = 0;  // what the moments drawn give the writer time for
  auto delay = [&](std::mt19937& g) {
    if (which(g) != 0) {
      const double units = shortRun(g);
      editsAskedFor += units;
      return paced(units, pace);
    }
    const double units = longRun(g);
    const int interval = static_cast<int>(labels::LabelJournal::kSyncIntervalMs);
    editsAskedFor += units + interval / pace, olderEditsAskedFor += units;
    return interval + paced(units, pace);
  };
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
              "record; at most %lld ms between the newest edit the writer finished and its kill; the writer's pace %.2f ms an edit, the kill moments gave it time for %.0f edits\n",
              kills, static_cast<unsigned long long>(done), olderEdits, lastSecondEdits, recoveries, recoveredEdits, tornTails,
              static_cast<long long>(maxLossMs), pace, editsAskedFor);
  EXPECT_EQ(kills, 100);
  // It painted between the kills at about the pace measured (a third of it at least), and the
  // interval the journal promises was crossed.
  EXPECT_GT(static_cast<double>(done), editsAskedFor / 3) << "the pace measured: " << pace << " ms an edit";
  EXPECT_GT(static_cast<double>(olderEdits), olderEditsAskedFor / 3);
  EXPECT_GT(recoveries, 50);  // and most kills left edits only the journal held
}

TEST(SaveRigKill, KilledWritesLeaveTheRigBeforeOrTheNewOneWhole) {
  test::TempDir dir;
  const std::string path = dir.str("rig.json");
  writeRig(killtest::rigNumber(0), path);
  long long last = 0;
  int newer = 0;
  PacedKills k;
  // (the writes' time before a kill from 0.3: some kills fall before the first)
  k.run(40, 2113, 0.3, 6.0, [&] { return measurePace({"rig", dir.str("pace.json"), "0"}, 'W', 3); }, last, [&](int round, int delayMs) {
    const WriterRun run = runAndKill({"rig", path, std::to_string(last)}, delayMs);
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
  });
  if (HasFatalFailure()) return;
  std::printf("SaveRigKill: %d kills (%d batches of 10 again, the writer slower than its pace), %lld rigs saved, %d kills after the new "
              "rig was in place but before the writer said so; the writer's pace %.2f ms a rig, the counted kill moments gave it time "
              "for %.0f and it saved %lld\n",
              k.kills, k.batchesAgain, last, newer, k.pace, k.asked, k.done);
  k.expectTheKillsFellWhileItWrote("a write");
}

TEST(ModelExportKill, KilledExportsLeaveTheModelBeforeOrTheNewOneWhole) {
  test::TempDir dir;
  const std::string path = dir.str("model.tofforest");
  forest::exportModelWithCard(killtest::modelNumber(0), path);
  long long last = 0, lastCard = 0;
  int cardBehind = 0;
  PacedKills k;
  k.run(40, 2114, 0.3, 6.0, [&] { return measurePace({"model", dir.str("pace.tofforest"), "0"}, 'W', 3); }, last, [&](int round, int delayMs) {
    const WriterRun run = runAndKill({"model", path, std::to_string(last)}, delayMs);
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
  });
  if (HasFatalFailure()) return;
  std::printf("ModelExportKill: %d kills (%d batches of 10 again, the writer slower than its pace), %lld models exported, %d kills left "
              "the card of an earlier export beside the new model (each file whole); the writer's pace %.2f ms an export, the counted "
              "kill moments gave it time for %.0f and it exported %lld\n",
              k.kills, k.batchesAgain, last, cardBehind, k.pace, k.asked, k.done);
  k.expectTheKillsFellWhileItWrote("a write");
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
  long long last = 0;
  int newer = 0;
  PacedKills k;
  const auto measure = [&] { return measurePace({"import", source.string(), dir.str("pace/imported"), "0"}, 'W', 3); };
  k.run(40, 2115, 0.2, 6.0, measure, last, [&](int round, int delayMs) {
    const WriterRun run = runAndKill({"import", source.string(), dest, std::to_string(last)}, delayMs);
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
  });
  if (HasFatalFailure()) return;
  // Each import removes the staging folders that the killed ones before it left (their writers'
  // locks went with them): at most the last killed one's is there.
  int partial = 0;
  for (const auto& f : fs::directory_iterator(fs::path(dest).parent_path()))
    partial += f.is_directory() && f.path().filename().string().find(".partial-") != std::string::npos;
  std::printf("ImportKill: %d kills (%d batches of 10 again, the writer slower than its pace), %lld imports finished, %d kills after "
              "the new recording was in place but before the writer said so, %d staging folders of killed imports left beside it; the "
              "writer's pace %.1f ms an import, the counted kill moments gave it time for %.0f and it finished %lld\n",
              k.kills, k.batchesAgain, last, newer, partial, k.pace, k.asked, k.done);
  k.expectTheKillsFellWhileItWrote("an import");
  EXPECT_LE(partial, 1) << "staging folders of killed imports pile up beside the recording";
}

}  // namespace
}  // namespace tof
