#include "core/labels/label_journal.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <random>
#include <thread>
#include <utility>

#include "core/error/errors.h"
#include "core/serial/atomic_file.h"
#include "core/serial/unique_fd.h"

namespace tof::labels {
namespace fs = std::filesystem;
namespace {

constexpr char kMagic[8] = {'T', 'O', 'F', 'L', 'J', 'R', 'N', 'L'};
constexpr std::uint32_t kFormatVersion = 1;
constexpr std::uint16_t kRecordVersion = 1;
constexpr std::uint16_t kKindPixels = 1;
constexpr std::size_t kHeaderBytes = 16;
constexpr std::size_t kRecordHead = 8;  // length, checksum
// The fixed part of a payload: versions, kind, sequence, time, id length, frame, size, runs.
constexpr std::size_t kPayloadFixed = 2 + 2 + 8 + 8 + 2 + 4 + 4 + 4 + 4;
constexpr std::size_t kRunBytes = 10;
constexpr int kMaxSide = 16384;
// A record holds at most one frame's pixels as runs: 16384 x 16384 single-pixel runs would be
// far more, but a real grid (Azure NFOV 640x576) is 3.7 MB at its worst.
constexpr std::uint32_t kMaxPayload = 64u << 20;

std::int64_t nowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::uint32_t crc32Of(const char* data, std::size_t n) {
  return static_cast<std::uint32_t>(::crc32(::crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(data), static_cast<uInt>(n)));
}

template <class T>
void put(std::string& out, T v) {
  using U = std::make_unsigned_t<T>;
  const U u = static_cast<U>(v);
  for (std::size_t i = 0; i < sizeof(T); ++i) out.push_back(static_cast<char>((u >> (8 * i)) & 0xff));
}

template <class T>
T get(const char* p) {
  using U = std::make_unsigned_t<T>;
  U u = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) u |= static_cast<U>(static_cast<U>(static_cast<unsigned char>(p[i])) << (8 * i));
  return static_cast<T>(u);
}

std::string header() {
  std::string h(kMagic, sizeof(kMagic));
  put<std::uint32_t>(h, kFormatVersion);
  put<std::uint32_t>(h, 0);
  return h;
}

std::string encodeRecord(const JournalEdit& e) {
  std::string p;
  p.reserve(kPayloadFixed + e.recordingId.size() + e.runs.size() * kRunBytes);
  put<std::uint16_t>(p, kRecordVersion);
  put<std::uint16_t>(p, kKindPixels);
  put<std::uint64_t>(p, e.sequence);
  put<std::int64_t>(p, e.timeMs);
  put<std::uint16_t>(p, static_cast<std::uint16_t>(e.recordingId.size()));
  p += e.recordingId;
  put<std::int32_t>(p, e.frame);
  put<std::int32_t>(p, e.width);
  put<std::int32_t>(p, e.height);
  put<std::uint32_t>(p, static_cast<std::uint32_t>(e.runs.size()));
  for (const JournalEdit::Run& r : e.runs) {
    put<std::uint32_t>(p, r.first);
    put<std::uint32_t>(p, r.count);
    put<std::uint16_t>(p, r.value);
  }
  std::string rec;
  rec.reserve(kRecordHead + p.size());
  put<std::uint32_t>(rec, static_cast<std::uint32_t>(p.size()));
  put<std::uint32_t>(rec, crc32Of(p.data(), p.size()));
  return rec + p;
}

void checkEdit(const JournalEdit& e) {
  if (e.recordingId.empty() || e.recordingId.size() > 64)
    throw InvalidArgumentError("a label journal record needs a recording id of 1-64 characters");
  if (e.frame < 0) throw InvalidArgumentError("a label journal record needs a frame");
  if (e.width <= 0 || e.height <= 0 || e.width > kMaxSide || e.height > kMaxSide)
    throw InvalidArgumentError("a label journal record needs a label grid of 1-16384 pixels a side");
  const std::uint64_t n = static_cast<std::uint64_t>(e.width) * static_cast<std::uint64_t>(e.height);
  for (const JournalEdit::Run& r : e.runs)
    if (r.count == 0 || static_cast<std::uint64_t>(r.first) + r.count > n)
      throw InvalidArgumentError("a label journal record's pixels lie outside its label grid");
  if (kPayloadFixed + e.recordingId.size() + e.runs.size() * kRunBytes > kMaxPayload)
    throw InvalidArgumentError("a label journal record is larger than 64 MiB");
}

/// Parses one checksummed payload; an empty string means it is a record, else what is wrong.
std::string parsePayload(const char* p, std::uint32_t n, JournalEdit& e, bool& newer) {
  newer = false;
  if (n < 2) return "shorter than a record";
  const auto version = get<std::uint16_t>(p);
  if (version > kRecordVersion) {
    newer = true;
    return "written by a newer version of ToF Workbench (record version " + std::to_string(version) + "; this one reads " +
           std::to_string(kRecordVersion) + ")";
  }
  if (version == 0) return "record version 0";
  if (n < kPayloadFixed) return "shorter than a record";
  if (get<std::uint16_t>(p + 2) != kKindPixels) return "unknown kind " + std::to_string(get<std::uint16_t>(p + 2));
  e.sequence = get<std::uint64_t>(p + 4);
  e.timeMs = get<std::int64_t>(p + 12);
  const std::size_t idLen = get<std::uint16_t>(p + 20);
  if (idLen == 0 || idLen > 64 || 22 + idLen + 16 > n) return "a recording id of " + std::to_string(idLen) + " bytes";
  e.recordingId.assign(p + 22, idLen);
  const char* q = p + 22 + idLen;
  e.frame = get<std::int32_t>(q);
  e.width = get<std::int32_t>(q + 4);
  e.height = get<std::int32_t>(q + 8);
  const std::uint32_t runs = get<std::uint32_t>(q + 12);
  if (e.frame < 0) return "frame " + std::to_string(e.frame);
  if (e.width <= 0 || e.height <= 0 || e.width > kMaxSide || e.height > kMaxSide)
    return "a label grid of " + std::to_string(e.width) + " x " + std::to_string(e.height);
  if (static_cast<std::uint64_t>(runs) * kRunBytes != n - (22 + idLen + 16))
    return std::to_string(runs) + " runs in " + std::to_string(n) + " bytes";
  const std::uint64_t pixels = static_cast<std::uint64_t>(e.width) * static_cast<std::uint64_t>(e.height);
  e.runs.resize(runs);
  q += 16;
  for (std::uint32_t i = 0; i < runs; ++i, q += kRunBytes) {
    JournalEdit::Run& r = e.runs[i];
    r.first = get<std::uint32_t>(q);
    r.count = get<std::uint32_t>(q + 4);
    r.value = get<std::uint16_t>(q + 8);
    if (r.count == 0 || static_cast<std::uint64_t>(r.first) + r.count > pixels) return "pixels outside the label grid";
  }
  return {};
}

/// Reads `path`; `ends` gets the byte offset after each record read.
JournalContents readJournal(const std::string& path, std::vector<std::uint64_t>* ends) {
  JournalContents c;
  std::error_code ec;
  if (!fs::exists(path, ec)) return c;
  const std::string bytes = serial::readFileBytes(path);
  const std::size_t size = bytes.size();
  auto stop = [&](JournalEnd end, std::string what) {
    c.end = end;
    c.problem = path + ": " + std::move(what);
    return c;
  };
  if (size < kHeaderBytes) {
    if (bytes.compare(0, size, header(), 0, size) == 0) return stop(JournalEnd::TornTail, "the header is cut short");
    return stop(JournalEnd::BadRecord, "not a label journal (too short)");
  }
  if (std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) return stop(JournalEnd::BadRecord, "not a label journal (no TOFLJRNL header)");
  const auto version = get<std::uint32_t>(bytes.data() + 8);
  if (version > kFormatVersion)
    return stop(JournalEnd::NewerVersion, "written by a newer version of ToF Workbench (journal format " + std::to_string(version) +
                                              "; this one reads " + std::to_string(kFormatVersion) + ")");
  if (version == 0) return stop(JournalEnd::BadRecord, "journal format 0");
  std::size_t o = kHeaderBytes;
  c.validBytes = o;
  for (std::size_t record = 1;; ++record) {
    const std::string where = "record " + std::to_string(record) + " at byte " + std::to_string(o);
    const std::size_t left = size - o;
    if (left == 0) {
      c.end = JournalEnd::Clean;
      return c;
    }
    if (left < kRecordHead) return stop(JournalEnd::TornTail, where + " is cut short");
    const auto n = get<std::uint32_t>(bytes.data() + o);
    const auto crc = get<std::uint32_t>(bytes.data() + o + 4);
    if (n == 0 && std::all_of(bytes.begin() + static_cast<std::ptrdiff_t>(o), bytes.end(), [](char b) { return b == 0; }))
      return stop(JournalEnd::TornTail, where + ": zeros to the end (cut short)");
    if (n > kMaxPayload) return stop(JournalEnd::BadRecord, where + " claims " + std::to_string(n) + " bytes (at most 64 MiB)");
    if (left - kRecordHead < n)
      return stop(JournalEnd::TornTail, where + " is cut short (" + std::to_string(left - kRecordHead) + " of " + std::to_string(n) + " bytes)");
    const char* p = bytes.data() + o + kRecordHead;
    if (crc32Of(p, n) != crc) return stop(JournalEnd::BadChecksum, where + ": checksum mismatch (the record is damaged)");
    JournalEdit e;
    bool newer = false;
    if (std::string bad = parsePayload(p, n, e, newer); !bad.empty())
      return stop(newer ? JournalEnd::NewerVersion : JournalEnd::BadRecord, where + ": " + bad);
    if (!c.edits.empty() && e.sequence <= c.edits.back().sequence)
      return stop(JournalEnd::BadRecord, where + ": sequence " + std::to_string(e.sequence) + " after " + std::to_string(c.edits.back().sequence));
    c.edits.push_back(std::move(e));
    o += kRecordHead + n;
    c.validBytes = o;
    if (ends) ends->push_back(o);
  }
}

using Fd = serial::UniqueFd;

std::shared_ptr<Fd> openForAppend(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDWR | O_APPEND | O_CLOEXEC);
  if (fd < 0) throw WriteError(path, std::string("cannot open the label journal: ") + std::strerror(errno));
  return std::make_shared<Fd>(fd);
}

/// Bytes [from, to) of the file open as `fd`; throws WriteError if they cannot be read.
std::string readRange(int fd, std::uint64_t from, std::uint64_t to) {
  std::string bytes(static_cast<std::size_t>(to - from), '\0');
  std::size_t got = 0;
  while (got < bytes.size()) {
    const ssize_t n = ::pread(fd, bytes.data() + got, bytes.size() - got, static_cast<off_t>(from + got));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw WriteError("label journal", "cannot read the journal back for a checkpoint");
    got += static_cast<std::size_t>(n);
  }
  return bytes;
}

bool writeAllTo(int fd, const std::string& bytes) {
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    written += static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

std::size_t JournalEdit::pixelCount() const {
  std::size_t n = 0;
  for (const Run& r : runs) n += r.count;
  return n;
}

JournalEdit journalEditOf(const std::string& recordingId, int width, int height, const LabelEdit& edit, bool undo) {
  JournalEdit j;
  j.recordingId = recordingId;
  j.frame = edit.frame;
  j.width = width;
  j.height = height;
  const std::vector<std::uint16_t>& values = undo ? edit.before : edit.after;
  if (values.size() != edit.pixels.size()) throw InvalidArgumentError("a label edit needs one value per pixel");
  // (pixel, value) in the order they take effect: an undo restores the first before value.
  std::vector<std::pair<int, std::uint16_t>> set(edit.pixels.size());
  for (std::size_t i = 0; i < set.size(); ++i) {
    const std::size_t k = undo ? set.size() - 1 - i : i;
    set[i] = {edit.pixels[k], values[k]};
  }
  std::stable_sort(set.begin(), set.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  const long long n = static_cast<long long>(width) * height;
  for (std::size_t i = 0; i < set.size(); ++i) {
    if (i + 1 < set.size() && set[i + 1].first == set[i].first) continue;  // a later value of the same pixel wins
    const auto [pixel, value] = set[i];
    if (pixel < 0 || pixel >= n) throw InvalidArgumentError("a label edit's pixel lies outside its label image");
    if (!j.runs.empty() && j.runs.back().value == value && j.runs.back().first + j.runs.back().count == static_cast<std::uint32_t>(pixel))
      ++j.runs.back().count;
    else
      j.runs.push_back({static_cast<std::uint32_t>(pixel), 1, value});
  }
  return j;
}

bool applyJournalEdit(cv::Mat& labels, const JournalEdit& edit) {
  if (labels.type() != CV_16UC1 || labels.cols != edit.width || labels.rows != edit.height || !labels.isContinuous())
    throw BadInputError("label journal", "frame " + std::to_string(edit.frame) + " of " + edit.recordingId + ": the edit is for a " +
                                             std::to_string(edit.width) + " x " + std::to_string(edit.height) + " label image, the frame's is " +
                                             std::to_string(labels.cols) + " x " + std::to_string(labels.rows));
  auto* px = reinterpret_cast<std::uint16_t*>(labels.data);
  bool changed = false;
  for (const JournalEdit::Run& r : edit.runs)
    for (std::uint32_t i = r.first; i < r.first + r.count; ++i) {
      changed |= px[i] != r.value;
      px[i] = r.value;
    }
  return changed;
}

std::string labelJournalPath(const std::string& projectFolder) {
  return (fs::path(projectFolder) / ".journal" / "labels.journal").string();
}

JournalContents readLabelJournal(const std::string& path) { return readJournal(path, nullptr); }

std::string setJournalAside(const std::string& path) {
  const std::string aside = path + ".unread-" + std::to_string(nowMs());
  std::error_code ec;
  fs::rename(path, aside, ec);
  if (ec) throw WriteError(path, "cannot set the unreadable label journal aside: " + ec.message());
  return aside;
}

JournalLock::JournalLock(const std::string& journalPath) {
  const std::string path = (fs::path(journalPath).parent_path() / "labels.lock").string();
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw WriteError(path, std::string("cannot make the label journal's lock: ") + std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    return;
  }
  fd_ = fd;
}

JournalLock::~JournalLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock
}

struct LabelJournal::State {
  std::unique_ptr<JournalLock> lock;
  std::mutex checkpointing;  // one checkpoint at a time
  mutable std::mutex m;
  std::condition_variable wake;
  std::shared_ptr<Fd> file;
  std::uint64_t lastSequence = 0;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> records;  // sequence, byte offset after it
  std::uint64_t size = 0;
  bool dirty = false, stop = false;
  int syncMs = kSyncIntervalMs;
  std::atomic<std::uint64_t> syncs{0};
  std::thread flusher;
};

LabelJournal::LabelJournal(std::string path, int syncIntervalMs) : path_(std::move(path)), st_(std::make_unique<State>()) {
  st_->syncMs = std::max(1, syncIntervalMs);
  const fs::path folder = fs::path(path_).parent_path();
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec || !fs::is_directory(folder))
    throw WriteError(folder.string(), "cannot make the label journal's folder: " + (ec ? ec.message() : std::string("not a folder")));
  st_->lock = std::make_unique<JournalLock>(path_);
  if (!st_->lock->held())
    throw WriteError(path_, "the label journal is in use by another ToF Workbench with this project open");
  // Temporary files of a checkpoint a kill interrupted.
  const std::string stale = "." + fs::path(path_).filename().string() + ".tmp-";
  for (const auto& f : fs::directory_iterator(folder, ec))
    if (f.path().filename().string().rfind(stale, 0) == 0) fs::remove(f.path(), ec);

  std::vector<std::uint64_t> ends;
  JournalContents c = readJournal(path_, &ends);
  if (c.end == JournalEnd::BadChecksum || c.end == JournalEnd::NewerVersion || c.end == JournalEnd::BadRecord) {
    setJournalAside(path_);  // its records stay for whoever can read them
    c = {};
    ends.clear();
  }
  if (c.end == JournalEnd::NoFile || c.validBytes < kHeaderBytes) {
    serial::writeFileAtomic(path_, header());
    c.validBytes = kHeaderBytes;
    c.edits.clear();
  } else if (c.end == JournalEnd::TornTail) {
    if (::truncate(path_.c_str(), static_cast<off_t>(c.validBytes)) != 0)
      throw WriteError(path_, std::string("cannot cut the label journal's torn tail: ") + std::strerror(errno));
  }
  for (std::size_t i = 0; i < c.edits.size(); ++i) st_->records.emplace_back(c.edits[i].sequence, ends[i]);
  st_->lastSequence = c.edits.empty() ? 0 : c.edits.back().sequence;
  st_->size = c.validBytes;
  st_->file = openForAppend(path_);
  st_->flusher = std::thread([s = st_.get()] {
    std::unique_lock<std::mutex> lock(s->m);
    while (!s->stop) {
      s->wake.wait_for(lock, std::chrono::milliseconds(s->syncMs), [s] { return s->stop; });
      if (s->stop || !s->dirty) continue;
      std::shared_ptr<Fd> f = s->file;
      s->dirty = false;
      lock.unlock();  // appends go on while the disk catches up
      ::fdatasync(f->fd);
      ++s->syncs;
      lock.lock();
    }
  });
}

LabelJournal::~LabelJournal() {
  {
    std::lock_guard<std::mutex> lock(st_->m);
    st_->stop = true;
  }
  st_->wake.notify_all();
  st_->flusher.join();
  if (st_->dirty && st_->file) ::fdatasync(st_->file->fd);
}

std::uint64_t LabelJournal::append(JournalEdit edit) {
  checkEdit(edit);
  std::lock_guard<std::mutex> lock(st_->m);
  edit.sequence = st_->lastSequence + 1;
  edit.timeMs = nowMs();
  const std::string rec = encodeRecord(edit);
  const int fd = st_->file->fd;
  std::size_t written = 0;
  while (written < rec.size()) {
    const ssize_t n = ::write(fd, rec.data() + written, rec.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = n < 0 ? std::strerror(errno) : "nothing written";
      // A half record would end the journal early; if it cannot be cut here, the next open does.
      const bool cut = ::ftruncate(fd, static_cast<off_t>(st_->size)) == 0;
      (void)cut;
      throw WriteError(path_, "cannot append to the label journal: " + why);
    }
    written += static_cast<std::size_t>(n);
  }
  st_->size += rec.size();
  st_->lastSequence = edit.sequence;
  st_->records.emplace_back(edit.sequence, st_->size);
  st_->dirty = true;
  return edit.sequence;
}

std::uint64_t LabelJournal::lastSequence() const {
  std::lock_guard<std::mutex> lock(st_->m);
  return st_->lastSequence;
}

std::size_t LabelJournal::recordCount() const {
  std::lock_guard<std::mutex> lock(st_->m);
  return st_->records.size();
}

std::uint64_t LabelJournal::syncCount() const { return st_->syncs.load(); }

void LabelJournal::sync() {
  std::shared_ptr<Fd> f;
  {
    std::lock_guard<std::mutex> lock(st_->m);
    f = st_->file;
    st_->dirty = false;
  }
  if (::fdatasync(f->fd) != 0) throw WriteError(path_, std::string("cannot flush the label journal: ") + std::strerror(errno));
  ++st_->syncs;
}

void LabelJournal::checkpoint(std::uint64_t sequence) {
  std::lock_guard<std::mutex> one(st_->checkpointing);
  std::uint64_t from = 0, end = 0;
  std::shared_ptr<Fd> old;
  {
    std::lock_guard<std::mutex> lock(st_->m);
    const auto& recs = st_->records;
    const auto keep = std::upper_bound(recs.begin(), recs.end(), sequence, [](std::uint64_t s, const auto& r) { return s < r.first; });
    if (keep == recs.begin()) return;  // nothing of it is in the label files yet
    from = std::prev(keep)->second;
    end = st_->size;
    old = st_->file;
  }
  // The slow part, writing and flushing the records kept, while painting goes on (an fdatasync
  // takes milliseconds; appends wait for the lock only to copy what came meanwhile and rename).
  const std::string kept = header() + readRange(old->fd, from, end);
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  const fs::path target(path_);
  const std::string tmp = (target.parent_path() / ("." + target.filename().string() + ".tmp-" + std::to_string(rng()))).string();
  const int fd = ::open(tmp.c_str(), O_RDWR | O_APPEND | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw WriteError(tmp, std::string("cannot write a label journal checkpoint: ") + std::strerror(errno));
  const auto next = std::make_shared<Fd>(fd);
  auto fail = [&](const std::string& why) {
    ::unlink(tmp.c_str());
    throw WriteError(path_, "checkpoint: " + why);
  };
  if (!writeAllTo(fd, kept)) fail(std::string("write failed: ") + std::strerror(errno));
  if (::fdatasync(fd) != 0) fail(std::string("flush failed: ") + std::strerror(errno));
  {
    std::lock_guard<std::mutex> lock(st_->m);
    const bool more = st_->size > end;  // appended meanwhile: flushed by the flusher, as any append
    std::string meanwhile;
    try {
      if (more) meanwhile = readRange(st_->file->fd, end, st_->size);
    } catch (const WriteError&) {
      fail("cannot read the journal back");
    }
    if (!writeAllTo(fd, meanwhile)) fail(std::string("write failed: ") + std::strerror(errno));
    if (::rename(tmp.c_str(), path_.c_str()) != 0) fail(std::string("rename failed: ") + std::strerror(errno));
    st_->file = next;
    auto& recs = st_->records;
    const auto keep = std::upper_bound(recs.begin(), recs.end(), sequence, [](std::uint64_t s, const auto& r) { return s < r.first; });
    const std::uint64_t shift = from - kHeaderBytes;
    recs.erase(recs.begin(), keep);
    for (auto& r : recs) r.second -= shift;
    st_->size -= shift;
    st_->dirty = more;
    ++st_->syncs;
  }
  // The rename on the disk (a power cut before it leaves the old journal: replaying it is harmless).
  if (const int dir = ::open(target.parent_path().c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

}  // namespace tof::labels
