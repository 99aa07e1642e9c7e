// The fuzz targets without libFuzzer (docs/reliability.md, "Fuzzing"): every target of fuzz/ in
// one program, built by the normal build (gcc, no sanitizer), which replays seed inputs and
// deterministic mutations of them through the target. The CTest entries fuzz_replay_<target> run
// it over the seed corpus scripts/fuzz-corpus.sh makes, so the targets compile and run in every
// CI build, and a reader that crashes or throws anything but a tof::Error on a damaged copy of a
// real file fails the normal suite, not only a fuzzing session. Coverage-guided search stays
// scripts/fuzz.sh's job (clang, libFuzzer, ASan + UBSan).
//   tof_fuzz_replay TARGET [-mutations=N] [-max_total_time=S] [-seed=N] [-runs=N] [FILE|DIR]...
// -runs=N is accepted as libFuzzer takes it (scripts/fuzz-corpus.sh passes -runs=1 when a target
// writes its own seeds): inputs are replayed as they are, N mutations of each follow only with
// -mutations (default 0). Exit 0 when every input ran; an escaping exception aborts, as in
// libFuzzer.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "fuzz_support.h"
#include "fuzz_replay_targets.h"  // generated: TOF_FUZZ_REPLAY_DECLARATIONS, TOF_FUZZ_REPLAY_TABLE

TOF_FUZZ_REPLAY_DECLARATIONS

namespace {

using Target = int (*)(const std::uint8_t*, std::size_t);

struct Entry {
  const char* name;
  Target run;
};
const Entry kTargets[] = {TOF_FUZZ_REPLAY_TABLE};

// One mutation of the kind that damages real files: a flipped bit, a byte set to a boundary
// value, a 32-bit field set to a boundary value (sizes and counts in headers), a truncation, a
// run of bytes inserted or removed, a chunk repeated, a digit run made huge (text headers).
std::string mutate(std::string s, std::mt19937_64& rng) {
  auto pick = [&](std::size_t n) { return n == 0 ? std::size_t{0} : std::size_t(rng() % n); };
  static const std::uint32_t kWords[] = {0u, 1u, 0x7fffffffu, 0x80000000u, 0xffffffffu, 0x10000u, 100000u};
  static const unsigned char kBytes[] = {0x00, 0x01, 0x7f, 0x80, 0xff, '9', '-', '"', '{', '\n'};
  switch (rng() % 8) {
    case 0:
      if (!s.empty()) s[pick(s.size())] ^= char(1u << (rng() % 8));
      break;
    case 1:
      if (!s.empty()) s[pick(s.size())] = char(kBytes[pick(std::size(kBytes))]);
      break;
    case 2:
      if (s.size() >= 4) {
        const std::uint32_t w = kWords[pick(std::size(kWords))];
        std::memcpy(&s[pick(s.size() - 3)], &w, 4);
      }
      break;
    case 3:
      s.resize(pick(s.size() + 1));
      break;
    case 4: {
      const std::size_t at = pick(s.size() + 1), n = 1 + pick(64);
      std::string run(n, '\0');
      for (char& c : run) c = char(rng());
      s.insert(at, run);
      break;
    }
    case 5:
      if (!s.empty()) {
        const std::size_t at = pick(s.size());
        s.erase(at, 1 + pick(std::min<std::size_t>(64, s.size() - at)));
      }
      break;
    case 6:
      if (!s.empty()) {
        const std::size_t at = pick(s.size()), n = 1 + pick(std::min<std::size_t>(256, s.size() - at));
        s.insert(pick(s.size() + 1), s.substr(at, n));
      }
      break;
    default: {
      const std::size_t at = s.find_first_of("0123456789", pick(s.size() + 1));
      if (at != std::string::npos) s.insert(at, "99999999999");
      else if (!s.empty()) s[pick(s.size())] = '9';
    }
  }
  return s;
}

int usage(const char* why) {
  std::fprintf(stderr, "tof_fuzz_replay: %s\nusage: tof_fuzz_replay TARGET [-mutations=N] [-max_total_time=S] "
               "[-seed=N] [FILE|DIR]...\ntargets:", why);
  for (const Entry& e : kTargets) std::fprintf(stderr, " %s", e.name);
  std::fprintf(stderr, "\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage("no target named");
  const Entry* target = nullptr;
  for (const Entry& e : kTargets)
    if (std::strcmp(e.name, argv[1]) == 0) target = &e;
  if (!target) return usage((std::string("unknown target '") + argv[1] + "'").c_str());

  long mutations = 0, seconds = 0;
  unsigned long long seed = 1;
  std::vector<std::filesystem::path> inputs;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* flag) { return a.rfind(flag, 0) == 0 ? a.c_str() + std::strlen(flag) : nullptr; };
    const char* mutationsValue = value("-mutations=");
    const char* secondsValue = value("-max_total_time=");
    const char* seedValue = value("-seed=");
    if (mutationsValue) mutations = std::atol(mutationsValue);
    else if (secondsValue) seconds = std::atol(secondsValue);
    else if (seedValue) seed = std::strtoull(seedValue, nullptr, 10);
    else if (value("-runs=")) continue;
    else if (!a.empty() && a[0] == '-') return usage(("unknown option '" + a + "'").c_str());
    else {
      std::error_code ec;
      if (std::filesystem::is_directory(a, ec)) {
        for (const auto& f : std::filesystem::recursive_directory_iterator(a))
          if (f.is_regular_file()) inputs.push_back(f.path());
      } else if (std::filesystem::is_regular_file(a, ec)) {
        inputs.push_back(a);
      } else {
        return usage(("no such file or folder '" + a + "'").c_str());
      }
    }
  }
  std::sort(inputs.begin(), inputs.end());  // the same order on every machine

  std::vector<std::string> seeds;
  for (const auto& p : inputs) seeds.push_back(tof::fuzz::readBytes(p.string()));
  auto run = [&](const std::string& bytes) {
    target->run(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  };
  run(std::string());  // the empty input, which every target must take (libFuzzer starts with it)
  for (const std::string& s : seeds) run(s);

  // Mutations round-robin over the seeds, so a time limit cuts every seed's share alike.
  const auto start = std::chrono::steady_clock::now();
  std::mt19937_64 rng(seed);
  long done = 0;
  for (long round = 0; round < mutations && !seeds.empty(); ++round) {
    for (const std::string& s : seeds) {
      std::string m = mutate(s, rng);
      if (rng() % 3 == 0) m = mutate(std::move(m), rng);  // a second damage now and then
      run(m);
      ++done;
    }
    if (seconds > 0 && std::chrono::steady_clock::now() - start > std::chrono::seconds(seconds)) break;
  }
  if (seeds.empty()) std::printf("tof_fuzz_replay %s: no seed inputs, only the empty input ran\n", target->name);
  else
    std::printf("tof_fuzz_replay %s: %zu seed inputs, %ld mutations (seed %llu), no crash\n", target->name,
                seeds.size(), done, seed);
  return 0;
}
