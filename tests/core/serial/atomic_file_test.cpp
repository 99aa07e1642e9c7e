// Atomic writes and whole reads (core/serial/atomic_file.h): a file read while writeFileAtomic
// replaces it is always one whole version, the old or the new, never the old one cut to the new
// one's size; files the kernel gives no size for are read to their end.
#include "core/serial/atomic_file.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>

#include "core/error/errors.h"
#include "tests/support/test_support.h"

namespace tof {

TEST(AtomicFile, ReadBesideReplacementIsAlwaysOneWholeVersion) {
  // What the workbench does with a label image: the writing lane replaces it after a stroke while
  // another thread reads the frame's labels. The two versions differ in size (a large PNG and a
  // small one); a read that took the size from the path after opening the file returned the large
  // one cut to the small one's size, which the PNG decoder then called truncated.
  test::TempDir dir;
  const std::string path = dir.str("labels.png");
  const std::string large(256 * 1024, 'L'), small(4 * 1024, 's');
  serial::writeFileAtomic(path, large);
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    for (int i = 0; !stop; ++i) serial::writeFileAtomic(path, i % 2 ? large : small);
  });
  int reads = 0, wrong = 0;
  std::size_t wrongSize = 0;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (std::chrono::steady_clock::now() < until && wrong == 0) {
    const std::string got = serial::readFileBytes(path);
    ++reads;
    if (got != large && got != small) {
      ++wrong;
      wrongSize = got.size();
    }
  }
  stop = true;
  writer.join();
  EXPECT_EQ(wrong, 0) << "a read of " << wrongSize << " bytes, neither version (" << large.size() << " or "
                      << small.size() << "), after " << reads << " reads";
  EXPECT_GT(reads, 100);
}

TEST(AtomicFile, FilesWithoutASizeAreReadToTheirEnd) {
  // /proc reports size 0 for its files: read to the end, not as empty.
  const std::string status = serial::readFileBytes("/proc/self/status");
  EXPECT_NE(status.find("Name:"), std::string::npos);
  EXPECT_NE(status.find("VmRSS:"), std::string::npos);
}

TEST(AtomicFile, AMissingFileIsNamed) {
  test::TempDir dir;
  try {
    (void)serial::readFileBytes(dir.str("absent.json"));
    FAIL() << "no error";
  } catch (const FileNotFoundError& e) {
    EXPECT_NE(std::string(e.what()).find("absent.json"), std::string::npos) << e.what();
  }
}

}  // namespace tof
