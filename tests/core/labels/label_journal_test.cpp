// The label journal: records as written, a torn tail, a damaged record, a newer version, a folder
// that cannot be written, checkpoints, the flush interval, and replay onto the label files.
#include <gtest/gtest.h>
#include <zlib.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include <opencv2/core.hpp>

#include "core/error/errors.h"
#include "core/labels/label_journal.h"
#include "core/project/label_recovery.h"
#include "core/project/project.h"
#include "core/project/project_setup.h"
#include "tests/support/test_support.h"

namespace tof {
namespace {
namespace fs = std::filesystem;

constexpr int kW = 40, kH = 30;

project::Project makeProject(const test::TempDir& dir) {
  project::Project p;
  p.folder = dir.str("proj");
  p.name = "journal";
  p.recordings = {{"r1", "recordings/r1"}, {"r2", "recordings/r2"}};
  p.classes = project::classesFromNames({"background", "cup", "book"});
  project::saveProject(p);
  return p;
}

/// A square of `value` at (x, y), side `side`, on frame `frame`, as the brush records it.
labels::JournalEdit square(const std::string& id, int frame, int x, int y, int side, std::uint16_t value) {
  labels::LabelEdit e;
  e.frame = frame;
  for (int r = y; r < y + side; ++r)
    for (int c = x; c < x + side; ++c) {
      e.pixels.push_back(r * kW + c);
      e.before.push_back(0);
      e.after.push_back(value);
    }
  return labels::journalEditOf(id, kW, kH, e);
}

std::string bytesOf(const std::string& path) { return test::fileBytes(path); }
void writeBytes(const std::string& path, const std::string& b) { std::ofstream(path, std::ios::binary) << b; }

/// Byte offset of record `n` (1-based) of a journal.
std::size_t recordOffset(const std::string& bytes, int n) {
  std::size_t o = 16;
  for (int i = 1; i < n; ++i) {
    std::uint32_t len = 0;
    std::memcpy(&len, bytes.data() + o, 4);
    o += 8 + len;
  }
  return o;
}

TEST(LabelJournal, RecordsReadBackAsWrittenInRunsWithIncreasingSequence) {
  test::TempDir dir;
  const std::string path = labels::labelJournalPath(dir.str());
  {
    labels::LabelJournal j(path);
    EXPECT_EQ(j.append(square("r1", 3, 2, 2, 4, 1)), 1u);
    EXPECT_EQ(j.append(square("r1", 3, 10, 5, 3, 2)), 2u);
    EXPECT_EQ(j.append(square("r2", 0, 0, 0, 1, 0)), 3u);
  }
  const labels::JournalContents c = labels::readLabelJournal(path);
  EXPECT_EQ(c.end, labels::JournalEnd::Clean) << c.problem;
  ASSERT_EQ(c.edits.size(), 3u);
  EXPECT_EQ(c.edits[0].recordingId, "r1");
  EXPECT_EQ(c.edits[0].frame, 3);
  EXPECT_EQ(c.edits[0].runs.size(), 4u);  // four rows of four pixels
  EXPECT_EQ(c.edits[0].pixelCount(), 16u);
  EXPECT_EQ(c.edits[1].runs[0].value, 2);
  EXPECT_EQ(c.edits[2].recordingId, "r2");
  EXPECT_LT(c.edits[0].sequence, c.edits[1].sequence);
  EXPECT_LE(c.edits[0].timeMs, c.edits[2].timeMs);
  EXPECT_EQ(c.validBytes, fs::file_size(path));
}

TEST(LabelJournal, UndoRecordRestoresTheValuesBefore) {
  cv::Mat labels(kH, kW, CV_16UC1, cv::Scalar(2));
  labels::LabelEdit e = labels::paintStroke(labels, {{5, 5}, {20, 8}}, 2, 1);
  ASSERT_FALSE(e.empty());
  cv::Mat replay(kH, kW, CV_16UC1, cv::Scalar(2));
  EXPECT_TRUE(labels::applyJournalEdit(replay, labels::journalEditOf("r1", kW, kH, e)));
  EXPECT_EQ(cv::countNonZero(replay != labels), 0);
  EXPECT_TRUE(labels::applyJournalEdit(replay, labels::journalEditOf("r1", kW, kH, e, true)));
  EXPECT_EQ(cv::countNonZero(replay != 2), 0);
}

TEST(LabelJournal, TornTailIsDroppedAndTheJournalGoesOnAfterTheWholeRecords) {
  test::TempDir dir;
  const std::string path = labels::labelJournalPath(dir.str());
  {
    labels::LabelJournal j(path);
    for (int i = 0; i < 3; ++i) j.append(square("r1", 0, i * 5, 0, 4, 1));
  }
  const std::string whole = bytesOf(path);
  // A kill in the middle of the third record: every length of a cut is read the same way.
  for (std::size_t cut = recordOffset(whole, 3) + 1; cut < whole.size(); cut += 7) {
    writeBytes(path, whole.substr(0, cut));
    const labels::JournalContents c = labels::readLabelJournal(path);
    ASSERT_EQ(c.end, labels::JournalEnd::TornTail) << cut;
    EXPECT_EQ(c.edits.size(), 2u);
    EXPECT_EQ(c.validBytes, recordOffset(whole, 3));
  }
  {
    labels::LabelJournal j(path);  // cuts the tail, goes on from sequence 2
    EXPECT_EQ(j.recordCount(), 2u);
    EXPECT_EQ(j.append(square("r1", 1, 0, 0, 2, 2)), 3u);
  }
  const labels::JournalContents c = labels::readLabelJournal(path);
  EXPECT_EQ(c.end, labels::JournalEnd::Clean) << c.problem;
  ASSERT_EQ(c.edits.size(), 3u);
  EXPECT_EQ(c.edits[2].frame, 1);
}

TEST(LabelJournal, BadChecksumStopsReplayAndTheJournalIsKeptAside) {
  test::TempDir dir;
  project::Project p = makeProject(dir);
  const std::string path = labels::labelJournalPath(p.folder);
  {
    labels::LabelJournal j(path);
    j.append(square("r1", 0, 0, 0, 4, 1));
    j.append(square("r1", 0, 10, 10, 4, 2));
    j.append(square("r1", 1, 0, 0, 4, 2));
  }
  std::string b = bytesOf(path);
  b[recordOffset(b, 2) + 30] ^= 0x5a;  // a bit flip inside record 2's payload
  writeBytes(path, b);
  const labels::JournalContents c = labels::readLabelJournal(path);
  EXPECT_EQ(c.end, labels::JournalEnd::BadChecksum);
  EXPECT_EQ(c.edits.size(), 1u);
  EXPECT_NE(c.problem.find("record 2"), std::string::npos) << c.problem;
  EXPECT_NE(c.problem.find("checksum"), std::string::npos) << c.problem;

  const project::LabelRecovery r = project::recoverLabelJournal(p);
  EXPECT_EQ(r.edits, 1u);  // record 1 only; nothing after the damaged one
  const cv::Mat l = project::loadPaintedLabels(p, "r1", 0);
  EXPECT_EQ(cv::countNonZero(l == 1), 16);
  EXPECT_EQ(cv::countNonZero(l == 2), 0);
  EXPECT_FALSE(project::hasLabels(p, "r1", 1));
  ASSERT_FALSE(r.keptAside.empty());
  EXPECT_EQ(bytesOf(r.keptAside), b);  // the damaged journal is kept as it was
  EXPECT_FALSE(fs::exists(path));
}

TEST(LabelJournal, RecordFromANewerVersionIsNotReadNorLost) {
  test::TempDir dir;
  project::Project p = makeProject(dir);
  const std::string path = labels::labelJournalPath(p.folder);
  {
    labels::LabelJournal j(path);
    j.append(square("r1", 0, 0, 0, 3, 1));
    j.append(square("r1", 0, 5, 5, 3, 2));
  }
  std::string b = bytesOf(path);
  const std::size_t o = recordOffset(b, 2);
  std::uint32_t len = 0;
  std::memcpy(&len, b.data() + o, 4);
  b[o + 8] = 2;  // record version 2, with a checksum that matches
  const std::uint32_t crc = static_cast<std::uint32_t>(::crc32(0, reinterpret_cast<const Bytef*>(b.data() + o + 8), len));
  std::memcpy(b.data() + o + 4, &crc, 4);
  writeBytes(path, b);
  const labels::JournalContents c = labels::readLabelJournal(path);
  EXPECT_EQ(c.end, labels::JournalEnd::NewerVersion);
  EXPECT_EQ(c.edits.size(), 1u);
  EXPECT_NE(c.problem.find("newer version"), std::string::npos) << c.problem;
  EXPECT_NE(c.problem.find("record version 2"), std::string::npos) << c.problem;

  // A journal whose format is newer: not read at all.
  std::string h = b;
  h[8] = 9;
  writeBytes(path + ".v9", h);
  const labels::JournalContents v9 = labels::readLabelJournal(path + ".v9");
  EXPECT_EQ(v9.end, labels::JournalEnd::NewerVersion);
  EXPECT_TRUE(v9.edits.empty());
  EXPECT_NE(v9.problem.find("journal format 9"), std::string::npos) << v9.problem;
  fs::remove(path + ".v9");

  // Opening it for appending sets it aside with its unread record; the new journal starts empty.
  {
    labels::LabelJournal j(path);
    EXPECT_EQ(j.recordCount(), 0u);
  }
  int aside = 0;
  for (const auto& f : fs::directory_iterator(fs::path(path).parent_path()))
    if (f.path().filename().string().rfind("labels.journal.unread-", 0) == 0) {
      ++aside;
      EXPECT_EQ(bytesOf(f.path().string()), b);
    }
  EXPECT_EQ(aside, 1);
}

TEST(LabelJournal, UnwritableFolderIsRefusedWithItsNameAndLabelsStillSave) {
  test::TempDir dir;
  project::Project p = makeProject(dir);
  // .journal is a file where the folder should be (root ignores permission bits; this it cannot).
  writeBytes((fs::path(p.folder) / ".journal").string(), "in the way");
  try {
    labels::LabelJournal j(labels::labelJournalPath(p.folder));
    FAIL() << "opened a journal under a file";
  } catch (const WriteError& e) {
    EXPECT_NE(std::string(e.what()).find(".journal"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("label journal"), std::string::npos) << e.what();
  }
  cv::Mat labels(kH, kW, CV_16UC1, cv::Scalar(0));
  labels::paintStroke(labels, {{3, 3}}, 1, 2);
  project::saveLabels(p, "r1", 0, labels);  // painting is saved as before, without the journal
  EXPECT_EQ(cv::countNonZero(project::loadPaintedLabels(p, "r1", 0) != labels), 0);
  const project::LabelRecovery r = project::recoverLabelJournal(p);  // no journal there: nothing, no error
  EXPECT_EQ(r.end, labels::JournalEnd::NoFile);
}

TEST(LabelJournal, ASecondWriterIsRefusedAndRecoveryLeavesAHeldJournalAlone) {
  // Two workbench windows on one project: the second neither writes nor replays the first's journal.
  test::TempDir dir;
  project::Project p = makeProject(dir);
  const std::string path = labels::labelJournalPath(p.folder);
  labels::LabelJournal first(path);
  first.append(square("r1", 0, 0, 0, 4, 1));
  try {
    labels::LabelJournal second(path);
    FAIL() << "a second writer opened the journal";
  } catch (const WriteError& e) {
    EXPECT_NE(std::string(e.what()).find("in use by another ToF Workbench"), std::string::npos) << e.what();
  }
  const project::LabelRecovery r = project::recoverLabelJournal(p);
  EXPECT_TRUE(r.inUse);
  EXPECT_FALSE(r.recovered());
  EXPECT_FALSE(project::hasLabels(p, "r1", 0));
  EXPECT_EQ(labels::readLabelJournal(path).edits.size(), 1u);  // still the first window's
  first.append(square("r1", 0, 5, 5, 4, 2));
  EXPECT_EQ(labels::readLabelJournal(path).edits.size(), 2u);
}

TEST(LabelJournal, ReplayIsIdempotentAndGivesTheSameLabelsFromAnySavedState) {
  test::TempDir dir;
  project::Project p = makeProject(dir);
  const std::string path = labels::labelJournalPath(p.folder);
  std::vector<labels::JournalEdit> edits;
  for (int i = 0; i < 12; ++i) edits.push_back(square(i % 3 ? "r1" : "r2", i % 2, (i * 7) % 30, (i * 5) % 20, 6, static_cast<std::uint16_t>(1 + i % 2)));
  edits.push_back(labels::journalEditOf("r1", kW, kH, [] {  // an erase over earlier paint
    labels::LabelEdit e;
    e.frame = 1;
    for (int i = 0; i < kW * kH; i += 3) e.pixels.push_back(i), e.before.push_back(1), e.after.push_back(0);
    return e;
  }()));
  {
    labels::LabelJournal j(path);
    for (const labels::JournalEdit& e : edits) j.append(e);
  }
  const std::string journal = bytesOf(path);
  // What the painting gave, frame by frame.
  std::map<std::pair<std::string, int>, cv::Mat> expected;
  for (const labels::JournalEdit& e : edits) {
    cv::Mat& m = expected[{e.recordingId, e.frame}];
    if (m.empty()) m = cv::Mat::zeros(kH, kW, CV_16UC1);
    labels::applyJournalEdit(m, e);
  }
  auto check = [&](const char* when) {
    for (const auto& [key, m] : expected) {
      ASSERT_TRUE(project::hasLabels(p, key.first, key.second)) << when;
      EXPECT_EQ(cv::countNonZero(project::loadPaintedLabels(p, key.first, key.second) != m), 0) << when << ": " << key.first << " " << key.second;
    }
  };
  const project::LabelRecovery first = project::recoverLabelJournal(p);
  EXPECT_EQ(first.records, edits.size());
  EXPECT_EQ(first.frames.at("r1"), (std::vector<int>{0, 1}));
  EXPECT_EQ(first.frames.at("r2"), (std::vector<int>{0, 1}));
  EXPECT_FALSE(fs::exists(path));  // emptied once applied
  EXPECT_NE(first.summary().find("frames 0, 1 of r1"), std::string::npos) << first.summary();
  check("first replay");

  writeBytes(path, journal);  // the same journal again (a kill before it was emptied)
  const project::LabelRecovery again = project::recoverLabelJournal(p);
  EXPECT_EQ(again.edits, 0u) << again.summary();
  EXPECT_FALSE(again.recovered());
  check("second replay");

  // The label files as saved half way through the painting, then the whole journal.
  for (const auto& [key, m] : expected) fs::remove(project::labelPath(p, key.first, key.second));
  std::map<std::pair<std::string, int>, cv::Mat> half;
  for (std::size_t i = 0; i < edits.size() / 2; ++i) {
    cv::Mat& m = half[{edits[i].recordingId, edits[i].frame}];
    if (m.empty()) m = cv::Mat::zeros(kH, kW, CV_16UC1);
    labels::applyJournalEdit(m, edits[i]);
  }
  for (const auto& [key, m] : half) project::saveLabels(p, key.first, key.second, m);
  writeBytes(path, journal);
  EXPECT_TRUE(project::recoverLabelJournal(p).recovered());
  check("replay over a half-saved state");
}

TEST(LabelJournal, CheckpointKeepsOnlyTheRecordsAfterItAndAppendsGoOn) {
  test::TempDir dir;
  const std::string path = labels::labelJournalPath(dir.str());
  labels::LabelJournal j(path);
  for (int i = 0; i < 5; ++i) j.append(square("r1", i, 0, 0, 2, 1));
  j.checkpoint(3);
  labels::JournalContents c = labels::readLabelJournal(path);
  ASSERT_EQ(c.end, labels::JournalEnd::Clean) << c.problem;
  ASSERT_EQ(c.edits.size(), 2u);
  EXPECT_EQ(c.edits[0].sequence, 4u);
  EXPECT_EQ(c.edits[0].frame, 3);
  EXPECT_EQ(j.append(square("r1", 9, 0, 0, 2, 1)), 6u);
  j.checkpoint(6);
  c = labels::readLabelJournal(path);
  EXPECT_EQ(c.end, labels::JournalEnd::Clean);
  EXPECT_TRUE(c.edits.empty());
  EXPECT_EQ(fs::file_size(path), 16u);  // the header alone
  j.append(square("r1", 2, 0, 0, 2, 1));
  EXPECT_EQ(labels::readLabelJournal(path).edits.size(), 1u);
}

TEST(LabelJournal, CheckpointsWhileAppendingKeepEveryLaterRecord) {
  // The writing lane checkpoints while the GUI thread paints: nothing appended meanwhile is lost.
  test::TempDir dir;
  const std::string path = labels::labelJournalPath(dir.str());
  labels::LabelJournal j(path);
  constexpr int kAppends = 3000;
  std::thread painter([&] {
    for (int i = 0; i < kAppends; ++i) {
      j.append(square("r1", i % 4, i % 30, i % 20, 3, static_cast<std::uint16_t>(1 + i % 3)));
      std::this_thread::sleep_for(std::chrono::microseconds(100));  // a brush's pace, so checkpoints overlap it
    }
  });
  std::uint64_t last = 0;
  int checkpoints = 0;
  while (j.lastSequence() < static_cast<std::uint64_t>(kAppends)) {
    const std::uint64_t s = j.lastSequence();
    if (s > last + 5) {
      j.checkpoint(s - 5);  // the label files hold all but the newest few
      last = s - 5;
      ++checkpoints;
    }
  }
  painter.join();
  const labels::JournalContents c = labels::readLabelJournal(path);
  ASSERT_EQ(c.end, labels::JournalEnd::Clean) << c.problem;
  ASSERT_EQ(c.edits.size(), kAppends - last) << checkpoints << " checkpoints";
  for (std::size_t i = 0; i < c.edits.size(); ++i) ASSERT_EQ(c.edits[i].sequence, last + 1 + i);
  EXPECT_GT(checkpoints, 3);
  EXPECT_EQ(j.recordCount(), c.edits.size());
}

TEST(LabelJournal, FlushesAtMostOncePerIntervalWhilePainting) {
  test::TempDir dir;
  const int interval = 100;
  labels::LabelJournal j(labels::labelJournalPath(dir.str()), interval);
  const auto start = std::chrono::steady_clock::now();
  int appended = 0;
  while (std::chrono::steady_clock::now() - start < std::chrono::milliseconds(650)) {
    j.append(square("r1", 0, appended % 30, 0, 3, 1));
    ++appended;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));  // a brush's mouse events
  }
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - start).count();
  const std::uint64_t syncs = j.syncCount();
  EXPECT_GT(appended, 50);
  EXPECT_GE(syncs, 1u);  // it does flush while painting
  EXPECT_LE(syncs, static_cast<std::uint64_t>(ms / interval + 1)) << appended << " appends in " << ms << " ms";
}

}  // namespace
}  // namespace tof
