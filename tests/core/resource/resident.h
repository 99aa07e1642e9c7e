#pragma once
// The process's resident memory as the kernel counts it, for the resource-bound tests.
#include <fstream>
#include <string>

namespace tof::test {

/// A "Name:   N kB" line of /proc/self/status (VmRSS, VmHWM) in bytes; 0 when absent.
inline std::size_t statusBytes(const char* name) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::string key = std::string(name) + ":";
  while (std::getline(in, line))
    if (line.rfind(key, 0) == 0) return std::stoull(line.substr(key.size())) * 1024;
  return 0;
}

/// Resets the peak resident set (VmHWM) to the current one (/proc/self/clear_refs "5"); false
/// where the kernel does not allow it (then VmHWM is the peak since the process started).
inline bool resetPeakResident() {
  std::ofstream out("/proc/self/clear_refs");
  out << "5";
  out.flush();
  return static_cast<bool>(out);
}

}  // namespace tof::test
