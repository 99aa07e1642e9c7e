// Issue 21 item 5: a full disk during import, export, label save and model save leaves the
// previous state as it was (every file byte for byte, no half-written or temporary file) and
// the error names what and where.
//
// Two ways to fill the disk, each test run with both:
// - FileSizeLimit: setrlimit(RLIMIT_FSIZE) with SIGXFSZ ignored, so a write past the limit
//   fails with EFBIG ("File too large") as a full disk fails with ENOSPC. Works on any machine.
// - FullTmpfs: a small tmpfs mounted for the test and filled up to a few pages, so the write
//   fails with ENOSPC ("No space left on device") partway. Needs mount rights (root in a
//   container may lack them): skipped with a message where mounting fails.
// The class edit runs where hard links are impossible too (a seccomp filter on its thread makes
// link(2) fail as FAT does), so that it meets the full disk in its copy of the old label files.
#include <gtest/gtest.h>
#include <linux/audit.h>
#include <linux/filter.h>
#include <linux/seccomp.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstring>
#include <exception>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include "core/io/image_io.h"
#include <random>
#include <string>
#include <thread>

#include "core/error/errors.h"
#include "core/forest/model_file.h"
#include "core/forest/model_history.h"
#include "core/importers/import_plan.h"
#include "core/io/recording.h"
#include "core/labels/class_table.h"
#include "core/labels/label_journal.h"
#include "core/project/class_edits.h"
#include "core/project/label_export.h"
#include "core/project/project.h"
#include "core/project/project_setup.h"
#include "tests/support/test_support.h"

namespace fs = std::filesystem;

namespace tof {
namespace {

// Writes past `bytes` of a file fail with EFBIG for as long as this lives.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    getrlimit(RLIMIT_FSIZE, &old_);
    oldHandler_ = ::signal(SIGXFSZ, SIG_IGN);
    rlimit r = old_;
    r.rlim_cur = bytes;
    ok_ = setrlimit(RLIMIT_FSIZE, &r) == 0;
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &old_);
    ::signal(SIGXFSZ, oldHandler_);
  }
  bool ok() const { return ok_; }

 private:
  rlimit old_{};
  sighandler_t oldHandler_ = SIG_DFL;
  bool ok_ = false;
};

constexpr const char* kFiller = ".disk-full-filler";

// A tmpfs of `bytes` at `dir`, unmounted (lazily) when this goes.
class SmallTmpfs {
 public:
  SmallTmpfs(const fs::path& dir, std::size_t bytes) : dir_(dir) {
    fs::create_directories(dir);
    const std::string options = "size=" + std::to_string(bytes) + ",mode=0755";
    if (::mount("tmpfs", dir.c_str(), "tmpfs", MS_NOSUID | MS_NODEV, options.c_str()) == 0)
      mounted_ = true;
    else
      why_ = std::strerror(errno);
  }
  ~SmallTmpfs() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }
  const std::string& why() const { return why_; }
  // Fills the file system, then gives back `free` bytes (whole pages).
  void fill(std::size_t free) {
    const std::string filler = (dir_ / kFiller).string();
    const int fd = ::open(filler.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ASSERT_GE(fd, 0) << std::strerror(errno);
    const std::string block(65536, 'x');
    off_t size = 0;
    for (;;) {
      const ssize_t n = ::write(fd, block.data(), block.size());
      if (n <= 0) break;
      size += n;
    }
    ASSERT_EQ(errno, ENOSPC);
    ASSERT_EQ(::ftruncate(fd, std::max<off_t>(0, size - static_cast<off_t>(free))), 0);
    ::close(fd);
  }

 private:
  fs::path dir_;
  bool mounted_ = false;
  std::string why_;
};

// Every file under root (hidden ones too), path -> bytes; the tmpfs filler left out.
std::map<std::string, std::string> snapshot(const fs::path& root) {
  std::map<std::string, std::string> files;
  if (!fs::exists(root)) return files;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    const std::string rel = fs::relative(e.path(), root).string();
    if (rel == kFiller) continue;
    files[rel + (e.is_directory() ? "/" : "")] = e.is_regular_file() ? test::fileBytes(e.path()) : std::string();
  }
  return files;
}

enum class Fill { FileSizeLimit, FullTmpfs };

// One scenario: `prepare` makes the previous state under root (the disk not yet full), `act`
// is the operation that meets the full disk. `limit` is the file size limit, `free` the bytes
// left on the tmpfs; `named` must appear in the message.
struct Scenario {
  std::function<void(const fs::path& root)> prepare;
  std::function<void(const fs::path& root)> act;
  std::function<std::string(const fs::path& root)> named;
  rlim_t limit = 4096;
  std::size_t free = 0;
  /// Further checks of the state after the failure, while the files are still there.
  std::function<void(const fs::path& root)> after;
};

void runDiskFull(const Scenario& s, Fill fill) {
  test::TempDir dir;
  const fs::path root = dir.path() / "disk";
  std::unique_ptr<SmallTmpfs> tmpfs;
  if (fill == Fill::FullTmpfs) {
    tmpfs = std::make_unique<SmallTmpfs>(root, 64u << 20);
    if (!tmpfs->mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (" << tmpfs->why() << "): the FileSizeLimit run covers this";
  } else {
    fs::create_directories(root);
  }
  s.prepare(root);
  const auto before = snapshot(root);
  ASSERT_FALSE(before.empty());
  std::string message;
  {
    std::unique_ptr<FileSizeLimit> limit;
    if (fill == Fill::FileSizeLimit) {
      limit = std::make_unique<FileSizeLimit>(s.limit);
      ASSERT_TRUE(limit->ok()) << std::strerror(errno);
    } else {
      tmpfs->fill(s.free);
      if (::testing::Test::HasFatalFailure()) return;
    }
    try {
      s.act(root);
      if (::testing::Test::IsSkipped()) return;  // the act could not set up what it needs
      ADD_FAILURE() << "the operation succeeded on a full disk";
    } catch (const WriteError& e) {
      message = e.what();
    }
  }
  if (tmpfs) fs::remove(root / kFiller);
  const std::string named = s.named(root);
  EXPECT_NE(message.find(named), std::string::npos) << "the message must name " << named << ": " << message;
  EXPECT_EQ(message.find(".partial"), std::string::npos) << "the message must not name a hidden staging folder: " << message;
  EXPECT_NE(message.find(fill == Fill::FileSizeLimit ? "File too large" : "No space left on device"), std::string::npos)
      << "the message must say why: " << message;
  const auto after = snapshot(root);
  for (const auto& [file, bytes] : after) {
    const auto was = before.find(file);
    if (was == before.end())
      ADD_FAILURE() << "left behind: " << file;
    else
      EXPECT_TRUE(was->second == bytes) << "changed: " << file;
  }
  for (const auto& [file, bytes] : before) EXPECT_TRUE(after.count(file)) << "lost: " << file;
  if (s.after) s.after(root);
  std::printf("%s: %s\n", fill == Fill::FileSizeLimit ? "file size limit" : "full tmpfs", message.c_str());
}

// Labels of noise: a PNG that does not compress to nothing (about 160 KB at 640x480).
cv::Mat noiseLabels(unsigned seed) {
  cv::Mat l(480, 640, CV_16UC1);
  std::mt19937 rng(seed);
  for (int v = 0; v < l.rows; ++v)
    for (int u = 0; u < l.cols; ++u) l.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(rng() % 4);
  return l;
}

project::Project testProject(const fs::path& root) {
  project::Project p;
  p.folder = (root / "project").string();
  p.name = "disk full";
  p.recordings = {{"rec", "recordings/rec"}};
  p.classes.add(labels::ClassInfo{1, "cup", {200, 30, 30}});
  p.classes.add(labels::ClassInfo{2, "bowl", {30, 30, 200}});
  p.classes.add(labels::ClassInfo{3, "table", {30, 200, 30}});
  return p;
}

// --------------------------------------------------------------------------- label save

Scenario labelSave() {
  Scenario s;
  s.prepare = [](const fs::path& root) {
    const project::Project p = testProject(root);
    project::saveProject(p);
    project::saveLabels(p, "rec", 3, noiseLabels(1));
    project::saveLabels(p, "rec", 4, noiseLabels(2));
  };
  s.act = [](const fs::path& root) { project::saveLabels(testProject(root), "rec", 3, noiseLabels(3)); };
  s.named = [](const fs::path& root) { return project::labelPath(testProject(root), "rec", 3); };
  s.limit = 16384;
  s.free = 16384;
  return s;
}

TEST(DiskFull, LabelSaveKeepsTheFramesPreviousLabels) { runDiskFull(labelSave(), Fill::FileSizeLimit); }
TEST(DiskFull, LabelSaveKeepsTheFramesPreviousLabelsOnAFullTmpfs) { runDiskFull(labelSave(), Fill::FullTmpfs); }

// --------------------------------------------------------------------------- model save

std::shared_ptr<forest::PixelModel> treeModel(int depth, long pixels) {
  auto m = std::make_shared<forest::PixelModel>();
  m->spec = features::presetSpec("texture-0.1");
  m->classes.add(labels::ClassInfo{1, "cup", {200, 30, 30}});
  m->classes.add(labels::ClassInfo{2, "bowl", {30, 30, 200}});
  m->functions.resize(1);
  // A full binary tree of `depth` levels: 2^depth - 1 nodes, the leaves alternating classes.
  forest::Tree t;
  const int inner = (1 << (depth - 1)) - 1, total = (1 << depth) - 1;
  for (int i = 0; i < total; ++i) {
    if (i < inner)
      t.nodes.push_back(forest::Node{0, 0.5f + 0.001f * static_cast<float>(i), 2 * i + 1, 2 * i + 2, -1});
    else {
      t.nodes.push_back(forest::Node{-1, 0, -1, -1, static_cast<int>(t.leaves.size())});
      t.leaves.push_back(t.leaves.size() % 2 ? std::vector<float>{0.25f, 0.75f} : std::vector<float>{0.75f, 0.25f});
    }
  }
  m->forest = forest::RandomForest::fromTrees(2, 1, {t});
  m->provenance.createdUtc = "2026-12-24T07:00:00Z";
  m->provenance.dataDigest = "xxh3:0000000000000000";
  m->provenance.trainingPixels = pixels;
  return m;
}

// Export Model over an earlier export: the model and its card are replaced together or not at all.
Scenario modelExport() {
  Scenario s;
  s.prepare = [](const fs::path& root) {
    fs::create_directories(root / "exported");
    forest::exportModelWithCard(*treeModel(4, 1000), (root / "exported" / "cups.tofforest").string());
  };
  s.act = [](const fs::path& root) { forest::exportModelWithCard(*treeModel(9, 2000), (root / "exported" / "cups.tofforest").string()); };
  s.named = [](const fs::path& root) { return (root / "exported" / "cups.tofforest").string(); };
  s.limit = 8192;  // the new model is about 60 KB
  // On the tmpfs: room for the new model (about 60 KB) but not its card as well.
  s.free = 0;
  return s;
}

TEST(DiskFull, ModelExportKeepsThePreviousModelAndCard) { runDiskFull(modelExport(), Fill::FileSizeLimit); }
TEST(DiskFull, ModelExportKeepsThePreviousModelAndCardOnAFullTmpfs) {
  Scenario s = modelExport();
  // Measure the new model's size, then leave room for it and not for its card.
  test::TempDir scratch;
  const std::string probe = scratch.str("probe.tofforest");
  forest::writePixelModel(*treeModel(9, 2000), probe);
  s.free = (fs::file_size(probe) + 4095) / 4096 * 4096;
  s.named = [](const fs::path& root) { return (root / "exported" / "cups.tofforest").string() + ": cannot export its card"; };
  runDiskFull(s, Fill::FullTmpfs);
}

// Training in a project: the model goes into PROJECT/models; the models there stay as they were.
Scenario modelSaveInProject() {
  Scenario s;
  s.prepare = [](const fs::path& root) {
    project::saveProject(testProject(root));
    forest::ModelHistory h = forest::ModelHistory::load((root / "project").string());
    h.add(treeModel(4, 1000), 10.0, false, "test", 1798095600000).run();
  };
  s.act = [](const fs::path& root) {
    forest::ModelHistory h = forest::ModelHistory::load((root / "project").string());
    h.add(treeModel(9, 2000), 10.0, false, "test", 1798095660000).run();
  };
  s.named = [](const fs::path& root) { return (root / "project" / "models").string(); };
  s.limit = 8192;
  s.free = 8192;
  return s;
}

TEST(DiskFull, ModelSaveInTheProjectKeepsItsModels) { runDiskFull(modelSaveInProject(), Fill::FileSizeLimit); }
TEST(DiskFull, ModelSaveInTheProjectKeepsItsModelsOnAFullTmpfs) { runDiskFull(modelSaveInProject(), Fill::FullTmpfs); }

// --------------------------------------------------------------------------- export

// Export Labels over an earlier export of the same recording.
Scenario labelExport() {
  Scenario s;
  s.prepare = [](const fs::path& root) {
    const project::Project p = testProject(root);
    project::saveProject(p);
    for (int i = 0; i < 6; ++i) project::saveLabels(p, "rec", i, noiseLabels(10 + static_cast<unsigned>(i)));
    project::exportLabelImages(p, "rec", 6, 640, 480, (root / "export").string(), false);
    project::saveLabels(p, "rec", 2, noiseLabels(99));  // painted since
  };
  s.act = [](const fs::path& root) { project::exportLabelImages(testProject(root), "rec", 6, 640, 480, (root / "export").string(), true); };
  s.named = [](const fs::path& root) { return (root / "export").string(); };
  s.limit = 16384;
  s.free = 3 * 160 * 1024;  // about three of the six label images
  return s;
}

TEST(DiskFull, LabelExportKeepsThePreviousExport) { runDiskFull(labelExport(), Fill::FileSizeLimit); }
TEST(DiskFull, LabelExportKeepsThePreviousExportOnAFullTmpfs) { runDiskFull(labelExport(), Fill::FullTmpfs); }

// --------------------------------------------------------------------------- import

// Import of 8 RGB-D frames (16-bit depth and colour PNGs of noise, about 600 KB and 900 KB)
// into the project's recordings folder, where an earlier import is.
std::string writeImportSource(const fs::path& root) {
  const fs::path src = root / "source";
  fs::create_directories(src / "depth");
  fs::create_directories(src / "colour");
  std::mt19937 rng(4);
  for (int i = 0; i < 8; ++i) {
    cv::Mat depth(480, 640, CV_16UC1), colour(480, 640, CV_8UC3);
    for (int v = 0; v < 480; ++v)
      for (int u = 0; u < 640; ++u) {
        depth.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(800 + rng() % 2000);
        colour.at<cv::Vec3b>(v, u) = cv::Vec3b(static_cast<uchar>(rng()), static_cast<uchar>(rng()), static_cast<uchar>(rng()));
      }
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", i);
    io::writeImageAtomic((src / "depth" / name).string(), depth);
    io::writeImageAtomic((src / "colour" / name).string(), colour);
  }
  return src.string();
}

importers::ImportPlan importPlan(const fs::path& root, int frames) {
  importers::ImportOptions o;
  o.format = "images";
  o.depthPattern = "depth/*.png";
  o.colourPattern = "colour/*.png";
  o.intrinsics = Intrinsics{525, 525, 319.5, 239.5};
  o.depthScale = 0.001;
  o.maxFrames = frames;
  return importers::planImport((root / "source").string(), o);
}

Scenario import(bool overwrite) {
  Scenario s;
  s.prepare = [](const fs::path& root) {
    writeImportSource(root);
    project::saveProject(testProject(root));
    fs::create_directories(root / "project" / "recordings");
    importers::importRecording(importPlan(root, 2), (root / "project" / "recordings" / "rec").string());
  };
  s.act = [overwrite](const fs::path& root) {
    importers::importRecording(importPlan(root, 8), (root / "project" / "recordings" / (overwrite ? "rec" : "new")).string(), overwrite);
  };
  s.named = [overwrite](const fs::path& root) { return (root / "project" / "recordings" / (overwrite ? "rec" : "new")).string(); };
  s.limit = 65536;
  s.free = 4 * 1024 * 1024;  // a few frames
  return s;
}

TEST(DiskFull, ImportLeavesNothingAndKeepsTheProject) { runDiskFull(import(false), Fill::FileSizeLimit); }
TEST(DiskFull, ImportLeavesNothingAndKeepsTheProjectOnAFullTmpfs) { runDiskFull(import(false), Fill::FullTmpfs); }
TEST(DiskFull, ImportOverAnEarlierImportKeepsIt) { runDiskFull(import(true), Fill::FileSizeLimit); }
TEST(DiskFull, ImportOverAnEarlierImportKeepsItOnAFullTmpfs) { runDiskFull(import(true), Fill::FullTmpfs); }

// --------------------------------------------------------------------------- label journal

// An edit of `runs` one-pixel runs on frame 3 of "rec" (640x480): 10 bytes a run in the journal.
labels::JournalEdit journalEdit(int runs, std::uint16_t value) {
  labels::JournalEdit e;
  e.recordingId = "rec";
  e.frame = 3;
  e.width = 640;
  e.height = 480;
  for (int i = 0; i < runs; ++i) e.runs.push_back({static_cast<std::uint32_t>(7 * i), 1, value});
  return e;
}

std::string journalFile(const fs::path& root) { return labels::labelJournalPath(testProject(root).folder); }

// The journal open while painting: made before the disk fills, written to when it is full.
struct OpenJournal {
  std::unique_ptr<labels::LabelJournal> journal;
};

// The journal file holds the edits of `values`, whole and in order.
void expectJournalHolds(const std::string& path, const std::vector<std::uint16_t>& values) {
  const labels::JournalContents c = labels::readLabelJournal(path);
  EXPECT_EQ(c.end, labels::JournalEnd::Clean) << c.problem;
  ASSERT_EQ(c.edits.size(), values.size());
  for (size_t i = 0; i < values.size(); ++i) EXPECT_EQ(c.edits[i].runs.front().value, values[i]);
}

// Before the disk fills: the project, and its journal open with an edit of `runs[i]` runs of
// class i + 1 for each i, on the disk.
void openJournalHolding(OpenJournal& open, const fs::path& root, const std::vector<int>& runs) {
  project::saveProject(testProject(root));
  open.journal = std::make_unique<labels::LabelJournal>(journalFile(root));
  for (size_t i = 0; i < runs.size(); ++i) open.journal->append(journalEdit(runs[i], static_cast<std::uint16_t>(i + 1)));
  open.journal->sync();
}

// A stroke's record that meets the full disk: append throws, the journal file keeps exactly the
// records before it (a half record is cut off again), and the journal goes on counting from them.
Scenario journalAppend() {
  auto open = std::make_shared<OpenJournal>();
  Scenario s;
  s.prepare = [open](const fs::path& root) { openJournalHolding(*open, root, {40, 40, 40}); };
  // 2,000 runs: a 20 KB record, past the 4 KiB file size limit and the 16 KiB left on the tmpfs
  s.act = [open](const fs::path&) { open->journal->append(journalEdit(2000, 2)); };
  s.named = [](const fs::path& root) { return journalFile(root); };
  s.limit = 4096;
  s.free = 16384;
  s.after = [open](const fs::path& root) {
    EXPECT_EQ(open->journal->lastSequence(), 3u) << "the failed append must not take a sequence";
    EXPECT_EQ(open->journal->recordCount(), 3u);
    expectJournalHolds(journalFile(root), {1, 2, 3});
    open->journal.reset();  // closed before its folder goes
  };
  return s;
}

TEST(DiskFull, LabelJournalAppendKeepsTheRecordsBefore) { runDiskFull(journalAppend(), Fill::FileSizeLimit); }
TEST(DiskFull, LabelJournalAppendKeepsTheRecordsBeforeOnAFullTmpfs) { runDiskFull(journalAppend(), Fill::FullTmpfs); }

// A checkpoint (the label files saved: the records they hold dropped) that meets the full disk:
// the journal is as it was, every record still there to replay.
Scenario journalCheckpoint() {
  auto open = std::make_shared<OpenJournal>();
  Scenario s;
  s.prepare = [open](const fs::path& root) { openJournalHolding(*open, root, {40, 2000, 2000}); };  // 20 KB each after the first
  // what is kept (two 20 KB records) is rewritten into a new file: past the limit or the space left
  s.act = [open](const fs::path&) { open->journal->checkpoint(1); };
  s.named = [](const fs::path& root) { return journalFile(root); };
  s.limit = 4096;
  s.free = 8192;
  s.after = [open](const fs::path& root) {
    expectJournalHolds(journalFile(root), {1, 2, 3});
    open->journal.reset();
  };
  return s;
}

TEST(DiskFull, LabelJournalCheckpointKeepsEveryRecord) { runDiskFull(journalCheckpoint(), Fill::FileSizeLimit); }
TEST(DiskFull, LabelJournalCheckpointKeepsEveryRecordOnAFullTmpfs) { runDiskFull(journalCheckpoint(), Fill::FullTmpfs); }

// --------------------------------------------------------------------------- class edit

// Runs `work` on a thread of its own whose link(2) and linkat(2) fail with EPERM, as on a FAT
// file system (a seccomp filter belongs to the thread that installs it and goes with it), and
// rethrows what it threw. Skips the test where the filter cannot be installed.
void withoutHardLinks(const std::function<void()>& work) {
#if defined(__x86_64__) && defined(__NR_link)
  std::string refused;
  std::exception_ptr thrown;
  std::thread([&] {
    sock_filter filter[] = {
        BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(seccomp_data, arch)),
        BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, AUDIT_ARCH_X86_64, 1, 0),
        BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ALLOW),
        BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(seccomp_data, nr)),
        BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, __NR_link, 2, 0),
        BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, __NR_linkat, 1, 0),
        BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ALLOW),
        BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ERRNO | (EPERM & SECCOMP_RET_DATA)),
    };
    sock_fprog program{static_cast<unsigned short>(sizeof filter / sizeof filter[0]), filter};
    if (::prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0 || ::prctl(PR_SET_SECCOMP, SECCOMP_MODE_FILTER, &program) != 0) {
      refused = std::strerror(errno);
      return;
    }
    try {
      work();
    } catch (...) {
      thrown = std::current_exception();
    }
  }).join();
  if (!refused.empty()) GTEST_SKIP() << "cannot install a seccomp filter here (" << refused << ")";
  if (thrown) std::rethrow_exception(thrown);
#else
  (void)work;
  GTEST_SKIP() << "the seccomp filter refusing hard links is written for x86-64 only";
#endif
}

// Frame 3's labels after classes 2 and 3 are merged into 1: values 0 and 1 only, so their PNG is
// about half the size of the old one's.
cv::Mat mergedLabels(cv::Mat labels) {
  labels.setTo(1, labels >= 2);
  return labels;
}

std::size_t pngBytes(const cv::Mat& labels) { return io::encodeImage(labels, ".png").size(); }

// A class edit (classes 2 and 3 merged into 1) where hard links are impossible: the old label
// files are kept as copies, and the disk has room for frame 3's new labels but not for the copy
// of its old ones. The message names the label file and says why; every file is as it was
// (both frames' labels, project.json with its three classes).
Scenario classEdit() {
  Scenario s;
  s.prepare = labelSave().prepare;  // frames 3 and 4: noise of values 0 to 3, about 160 KB each
  s.act = [](const fs::path& root) {
    withoutHardLinks([&] { project::remapClasses(testProject(root), {2, 3}, 1, labels::ClassTable{}); });
  };
  s.named = [](const fs::path& root) { return project::labelPath(testProject(root), "rec", 3); };
  const std::size_t before = pngBytes(noiseLabels(1)), after = pngBytes(mergedLabels(noiseLabels(1)));
  // The file size limit lets the new file through and stops the copy; the tmpfs has room for
  // the new file (and its temporary name's page rounding) but not for the copy as well.
  s.limit = static_cast<rlim_t>((before + after) / 2);
  s.free = after + 16384;
  s.after = [before, after](const fs::path& root) {
    EXPECT_GT(before, after + 32768) << "the scenario needs the old labels to be larger than the new ones";
    const project::Project p = project::loadProject((root / "project").string());
    EXPECT_EQ(p.classes.size(), 3u) << "project.json keeps its class table";
    const cv::Mat labels = project::loadPaintedLabels(p, "rec", 3);
    EXPECT_EQ(cv::countNonZero(labels != noiseLabels(1)), 0) << "frame 3 keeps its labels";
  };
  return s;
}

TEST(DiskFull, ClassEditWithoutHardLinksKeepsEveryLabelFile) { runDiskFull(classEdit(), Fill::FileSizeLimit); }
TEST(DiskFull, ClassEditWithoutHardLinksKeepsEveryLabelFileOnAFullTmpfs) { runDiskFull(classEdit(), Fill::FullTmpfs); }

// The same edit with room to spare: without hard links the old files are copied and the edit is
// made (the fallback itself works; the scenario above is not a failure for another reason).
TEST(DiskFull, ClassEditWithoutHardLinksCopiesTheOldFilesWithRoomToSpare) {
  test::TempDir dir;
  const fs::path root = dir.path();
  labelSave().prepare(root);
  labels::ClassTable after;
  after.add(labels::ClassInfo{1, "cup", {200, 30, 30}});
  project::ClassEdit edit;
  withoutHardLinks([&] { edit = project::remapClasses(testProject(root), {2, 3}, 1, after); });
  if (::testing::Test::IsSkipped()) return;
  const project::Project p = testProject(root);
  EXPECT_EQ(cv::countNonZero(project::loadPaintedLabels(p, "rec", 3) != mergedLabels(noiseLabels(1))), 0);
  EXPECT_EQ(cv::countNonZero(project::loadPaintedLabels(p, "rec", 4) != mergedLabels(noiseLabels(2))), 0);
  EXPECT_EQ(project::loadProject(p.folder).classes.size(), 1u);
  EXPECT_EQ(edit.labels.size(), 2u);
  for (const auto& e : fs::directory_iterator(fs::path(project::labelPath(p, "rec", 3)).parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".class-edit"), std::string::npos) << "left behind: " << e.path();
}

// --------------------------------------------------------------------------- Save Project As

// File > Save Project As into a new folder on the same full disk: the copy (built in a hidden
// sibling folder) is removed, the project copied is as it was, and the message names the copy.
Scenario saveAs() {
  Scenario s;
  s.prepare = labelSave().prepare;  // a project with two frames' labels of about 160 KB each
  s.act = [](const fs::path& root) { project::saveProjectAs(testProject(root), (root / "copy").string(), "the copy"); };
  s.named = [](const fs::path& root) { return (root / "copy").string(); };
  s.limit = 16384;  // the label PNGs are about 160 KB
  s.free = 65536;   // room for project.json and part of one PNG
  return s;
}

TEST(DiskFull, SaveProjectAsLeavesNoCopyAndKeepsTheProject) { runDiskFull(saveAs(), Fill::FileSizeLimit); }
TEST(DiskFull, SaveProjectAsLeavesNoCopyAndKeepsTheProjectOnAFullTmpfs) { runDiskFull(saveAs(), Fill::FullTmpfs); }

}  // namespace
}  // namespace tof
