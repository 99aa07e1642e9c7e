#pragma once
// What every fuzz target shares: a private scratch folder (tmpfs when there is one) where the
// bytes are written for readers that take a path, and the rule for exceptions. A reader may
// refuse any input with a tof::Error (its message names the file); anything else escaping it
// (std::out_of_range, nlohmann::json's errors, cv::Exception, ...) is a finding, and libFuzzer
// reports it as a crash (an uncaught exception aborts).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <unistd.h>

#include "core/error/errors.h"

namespace tof::fuzz {

/// A folder of this process's own, removed at exit.
inline const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::path base = fs::is_directory("/dev/shm", ec) ? fs::path("/dev/shm") : fs::temp_directory_path();
    fs::path d = base / ("tof-fuzz-" + std::to_string(::getpid()));
    fs::create_directories(d);
    static struct Cleanup {
      fs::path p;
      ~Cleanup() {
        std::error_code e;
        fs::remove_all(p, e);
      }
    } cleanup{d};
    return d;
  }();
  return dir;
}

/// Writes the bytes to `relative` under the scratch folder (creating its folders); its path.
inline std::string writeFile(const std::string& relative, const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path p = scratch() / relative;
  std::filesystem::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return p.string();
}
inline std::string writeFile(const std::string& relative, const std::string& text) {
  return writeFile(relative, reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
}

/// With TOF_FUZZ_SEEDS set (scripts/fuzz-corpus.sh), a target that builds its own valid input
/// writes it there as a seed.
inline void dumpSeed(const std::string& name, const std::string& bytes) {
  const char* dir = std::getenv("TOF_FUZZ_SEEDS");
  if (!dir || !*dir) return;
  std::filesystem::create_directories(dir);
  std::ofstream(std::filesystem::path(dir) / name, std::ios::binary | std::ios::trunc)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}
inline std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// Runs `read`; a tof::Error is the reader refusing the input, which is fine.
template <class F>
void refusedIsFine(F&& read) {
  try {
    read();
  } catch (const tof::Error&) {
  }
}

}  // namespace tof::fuzz
