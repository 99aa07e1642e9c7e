// The writer the kill tests SIGKILL: it writes without end, through the code the workbench
// uses, and says on stdout (one unbuffered line each) what it has finished writing, so the test
// knows what must survive a kill.
//
//   kill_writer paint PROJECT FIRST SEED   label edits FIRST+1, FIRST+2, ... through the label journal,
//                                          the label files and project.json saved and the journal
//                                          checkpointed behind the painting on another thread, as the
//                                          workbench's writing lane does: "E k ms" after edit k is journaled
//   kill_writer rig PATH FIRST             writeRig of rig FIRST+1, ...: "W i" after each
//   kill_writer model PATH FIRST           exportModelWithCard of model FIRST+1, ...
//   kill_writer import SOURCE DEST FIRST   importRecording over DEST of import FIRST+1, ...
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <iostream>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include "core/error/errors.h"
#include "core/forest/model_history.h"
#include "core/importers/import_plan.h"
#include "core/labels/label_journal.h"
#include "core/project/project.h"
#include "tests/kill/kill_support.h"

namespace {
using namespace tof;

void say(const std::string& line) {
  const std::string l = line + "\n";
  if (::write(1, l.data(), l.size()) < 0) std::_Exit(3);  // the test has gone
}

std::int64_t nowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

/// Label files (and now and then project.json) saved behind the painting, then the journal
/// checkpointed: the workbench's writing lane in small.
class SavingLane {
 public:
  struct Snapshot {
    std::uint64_t sequence;  // every journal record up to it is in these labels
    std::vector<std::pair<int, cv::Mat>> frames;
    bool manifest;
  };
  SavingLane(Project& p, LabelJournal& j) : p_(p), j_(j), t_([this] { run(); }) {}
  ~SavingLane() {
    {
      std::lock_guard<std::mutex> l(m_);
      stop_ = true;
    }
    cv_.notify_all();
    t_.join();
  }
  void post(Snapshot s) {
    {
      std::lock_guard<std::mutex> l(m_);
      q_.push_back(std::move(s));
    }
    cv_.notify_all();
  }

 private:
  void run() {
    for (;;) {
      Snapshot s;
      {
        std::unique_lock<std::mutex> l(m_);
        cv_.wait(l, [this] { return stop_ || !q_.empty(); });
        if (q_.empty()) return;
        s = std::move(q_.front());
        q_.pop_front();
      }
      for (const auto& [frame, labels] : s.frames) saveLabels(p_, killtest::kRecording, frame, labels);
      if (s.manifest) saveProject(p_);
      j_.checkpoint(s.sequence);
    }
  }
  Project& p_;
  LabelJournal& j_;
  std::mutex m_;
  std::condition_variable cv_;
  std::deque<Snapshot> q_;
  bool stop_ = false;
  std::thread t_;
};

int paint(const std::string& folder, std::uint64_t first, std::uint64_t seed) {
  Project p = loadProject(folder);
  std::vector<cv::Mat> frames;
  for (int f = 0; f < killtest::kFrames; ++f) frames.push_back(loadLabels(p, killtest::kRecording, f, killtest::kGridW, killtest::kGridH));
  LabelJournal journal(labelJournalPath(folder));
  SavingLane lane(p, journal);
  say("ready");
  std::set<int> dirty;
  for (std::uint64_t k = first + 1;; ++k) {
    const LabelEdit e = killtest::paintEdit(frames, seed, k);
    journal.append(journalEditOf(killtest::kRecording, killtest::kGridW, killtest::kGridH, e));
    say("E " + std::to_string(k) + " " + std::to_string(nowMs()));
    dirty.insert(e.frame);
    if (k % 8 == 0) {  // a stroke finished: its frames go to the writing lane
      SavingLane::Snapshot s{journal.lastSequence(), {}, k % 64 == 0};
      for (int f : dirty) s.frames.emplace_back(f, frames[static_cast<std::size_t>(f)].clone());
      dirty.clear();
      lane.post(std::move(s));
    }
    std::this_thread::sleep_for(std::chrono::microseconds(700));  // the mouse's rhythm, about 1000 events a second
  }
}

int rigs(const std::string& path, std::uint64_t first) {
  say("ready");
  for (std::uint64_t i = first + 1;; ++i) {
    writeRig(killtest::rigNumber(i), path);
    say("W " + std::to_string(i));
  }
}

int models(const std::string& path, std::uint64_t first) {
  say("ready");
  for (std::uint64_t i = first + 1;; ++i) {
    forest::exportModelWithCard(killtest::modelNumber(i), path);
    say("W " + std::to_string(i));
  }
}

int imports(const std::string& source, const std::string& dest, std::uint64_t first) {
  say("ready");
  for (std::uint64_t i = first + 1;; ++i) {
    importRecording(planImport(source, killtest::importOptions(i)), dest, true);
    say("W " + std::to_string(i));
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  try {
    if (mode == "paint" && argc == 5) return paint(argv[2], std::stoull(argv[3]), std::stoull(argv[4]));
    if (mode == "rig" && argc == 4) return rigs(argv[2], std::stoull(argv[3]));
    if (mode == "model" && argc == 4) return models(argv[2], std::stoull(argv[3]));
    if (mode == "import" && argc == 5) return imports(argv[2], argv[3], std::stoull(argv[4]));
  } catch (const std::exception& e) {
    std::cerr << "kill_writer " << mode << ": " << e.what() << "\n";
    return 1;
  }
  std::cerr << "usage: kill_writer paint PROJECT FIRST SEED | rig PATH FIRST | model PATH FIRST | import SOURCE DEST FIRST\n";
  return 2;
}
