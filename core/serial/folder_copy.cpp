#include "core/serial/folder_copy.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>
#include <vector>

#include "core/error/errors.h"
#include "core/serial/unique_fd.h"

namespace fs = std::filesystem;

namespace tof::serial {
namespace {

std::string errnoText() { return std::strerror(errno); }

/// `created` is set once `to` is made here (so that a caller may remove what was written).
void copyFile(const fs::path& from, const fs::path& to, std::vector<char>& buffer, bool& created) {
  const UniqueFd in(::open(from.c_str(), O_RDONLY | O_CLOEXEC));
  if (in.fd < 0) throw BadInputError(from.string(), "cannot be read: " + errnoText());
  UniqueFd out(::open(to.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644));
  if (out.fd < 0) throw WriteError(to.string(), "cannot create file: " + errnoText());
  created = true;
  for (;;) {
    const ssize_t n = ::read(in.fd, buffer.data(), buffer.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw BadInputError(from.string(), "cannot be read: " + errnoText());
    if (n == 0) break;
    for (ssize_t done = 0; done < n;) {
      const ssize_t w = ::write(out.fd, buffer.data() + done, static_cast<size_t>(n - done));
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) throw WriteError(to.string(), "write failed: " + (w < 0 ? errnoText() : std::string("nothing written")));
      done += w;
    }
  }
  // close reports what a delayed write could not do (NFS, some full disks)
  const int fd = out.fd;
  out.fd = -1;
  if (::close(fd) != 0) throw WriteError(to.string(), "write failed: " + errnoText());
}

}  // namespace

void copyFile(const std::string& from, const std::string& to) {
  std::vector<char> buffer(1 << 20);
  bool created = false;
  try {
    copyFile(fs::path(from), fs::path(to), buffer, created);
  } catch (...) {
    std::error_code ec;
    if (created) fs::remove(to, ec);  // only the part written here, never a file that was there
    throw;
  }
}

void copyFolder(const std::string& fromFolder, const std::string& toFolder) {
  const fs::path from(fromFolder), to(toFolder);
  std::error_code ec;
  fs::create_directories(to, ec);
  if (ec) throw WriteError(to.string(), "cannot create the folder: " + ec.message());
  std::vector<char> buffer(1 << 20);
  fs::recursive_directory_iterator it(from, fs::directory_options::none, ec), end;
  if (ec) throw BadInputError(from.string(), "cannot be read: " + ec.message());
  for (; it != end; it.increment(ec)) {
    if (ec) throw BadInputError(from.string(), "cannot be read: " + ec.message());
    const fs::path target = to / it->path().lexically_relative(from);
    const fs::file_status st = it->symlink_status(ec);
    if (ec) throw BadInputError(it->path().string(), "cannot be read: " + ec.message());
    if (fs::is_symlink(st)) {  // copied as a link: a link back up the tree cannot make the copy endless
      fs::copy_symlink(it->path(), target, ec);
      if (ec) throw WriteError(target.string(), "cannot create the link: " + ec.message());
    } else if (fs::is_directory(st)) {
      fs::create_directory(target, ec);
      if (ec) throw WriteError(target.string(), "cannot create the folder: " + ec.message());
    } else if (fs::is_regular_file(st)) {
      bool created = false;  // the caller removes its staging folder on failure
      copyFile(it->path(), target, buffer, created);
    }  // sockets, pipes and devices have no place in a project and are not copied
  }
  if (ec) throw BadInputError(from.string(), "cannot be read: " + ec.message());
}

}  // namespace tof::serial
