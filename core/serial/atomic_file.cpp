#include "core/serial/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "core/error/errors.h"
#include "core/memory/memory_bound.h"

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
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileNotFoundError(path);
  // A regular file is read in one piece of its size, refused first if it is larger than the
  // machine's memory (such a file, sparse or damaged, was read into a growing buffer until an
  // allocation failed with std::bad_alloc, naming no file, or the out-of-memory killer came).
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::is_regular_file(path, ec) ? std::filesystem::file_size(path, ec) : 0;
  if (!ec && size > 0) {
    memory::checkFitsInMemory(path, size, "reading this file");
    std::string bytes(static_cast<size_t>(size), '\0');
    in.read(bytes.data(), static_cast<std::streamsize>(size));
    if (in.bad()) throw BadInputError(path, "read failed");
    bytes.resize(static_cast<size_t>(in.gcount()));  // cut short since it was measured: what is there
    return bytes;
  }
  std::ostringstream ss;  // a pipe or a file the kernel reports no size for (/proc)
  ss << in.rdbuf();
  if (in.bad()) throw BadInputError(path, "read failed");
  return ss.str();
}

}  // namespace tof::serial
