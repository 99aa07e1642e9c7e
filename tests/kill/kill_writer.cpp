// The writer the kill tests SIGKILL: it writes without end, through the code the workbench
// uses, and says on stdout (one unbuffered line each) what it has finished writing, so the test
// knows what must survive a kill.
//
//   kill_writer paint PROJECT FIRST SEED   label edits FIRST+1, FIRST+2, ... through the project
//                                          session's label store (core/project/label_store.h): each
//                                          journaled, the label files and project.json written and the
//                                          journal checkpointed behind the painting on another thread, as
//                                          on the workbench's writing lane: "E k ms" after edit k is journaled
//   kill_writer rig PATH FIRST             writeRig of rig FIRST+1, ...: "W i us" after each
//   kill_writer model PATH FIRST           exportModelWithCard of model FIRST+1, ...
//   kill_writer import SOURCE DEST FIRST   importRecording over DEST of import FIRST+1, ...
// Each first says "ready us". `us` is the writer's own steady clock in microseconds (the system's
// monotonic clock, the test's too), so the test's measure of the writer's pace and its kill
// moments do not depend on when the test got round to reading the lines; `ms` is wall time.
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <functional>
#include <iostream>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "core/error/errors.h"
#include "core/forest/model_history.h"
#include "core/importers/import_plan.h"
#include "core/labels/label_journal.h"
#include "core/project/label_store.h"
#include "core/project/project.h"
#include "core/session/project_session.h"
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

std::string steadyUs() {
  return std::to_string(std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now().time_since_epoch()).count());
}

/// The label store's writer: one thread writing in order behind the painting, the workbench's
/// writing lane in small. The `done`s come back to the painting thread, which runs them between
/// edits (runDone), as the workbench's GUI thread does.
class ThreadWriter final : public project::LabelWriter {
 public:
  ThreadWriter() : t_([this] { run(); }) {}
  ~ThreadWriter() override {
    {
      std::lock_guard<std::mutex> l(m_);
      stop_ = true;
    }
    cv_.notify_all();
    t_.join();
  }
  void post(std::function<void()> work, std::function<void()> done) override {
    {
      std::lock_guard<std::mutex> l(m_);
      q_.emplace_back(std::move(work), std::move(done));
    }
    cv_.notify_all();
  }
  void wait() override {
    std::unique_lock<std::mutex> l(m_);
    cv_.wait(l, [this] { return q_.empty() && !busy_; });
  }
  void runDone() {
    std::vector<std::function<void()>> done;
    {
      std::lock_guard<std::mutex> l(m_);
      done.swap(done_);
    }
    for (auto& d : done) d();
  }

 private:
  void run() {
    std::unique_lock<std::mutex> l(m_);
    for (;;) {
      cv_.wait(l, [this] { return stop_ || !q_.empty(); });
      if (q_.empty()) return;
      auto [work, done] = std::move(q_.front());
      q_.pop_front();
      busy_ = true;
      l.unlock();
      work();
      l.lock();
      busy_ = false;
      done_.push_back(std::move(done));
      cv_.notify_all();
    }
  }
  std::mutex m_;
  std::condition_variable cv_;
  std::deque<std::pair<std::function<void()>, std::function<void()>>> q_;
  std::vector<std::function<void()>> done_;
  bool busy_ = false, stop_ = false;
  std::thread t_;
};

int paint(const std::string& folder, std::uint64_t first, std::uint64_t seed) {
  // Through the project session the workbench uses: its label store journals every edit, writes
  // the label files behind the painting and cuts the journal back once they hold it.
  ThreadWriter writer;
  session::ProjectSession session(tof::project::loadProject(folder), writer);
  project::LabelStore& store = session.labels();
  store.onWriteFailed([](const project::LabelStore::Key&, const std::exception_ptr& e) { std::rethrow_exception(e); });
  const project::LabelStore::JournalOpening opened = store.openJournal();  // the test recovered it already: nothing to apply
  if (opened.recoveryFailed) std::rethrow_exception(opened.recoveryFailed);
  if (opened.journalFailed) std::rethrow_exception(opened.journalFailed);
  const cv::Size grid(killtest::kGridW, killtest::kGridH);
  std::vector<cv::Mat> frames;  // the store's images: painted in place
  for (int f = 0; f < killtest::kFrames; ++f) frames.push_back(store.labels(killtest::kRecording, f, grid));
  say("ready " + steadyUs());
  std::set<int> dirty;
  for (std::uint64_t k = first + 1;; ++k) {
    const tof::labels::LabelEdit e = killtest::paintEdit(frames, seed, k);
    if (const std::exception_ptr problem = store.journal(killtest::kRecording, e, false, grid)) std::rethrow_exception(problem);
    say("E " + std::to_string(k) + " " + std::to_string(nowMs()));
    dirty.insert(e.frame);
    if (k % 8 == 0) {  // a stroke finished: its frames go to the writer, the last one covering the journal
      for (auto it = dirty.begin(); it != dirty.end(); ++it)
        store.write(killtest::kRecording, *it, frames[static_cast<std::size_t>(*it)], std::next(it) == dirty.end());
      dirty.clear();
      if (k % 64 == 0) store.writeAll([p = session.project()] { tof::project::saveProject(p); }, nullptr);
    }
    writer.runDone();
    std::this_thread::sleep_for(std::chrono::microseconds(700));  // the mouse's rhythm, about 1000 events a second
  }
}

int rigs(const std::string& path, std::uint64_t first) {
  say("ready " + steadyUs());
  for (std::uint64_t i = first + 1;; ++i) {
    writeRig(killtest::rigNumber(i), path);
    say("W " + std::to_string(i) + " " + steadyUs());
  }
}

int models(const std::string& path, std::uint64_t first) {
  say("ready " + steadyUs());
  for (std::uint64_t i = first + 1;; ++i) {
    forest::exportModelWithCard(killtest::modelNumber(i), path);
    say("W " + std::to_string(i) + " " + steadyUs());
  }
}

int imports(const std::string& source, const std::string& dest, std::uint64_t first) {
  say("ready " + steadyUs());
  for (std::uint64_t i = first + 1;; ++i) {
    tof::importers::importRecording(tof::importers::planImport(source, killtest::importOptions(i)), dest, true);
    say("W " + std::to_string(i) + " " + steadyUs());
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
