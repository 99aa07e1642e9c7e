#include "core/importers/detail/file_layout.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error/errors.h"
#include "core/serial/atomic_file.h"
#include "core/serial/natural_order.h"

namespace fs = std::filesystem;

namespace tof::importers {

namespace {

// Matches a name against a pattern with at most one '*'; sets `star` to what it matched.
bool globMatch(const std::string& name, const std::string& pattern, std::string& star) {
  const size_t p = pattern.find('*');
  if (p == std::string::npos) {
    star.clear();
    return name == pattern;
  }
  const std::string pre = pattern.substr(0, p), post = pattern.substr(p + 1);
  if (name.size() < pre.size() + post.size()) return false;
  if (name.compare(0, pre.size(), pre) != 0) return false;
  if (name.compare(name.size() - post.size(), post.size(), post) != 0) return false;
  star = name.substr(pre.size(), name.size() - pre.size() - post.size());
  return true;
}

}  // namespace

std::map<std::string, std::string> matchFiles(const std::string& folder, const std::string& pattern,
                                              const std::vector<std::string>& exclude) {
  std::map<std::string, std::string> out;
  const fs::path rel(pattern);
  const fs::path dir = fs::path(folder) / rel.parent_path();
  const std::string namePattern = rel.filename().string();
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (!entry.is_regular_file(ec)) continue;
    const std::string name = entry.path().filename().string();
    std::string key, ignored;
    if (!globMatch(name, namePattern, key)) continue;
    bool excluded = false;
    for (const auto& x : exclude)  // another stream's pattern claims files of its own folder only
      excluded = excluded || (fs::path(x).parent_path() == rel.parent_path() &&
                              globMatch(name, fs::path(x).filename().string(), ignored));
    if (!excluded) out[key] = entry.path().string();
  }
  return out;
}

bool hasFiles(const std::string& folder, const std::string& pattern) { return !matchFiles(folder, pattern).empty(); }

bool fileContains(const std::string& path, const std::string& text) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec) || fs::file_size(path, ec) > (8u << 20)) return false;
  return serial::readFileBytes(path).find(text) != std::string::npos;
}

std::string extensionOf(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

std::vector<std::string> sortedKeys(const std::map<std::string, std::string>& files) {
  std::vector<std::string> keys;
  for (const auto& [k, v] : files) keys.push_back(k);
  std::sort(keys.begin(), keys.end(), serial::naturalLess);
  return keys;
}

std::optional<std::int64_t> timestampFromName(const std::string& key) {
  // PCL grabbers: frame_20121214T142255.814212
  const size_t t = key.find('T');
  if (t != std::string::npos && t >= 8 && key.size() >= t + 7) {
    const std::string date = key.substr(t - 8, 8), time = key.substr(t + 1, 6);
    if (std::all_of(date.begin(), date.end(), ::isdigit) && std::all_of(time.begin(), time.end(), ::isdigit)) {
      std::tm tm{};
      tm.tm_year = std::stoi(date.substr(0, 4)) - 1900;
      tm.tm_mon = std::stoi(date.substr(4, 2)) - 1;
      tm.tm_mday = std::stoi(date.substr(6, 2));
      tm.tm_hour = std::stoi(time.substr(0, 2));
      tm.tm_min = std::stoi(time.substr(2, 2));
      tm.tm_sec = std::stoi(time.substr(4, 2));
      std::int64_t ns = static_cast<std::int64_t>(timegm(&tm)) * 1000000000LL;
      size_t f = t + 7;
      if (f < key.size() && key[f] == '.') {
        std::string frac;
        for (size_t k = f + 1; k < key.size() && std::isdigit(static_cast<unsigned char>(key[k])); ++k) frac += key[k];
        if (!frac.empty()) ns += static_cast<std::int64_t>(std::llround(std::stod("0." + frac) * 1e9));
      }
      return ns;
    }
  }
  // TUM and friends: seconds since the epoch with a fraction, the whole key.
  if (!key.empty() && key.find('.') != std::string::npos &&
      std::all_of(key.begin(), key.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)) || c == '.'; }) &&
      std::count(key.begin(), key.end(), '.') == 1 && key.find('.') >= 6) {
    const size_t dot = key.find('.');
    std::string frac = key.substr(dot + 1);
    frac.resize(9, '0');
    return std::stoll(key.substr(0, dot)) * 1000000000LL + std::stoll(frac);
  }
  return std::nullopt;
}

std::vector<TimedFile> readTimedList(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw FileNotFoundError(path, "cannot open the list file");
  std::vector<TimedFile> out;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream s(line);
    TimedFile f;
    f.line = number;
    if (!(s >> f.seconds >> f.path) || !std::isfinite(f.seconds))
      throw BadInputError(path + ":" + std::to_string(number), "expected \"timestamp file\", found \"" + line + "\"");
    if (!out.empty() && f.seconds < out.back().seconds)
      throw BadInputError(path + ":" + std::to_string(number),
                          "timestamps go back in time (" + std::to_string(f.seconds) + " after " +
                              std::to_string(out.back().seconds) + ")");
    out.push_back(std::move(f));
  }
  return out;
}

std::vector<std::pair<size_t, size_t>> associateByTime(const std::vector<TimedFile>& a,
                                                       const std::vector<TimedFile>& b, double maxGapS) {
  // Candidate pairs within the gap (both lists are sorted by time), then greedy by gap (ties by
  // a's, then b's order). Each entry of `a` takes at most the kNearest entries of `b` nearest it:
  // a sensor's list has one or two within the gap, and a list of many equal times (a damaged
  // file, found fuzzing) stays O(n log n) instead of n^2 candidates (memory and time).
  constexpr size_t kNearest = 16;
  struct Candidate {
    double gap;
    size_t i, j;
  };
  std::vector<Candidate> cands;
  for (size_t i = 0; i < a.size(); ++i) {
    const double t = a[i].seconds;
    size_t r = static_cast<size_t>(
        std::lower_bound(b.begin(), b.end(), t, [](const TimedFile& f, double v) { return f.seconds < v; }) - b.begin());
    size_t l = r;
    for (size_t k = 0; k < kNearest; ++k) {
      const double gl = l > 0 ? t - b[l - 1].seconds : HUGE_VAL, gr = r < b.size() ? b[r].seconds - t : HUGE_VAL;
      if (std::min(gl, gr) > maxGapS) break;
      if (gl <= gr) {
        --l;
        cands.push_back({std::abs(t - b[l].seconds), i, l});
      } else {
        cands.push_back({std::abs(t - b[r].seconds), i, r});
        ++r;
      }
    }
  }
  std::sort(cands.begin(), cands.end(), [](const Candidate& x, const Candidate& y) {
    return x.gap != y.gap ? x.gap < y.gap : x.i != y.i ? x.i < y.i : x.j < y.j;
  });
  std::vector<char> usedA(a.size(), 0), usedB(b.size(), 0);
  std::vector<std::pair<size_t, size_t>> pairs;
  for (const auto& c : cands) {
    if (usedA[c.i] || usedB[c.j]) continue;
    usedA[c.i] = usedB[c.j] = 1;
    pairs.emplace_back(c.i, c.j);
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

}  // namespace tof::importers
