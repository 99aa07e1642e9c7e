#pragma once
// The memory a reader may ask for: what the machine has. A file whose header (or size) asks for
// more is refused with a message naming the file and both sizes, before anything is allocated,
// rather than the kernel's out-of-memory killer ending the program halfway through.
#include <cstdint>
#include <string>

namespace tof::memory {

/// Physical memory (sysconf _SC_PHYS_PAGES x _SC_PAGESIZE), or the process's cgroup memory limit
/// when that is lower (a container); 0 where neither is known (then nothing is refused).
std::uint64_t machineMemoryBytes();

/// "1.52 GiB", "23.5 GiB", "320 MiB", "80 bytes": sizes in messages (three figures).
std::string memorySizeText(std::uint64_t bytes);

/// Throws BadInputError naming `file`: "<what> needs <bytes>, more than this machine's memory
/// (<machine>)" when `bytes` exceeds machineMemoryBytes().
void checkFitsInMemory(const std::string& file, std::uint64_t bytes, const std::string& what);

/// Tests (and tools that must behave as on a smaller machine): machineMemoryBytes() returns
/// `bytes` from now on; 0 goes back to the machine's own figure.
void overrideMachineMemory(std::uint64_t bytes);

}  // namespace tof::memory
