#include "core/serial/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <random>
#include <sstream>

#include "core/error/errors.h"
#include "core/memory/memory_bound.h"
#include "core/serial/unique_fd.h"

namespace tof::serial {
namespace {

std::string temporarySibling(const std::filesystem::path& target) {
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  std::ostringstream name;
  name << "." << target.filename().string() << ".tmp-" << std::hex << rng();
  return (target.parent_path() / name.str()).string();
}

void writeAll(const std::string& path, const char* data, size_t size) {
  const std::filesystem::path target(path);
  const std::string tmp = temporarySibling(target);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw WriteError(path, std::string("cannot create file: ") + std::strerror(errno));
  size_t written = 0;
  while (written < size) {
    const ssize_t n = ::write(fd, data + written, size - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string why = std::strerror(errno);
      ::close(fd);
      ::unlink(tmp.c_str());
      throw WriteError(path, "write failed: " + why);
    }
    written += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw WriteError(path, "flush failed: " + why);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw WriteError(path, "rename failed: " + why);
  }
}

}  // namespace

void writeFileAtomic(const std::string& path, const std::string& bytes) {
  writeAll(path, bytes.data(), bytes.size());
}

void writeFileAtomic(const std::string& path, const std::vector<unsigned char>& bytes) {
  writeAll(path, reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

std::string readFileBytes(const std::string& path) {
  const UniqueFd file(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
  const int fd = file.fd;
  if (fd < 0) throw FileNotFoundError(path);
  auto readSome = [&](char* into, size_t n) -> size_t {
    for (;;) {
      const ssize_t got = ::read(fd, into, n);
      if (got >= 0) return static_cast<size_t>(got);
      if (errno != EINTR) throw BadInputError(path, std::string("read failed: ") + std::strerror(errno));
    }
  };
  // The size is the open file's, not the path's: a file that writeFileAtomic replaced between
  // the open and a look at the path (a label image rewritten on the writing lane while a frame
  // is read) gave the new file's size to the read of the old one, which was cut short when the
  // new one was smaller: "truncated PNG" of a whole file (AtomicFile.ReadBesideReplacement...).
  // A regular file is read in one piece of that size, refused first if it is larger than the
  // machine's memory (such a file, sparse or damaged, was read into a growing buffer until an
  // allocation failed with std::bad_alloc, naming no file, or the out-of-memory killer came).
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
    const auto size = static_cast<std::uintmax_t>(st.st_size);
    memory::checkFitsInMemory(path, size, "reading this file");
    std::string bytes(static_cast<size_t>(size), '\0');
    size_t have = 0;
    while (have < bytes.size()) {
      const size_t got = readSome(bytes.data() + have, bytes.size() - have);
      if (got == 0) break;  // cut short since it was measured: what is there
      have += got;
    }
    bytes.resize(have);
    return bytes;
  }
  std::string bytes;  // a pipe or a file the kernel reports no size for (/proc)
  char chunk[1 << 16];
  while (const size_t got = readSome(chunk, sizeof chunk)) bytes.append(chunk, got);
  return bytes;
}

}  // namespace tof::serial
