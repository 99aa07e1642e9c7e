#pragma once
// A POSIX file descriptor closed when it goes (the readers and writers that need write(2)'s own
// errors: the label journal, folder_copy).
#include <unistd.h>

namespace tof::serial {

struct UniqueFd {
  int fd = -1;
  explicit UniqueFd(int f) : fd(f) {}
  ~UniqueFd() {
    if (fd >= 0) ::close(fd);
  }
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;
};

}  // namespace tof::serial
