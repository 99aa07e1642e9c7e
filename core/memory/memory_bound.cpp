#include "core/memory/memory_bound.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <fstream>

#include "core/error/errors.h"

namespace tof::memory {
namespace {

std::atomic<std::uint64_t> overridden{0};

// cgroup v2 memory.max, else v1 memory.limit_in_bytes ("max" or a huge number: no limit).
std::uint64_t cgroupLimit() {
  for (const char* file : {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
    std::ifstream in(file);
    std::string text;
    if (!(in >> text) || text == "max") continue;
    try {
      const unsigned long long v = std::stoull(text);
      if (v > 0 && v < (1ULL << 62)) return v;
    } catch (const std::exception&) {
    }
  }
  return 0;
}

std::uint64_t measured() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  std::uint64_t bytes = pages > 0 && page > 0 ? static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page) : 0;
  const std::uint64_t cgroup = cgroupLimit();
  if (cgroup && (bytes == 0 || cgroup < bytes)) bytes = cgroup;
  return bytes;
}

}  // namespace

std::uint64_t machineMemoryBytes() {
  if (const std::uint64_t o = overridden.load()) return o;
  static const std::uint64_t bytes = measured();
  return bytes;
}

void overrideMachineMemory(std::uint64_t bytes) { overridden.store(bytes); }

std::string memorySizeText(std::uint64_t bytes) {
  // Three significant figures: "1.52 GiB", "23.5 GiB", "320 MiB".
  static const char* const units[] = {"KiB", "MiB", "GiB", "TiB"};
  if (bytes < 1024) return std::to_string(bytes) + " bytes";
  double v = static_cast<double>(bytes) / 1024;
  int u = 0;
  while (v >= 1024 && u < 3) v /= 1024, ++u;
  char buf[64];
  std::snprintf(buf, sizeof buf, v < 10 ? "%.2f %s" : v < 100 ? "%.1f %s" : "%.0f %s", v, units[u]);
  return buf;
}

void checkFitsInMemory(const std::string& file, std::uint64_t bytes, const std::string& what) {
  const std::uint64_t machine = machineMemoryBytes();
  if (machine == 0 || bytes <= machine) return;
  throw BadInputError(file, what + " needs " + memorySizeText(bytes) + ", more than this machine's memory (" +
                                memorySizeText(machine) + ")");
}

}  // namespace tof::memory
