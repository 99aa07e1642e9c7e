// The label store a project session keeps (core/project/label_store.h): frames read on demand,
// edits kept in memory and written by a writer in their order, what is not on disk yet, a write
// that fails, flush(), two recordings kept apart, and the journal cut back once the files hold it.
#include <gtest/gtest.h>

#include <algorithm>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <opencv2/core.hpp>
#include <string>
#include <utility>

#include "core/error/errors.h"
#include "core/labels/label_edit.h"
#include "core/labels/label_journal.h"
#include "core/project/project.h"
#include "core/project/project_setup.h"
#include "core/project/label_store.h"
#include "core/synth/generator.h"
#include "tests/support/test_support.h"

namespace fs = std::filesystem;

namespace tof::project {
namespace {

/// A writer that keeps what it is given until run(), as the workbench's writing lane does until
/// its thread gets to it.
class QueuedWriter final : public LabelWriter {
 public:
  void post(std::function<void()> work, std::function<void()> done) override { queue_.emplace_back(std::move(work), std::move(done)); }
  void wait() override { run(); }
  /// Runs every work posted, in order, each followed by its done; returns how many.
  int run() {
    int n = 0;
    while (!queue_.empty()) {
      auto [work, done] = std::move(queue_.front());
      queue_.pop_front();
      work();
      done();
      ++n;
    }
    return n;
  }
  std::size_t pending() const { return queue_.size(); }

 private:
  std::deque<std::pair<std::function<void()>, std::function<void()>>> queue_;
};

const cv::Size kGrid(176, 144);  // the synthetic recordings' ToF grid

void writeSmallRecording(const std::string& folder, int frames = 2) {
  synth::SynthSettings s;
  s.kind = synth::SceneKind::ObjectMix;
  s.frames = frames;
  s.seed = 5;
  synth::writeSyntheticRecording(s, folder);
}

/// A project in DIR/p with recordings DIR/rec-a ("rec-a") and DIR/rec-b ("rec-b"), classes background, cup, lid.
Project makeProject(const test::TempDir& dir) {
  Project p = createProject(dir.str("p"), "p", classesFromNames({"background", "cup", "lid"}));
  for (const char* name : {"rec-a", "rec-b"}) {
    writeSmallRecording(dir.str(name));
    addRecording(p, dir.str(name));
  }
  return p;
}

/// Paints a disc of radius 5 of `value` centred at (x + 5, y + 5) into `labels`, as the brush does.
labels::LabelEdit paintDisc(cv::Mat& labels, int frame, int x, int y, std::uint16_t value) {
  labels::LabelEdit e = labels::paintStroke(labels, {cv::Point(x + 5, y + 5)}, 5, value);
  e.frame = frame;
  return e;
}

/// Pixels of one such disc.
int discPixels() {
  cv::Mat blank(kGrid, CV_16UC1, cv::Scalar(0));
  return static_cast<int>(paintDisc(blank, 0, 50, 50, 1).pixels.size());
}

std::size_t journalRecords(const Project& p) { return labels::readLabelJournal(labels::labelJournalPath(p.folder)).edits.size(); }

TEST(LabelStore, ReadsFramesOnDemandAndKeepsThem) {
  test::TempDir dir;
  const Project p = makeProject(dir);
  cv::Mat painted(kGrid, CV_16UC1, cv::Scalar(0));
  painted(cv::Rect(20, 30, 40, 10)).setTo(2);
  saveLabels(p, "rec-a", 1, painted);
  InlineWriter writer;
  LabelStore store(p, writer);

  EXPECT_TRUE(store.hasPainted("rec-a", 1));
  EXPECT_FALSE(store.hasPainted("rec-a", 0));
  const cv::Mat l = store.labels("rec-a", 1, kGrid);
  EXPECT_EQ(cv::countNonZero(l != painted), 0);
  const cv::Mat none = store.labels("rec-a", 0, kGrid);
  EXPECT_EQ(none.size(), kGrid);
  EXPECT_EQ(cv::countNonZero(none), 0);
  // Kept: the file going away does not change what the store has read.
  fs::remove(labelPath(p, "rec-a", 1));
  EXPECT_EQ(cv::countNonZero(store.labels("rec-a", 1, kGrid) != painted), 0);
  EXPECT_TRUE(store.hasPainted("rec-a", 1));
  store.forgetAll();
  EXPECT_FALSE(store.hasPainted("rec-a", 1));

  // A damaged label file is refused with its name, and nothing is kept of it.
  std::ofstream(labelPath(p, "rec-a", 1)) << "not a png";
  try {
    (void)store.labels("rec-a", 1, kGrid);
    FAIL() << "a damaged label file was read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(labelPath(p, "rec-a", 1)), std::string::npos) << e.what();
  }
}

// Issue 21 item 5: stepping through a long recording kept a label image of every frame shown
// (the workbench at 640x480 grew by 600 KB a frame, 12 GB over 20,000 frames, whatever its memory
// setting). The store keeps cachedLabelBytes() at most, and lets go of none that is still held
// or not yet on disk.
TEST(LabelStore, SteppingThroughManyFramesKeepsItsBoundAndWhatIsStillInUse) {
  test::TempDir dir;
  const Project p = makeProject(dir);
  const cv::Size grid(640, 480);  // 600 KB a frame: 200 frames are 117 MB
  QueuedWriter writer;
  LabelStore store(p, writer);
  cv::Mat painted = store.labels("rec-a", 3, grid);
  painted(cv::Rect(20, 30, 40, 10)).setTo(2);
  store.write("rec-a", 3, painted);
  writer.run();  // on disk
  const cv::Mat onDisk = painted.clone();
  painted.release();
  cv::Mat unwritten = store.labels("rec-a", 5, grid);
  unwritten(cv::Rect(0, 0, 8, 8)).setTo(3);
  store.write("rec-a", 5, unwritten);  // still with the writer
  const cv::Mat expectedUnwritten = unwritten.clone();
  unwritten.release();
  const cv::Mat held = store.labels("rec-a", 0, grid);  // the frame a view shows

  std::size_t most = 0;
  for (int f = 0; f < 200; ++f) {
    (void)store.labels("rec-a", f, grid);
    most = std::max(most, store.cachedBytes());
  }
  EXPECT_LE(most, LabelStore::cachedLabelBytes());
  EXPECT_GE(most, LabelStore::cachedLabelBytes() - grid.area() * sizeof(std::uint16_t));  // it does keep that much
  // The image held is still the store's, so painting and class edits reach what the view shows.
  EXPECT_EQ(store.labels("rec-a", 0, grid).data, held.data);
  // A frame let go is read again, with its labels: from the file, or from memory while the
  // writer has not written it.
  EXPECT_EQ(cv::countNonZero(store.labels("rec-a", 3, grid) != onDisk), 0);
  EXPECT_EQ(store.unwritten(), (std::vector<LabelStore::Key>{{"rec-a", 5}}));
  EXPECT_EQ(cv::countNonZero(store.labels("rec-a", 5, grid) != expectedUnwritten), 0);
  writer.run();
  EXPECT_EQ(cv::countNonZero(loadLabels(p, "rec-a", 5, grid.width, grid.height) != expectedUnwritten), 0);
}

TEST(LabelStore, EditsAreWrittenInTheirOrderAndReadFromMemoryUntilOnDisk) {
  test::TempDir dir;
  const Project p = makeProject(dir);
  QueuedWriter writer;
  LabelStore store(p, writer);
  cv::Mat l = store.labels("rec-a", 0, kGrid);
  paintDisc(l, 0, 10, 10, 2);
  store.write("rec-a", 0, l);
  paintDisc(l, 0, 50, 50, 3);  // a second stroke before the first is written
  store.write("rec-a", 0, l);
  const cv::Mat expected = l.clone();

  EXPECT_FALSE(fs::exists(labelPath(p, "rec-a", 0)));  // nothing written on the painting thread
  EXPECT_EQ(store.unwritten(), (std::vector<LabelStore::Key>{{"rec-a", 0}}));
  store.forgetAll();  // the recording is no longer shown: the labels on their way are read from memory
  EXPECT_EQ(cv::countNonZero(store.labels("rec-a", 0, kGrid) != expected), 0);
  EXPECT_TRUE(store.hasPainted("rec-a", 0));

  EXPECT_EQ(writer.run(), 2);
  EXPECT_TRUE(store.unwritten().empty());
  // The file holds the newest labels, byte for byte what saveLabels writes.
  const std::string written = test::fileBytes(labelPath(p, "rec-a", 0));
  saveLabels(p, "rec-b", 1, expected);
  EXPECT_EQ(written, test::fileBytes(labelPath(p, "rec-b", 1)));
  EXPECT_EQ(cv::countNonZero(loadLabels(p, "rec-a", 0, kGrid.width, kGrid.height) != expected), 0);
}

TEST(LabelStore, AWriteThatFailsKeepsTheEditAndSaysWhichFile) {
  test::TempDir dir;
  const Project p = makeProject(dir);
  InlineWriter writer;
  LabelStore store(p, writer);
  std::vector<std::pair<LabelStore::Key, std::string>> failures;
  store.onWriteFailed([&](const LabelStore::Key& key, const std::exception_ptr& e) {
    try {
      std::rethrow_exception(e);
    } catch (const std::exception& x) {
      failures.emplace_back(key, x.what());
    }
  });
  // labels/rec-a is a file: the label folder cannot be made.
  fs::create_directories(dir.str("p/labels"));
  std::ofstream(labelFolder(p, "rec-a")) << "in the way";

  cv::Mat l = store.labels("rec-a", 1, kGrid);
  paintDisc(l, 1, 30, 30, 2);
  store.write("rec-a", 1, l);
  const cv::Mat painted = l.clone();
  ASSERT_EQ(failures.size(), 1u);
  EXPECT_EQ(failures[0].first, (LabelStore::Key{"rec-a", 1}));
  EXPECT_NE(failures[0].second.find(labelPath(p, "rec-a", 1)), std::string::npos) << failures[0].second;
  EXPECT_EQ(store.unwritten(), (std::vector<LabelStore::Key>{{"rec-a", 1}}));
  store.forgetAll();  // still in memory after the recording is let go of
  EXPECT_EQ(cv::countNonZero(store.labels("rec-a", 1, kGrid) != painted), 0);

  fs::remove(labelFolder(p, "rec-a"));
  EXPECT_EQ(store.flush(), 1);
  EXPECT_TRUE(store.unwritten().empty());
  EXPECT_EQ(failures.size(), 1u);
  EXPECT_EQ(cv::countNonZero(loadLabels(p, "rec-a", 1, kGrid.width, kGrid.height) != painted), 0);
  EXPECT_EQ(store.flush(), 0);
}

TEST(LabelStore, TwoRecordingsFramesAreKeptApart) {
  test::TempDir dir;
  const Project p = makeProject(dir);
  QueuedWriter writer;
  LabelStore store(p, writer);
  cv::Mat a = store.labels("rec-a", 0, kGrid), b = store.labels("rec-b", 0, kGrid);
  EXPECT_NE(a.data, b.data);
  paintDisc(a, 0, 10, 10, 2);
  paintDisc(b, 0, 100, 100, 3);
  store.write("rec-a", 0, a);
  store.write("rec-b", 0, b);
  EXPECT_EQ(store.unwritten().size(), 2u);
  store.forgetAll();
  const cv::Mat ra = store.labels("rec-a", 0, kGrid), rb = store.labels("rec-b", 0, kGrid);
  EXPECT_EQ(cv::countNonZero(ra == 2), discPixels());
  EXPECT_EQ(cv::countNonZero(ra == 3), 0);
  EXPECT_EQ(cv::countNonZero(rb == 3), discPixels());
  EXPECT_EQ(cv::countNonZero(rb == 2), 0);
  writer.run();
  EXPECT_EQ(cv::countNonZero(loadLabels(p, "rec-a", 0, kGrid.width, kGrid.height) == 2), discPixels());
  EXPECT_EQ(cv::countNonZero(loadLabels(p, "rec-b", 0, kGrid.width, kGrid.height) == 3), discPixels());
  EXPECT_EQ(paintedFrames(p, "rec-a"), std::vector<int>{0});
  EXPECT_EQ(paintedFrames(p, "rec-b"), std::vector<int>{0});
}

TEST(LabelStore, AnEditOfAFrameNotInMemoryIsReadAndWrittenByTheWriter) {
  test::TempDir dir;
  Project p = makeProject(dir);
  QueuedWriter writer;
  LabelStore store(p, writer);
  cv::Mat scratch(kGrid, CV_16UC1, cv::Scalar(0));
  const labels::LabelEdit e = paintDisc(scratch, 1, 40, 40, 2);
  std::vector<std::exception_ptr> done;
  store.editOnDisk("rec-b", e, false, [&](std::exception_ptr x) { done.push_back(x); });
  EXPECT_FALSE(fs::exists(labelPath(p, "rec-b", 1)));
  // Reading the frame meanwhile waits for the writer: the edit is not lost under an older file.
  EXPECT_EQ(cv::countNonZero(store.labels("rec-b", 1, kGrid) == 2), discPixels());
  ASSERT_EQ(done.size(), 1u);
  EXPECT_FALSE(done[0]);
  store.editOnDisk("rec-b", e, true, [&](std::exception_ptr x) { done.push_back(x); });  // its undo
  writer.run();
  ASSERT_EQ(done.size(), 2u);
  EXPECT_FALSE(done[1]);
  EXPECT_EQ(cv::countNonZero(store.labels("rec-b", 1, kGrid)), 0);

  // A removed recording's frame that was never painted: there is no grid to make it on.
  removeRecording(p, "rec-b");
  store.editOnDisk("rec-b", labels::LabelEdit{0, {5}, {0}, {2}}, false, [&](std::exception_ptr x) { done.push_back(x); });
  writer.run();
  ASSERT_EQ(done.size(), 3u);
  ASSERT_TRUE(done[2]);
  try {
    std::rethrow_exception(done[2]);
  } catch (const std::exception& x) {
    EXPECT_NE(std::string(x.what()).find("no longer in the project"), std::string::npos) << x.what();
  }
  EXPECT_FALSE(fs::exists(labelPath(p, "rec-b", 0)));
}

TEST(LabelStore, TheJournalTakesEveryEditAndIsCutBackOnceTheFilesHoldIt) {
  test::TempDir dir;
  const Project p = makeProject(dir);
  cv::Mat expected;
  {
    QueuedWriter writer;
    LabelStore store(p, writer);
    const LabelStore::JournalOpening o = store.openJournal();
    ASSERT_FALSE(o.recoveryFailed);
    ASSERT_FALSE(o.journalFailed);
    EXPECT_FALSE(o.recovery.recovered());
    ASSERT_TRUE(store.journaling());
    cv::Mat l = store.labels("rec-a", 0, kGrid);
    EXPECT_FALSE(store.journal("rec-a", paintDisc(l, 0, 10, 10, 2), false, kGrid));
    store.write("rec-a", 0, l);
    EXPECT_EQ(journalRecords(p), 1u);  // in the journal before the label file is written
    writer.run();
    EXPECT_EQ(journalRecords(p), 0u);  // the file holds it: cut back
    // A stroke whose write never runs (the program is killed): the journal keeps it.
    EXPECT_FALSE(store.journal("rec-a", paintDisc(l, 0, 60, 60, 3), false, kGrid));
    store.write("rec-a", 0, l);
    EXPECT_EQ(journalRecords(p), 1u);
    expected = l.clone();
  }  // the store goes without running its writer
  EXPECT_EQ(cv::countNonZero(loadLabels(p, "rec-a", 0, kGrid.width, kGrid.height) == 3), 0);
  // The next session recovers it into the label file.
  InlineWriter writer;
  LabelStore again(p, writer);
  const LabelStore::JournalOpening o = again.openJournal();
  EXPECT_TRUE(o.recovery.recovered());
  EXPECT_EQ(o.recovery.frames.at("rec-a"), std::vector<int>{0});
  EXPECT_EQ(cv::countNonZero(loadLabels(p, "rec-a", 0, kGrid.width, kGrid.height) != expected), 0);
  EXPECT_EQ(journalRecords(p), 0u);
}

TEST(LabelStore, AFailedWriteKeepsTheJournalUntilItIsWritten) {
  test::TempDir dir;
  const Project p = makeProject(dir);
  InlineWriter writer;
  LabelStore store(p, writer);
  ASSERT_FALSE(store.openJournal().journalFailed);
  fs::create_directories(dir.str("p/labels"));
  std::ofstream(labelFolder(p, "rec-a")) << "in the way";
  cv::Mat a = store.labels("rec-a", 0, kGrid), b = store.labels("rec-b", 0, kGrid);
  EXPECT_FALSE(store.journal("rec-a", paintDisc(a, 0, 10, 10, 2), false, kGrid));
  store.write("rec-a", 0, a);  // fails
  EXPECT_FALSE(store.journal("rec-b", paintDisc(b, 0, 10, 10, 3), false, kGrid));
  store.write("rec-b", 0, b);  // written, but rec-a's record must stay
  EXPECT_EQ(journalRecords(p), 2u);
  fs::remove(labelFolder(p, "rec-a"));
  EXPECT_EQ(store.flush(), 1);
  store.write("rec-b", 0, b);  // the next write with every file written cuts the journal back
  EXPECT_EQ(journalRecords(p), 0u);
  EXPECT_EQ(cv::countNonZero(loadLabels(p, "rec-a", 0, kGrid.width, kGrid.height) == 2), discPixels());
}

TEST(LabelStore, AFrameWhoseWriteFailedIsEditedInMemoryAndWrittenAgain) {
  // An undo from another recording, or a class edit, reaching a frame whose write failed changes
  // the labels in memory (the newest), not the older file under them.
  test::TempDir dir;
  const Project p = makeProject(dir);
  InlineWriter writer;
  LabelStore store(p, writer);
  int failures = 0;
  store.onWriteFailed([&](const LabelStore::Key&, const std::exception_ptr&) { ++failures; });
  fs::create_directories(dir.str("p/labels"));
  std::ofstream(labelFolder(p, "rec-a")) << "in the way";
  cv::Mat l = store.labels("rec-a", 0, kGrid);
  const labels::LabelEdit first = paintDisc(l, 0, 10, 10, 2);
  store.write("rec-a", 0, l);
  cv::Mat scratch = l.clone();
  const labels::LabelEdit second = paintDisc(scratch, 0, 80, 80, 3);
  store.forgetAll();  // another recording is shown now
  std::exception_ptr undone = std::make_exception_ptr(std::runtime_error("not called"));
  store.editOnDisk("rec-a", second, false, [&](std::exception_ptr x) { undone = x; });
  EXPECT_FALSE(undone);
  EXPECT_EQ(failures, 2);  // written again, and still refused
  const cv::Mat both = store.labels("rec-a", 0, kGrid);
  EXPECT_EQ(cv::countNonZero(both == 2), static_cast<int>(first.pixels.size()));
  EXPECT_EQ(cv::countNonZero(both == 3), static_cast<int>(second.pixels.size()));
  fs::remove(labelFolder(p, "rec-a"));
  EXPECT_EQ(store.flush(), 1);
  EXPECT_TRUE(store.unwritten().empty());
  EXPECT_EQ(cv::countNonZero(loadLabels(p, "rec-a", 0, kGrid.width, kGrid.height) != both), 0);
}

}  // namespace
}  // namespace tof::project
