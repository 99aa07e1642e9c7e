// tof_test_recordings DIR: the CTest fixture test_recordings. Renders every recording of
// tests/app/test_recordings.h (and the k-NN of each object-views one) once per test run into a
// folder of its own beside DIR, and publishes it as the link DIR.current once whole, so that a
// test run beside this one (another ctest on the same tree) never copies a half-made or deleted
// set; the two newest are kept (as tests/app/make_test_demo.sh does for the demo project).
// A set is made by this program's code (the generator and the settings are linked into it) and
// the same code makes the same files, so a set this very binary made (its digest is kept in the
// set's made-by file) is whole and current: it is used again, and a single `ctest -R` does not
// render everything anew. A rebuilt binary (core/synth or the settings changed) renders afresh.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "tests/app/test_recordings.h"

namespace fs = std::filesystem;

namespace {

/// FNV-1a over this program's file: what identifies the code that renders the set.
std::string selfDigest() {
  std::ifstream in("/proc/self/exe", std::ios::binary);
  if (!in) return {};
  std::uint64_t h = 1469598103934665603ull;
  for (std::istreambuf_iterator<char> it(in), end; it != end; ++it) h = (h ^ static_cast<unsigned char>(*it)) * 1099511628211ull;
  std::ostringstream s;
  s << std::hex << h;
  return s.str();
}

std::string readWhole(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return in ? std::string(std::istreambuf_iterator<char>(in), {}) : std::string();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR (the recordings go to DIR.run-XXXXXX, linked as DIR.current)\n", argv[0]);
    return 2;
  }
  const fs::path dir = argv[1];
  try {
    fs::create_directories(dir.parent_path());
    const std::string digest = selfDigest();
    const fs::path current = dir.string() + ".current";
    if (!digest.empty() && readWhole(current / "made-by") == digest) {
      std::printf("test recordings in %s, made by this build of %s: used again\n", current.c_str(), argv[0]);
      return 0;
    }
    std::string pattern = dir.string() + ".run-XXXXXX";
    if (!mkdtemp(pattern.data())) {
      std::perror(("cannot make a folder like " + pattern).c_str());
      return 1;
    }
    const fs::path run = pattern;
    const auto all = tof::test::testRecordings();
    const auto start = std::chrono::steady_clock::now();
    std::vector<std::string> failures(all.size());
    // Biggest first, so that the two cores end at about the same time.
    std::vector<size_t> order(all.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return all[a].settings.frames > all[b].settings.frames; });
    tbb::parallel_for(size_t(0), order.size(), [&](size_t k) {
      const auto& r = all[order[k]];
      try {
        tof::test::renderTestRecording(r, (run / r.name).string());
      } catch (const std::exception& e) {
        failures[order[k]] = e.what();
      }
    });
    int failed = 0;
    for (size_t i = 0; i < all.size(); ++i)
      if (!failures[i].empty()) {
        std::fprintf(stderr, "test recording %s: %s\n", all[i].name.c_str(), failures[i].c_str());
        ++failed;
      }
    if (failed) return 1;
    std::ofstream(run / "made-by", std::ios::binary) << digest;  // last: the set is whole
    const fs::path link = dir.string() + ".current", fresh = dir.string() + ".current.new";
    fs::remove(fresh);
    fs::create_directory_symlink(run.filename(), fresh);
    fs::rename(fresh, link);  // atomic: a reader sees the old set or the new one
    // Keep the two newest runs.
    std::vector<fs::path> runs;
    for (const auto& e : fs::directory_iterator(dir.parent_path()))
      if (e.is_directory() && e.path().filename().string().rfind(dir.filename().string() + ".run-", 0) == 0) runs.push_back(e.path());
    std::sort(runs.begin(), runs.end(), [](const fs::path& a, const fs::path& b) { return fs::last_write_time(a) > fs::last_write_time(b); });
    for (size_t i = 2; i < runs.size(); ++i)
      if (runs[i] != run) fs::remove_all(runs[i]);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("%zu test recordings in %s (%.1f s), linked as %s\n", all.size(), run.c_str(), secs, link.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tof_test_recordings %s: %s\n", dir.c_str(), e.what());
    return 1;
  }
}
