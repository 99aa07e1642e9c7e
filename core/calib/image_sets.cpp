#include "core/calib/image_sets.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>

namespace tof::calib {
namespace {

bool isDigit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }

/// -1, 0 or 1 as a run of digits [a, a + n) compares with [b, b + m) by value.
int compareNumbers(const char* a, size_t n, const char* b, size_t m) {
  while (n > 1 && *a == '0') ++a, --n;  // leading zeros do not count: 007 == 7
  while (m > 1 && *b == '0') ++b, --m;
  if (n != m) return n < m ? -1 : 1;
  const int c = std::char_traits<char>::compare(a, b, n);
  return c < 0 ? -1 : c > 0;
}

}  // namespace

std::string cameraOfImage(const std::string& path) {
  std::string stem = std::filesystem::path(path).stem().string();
  while (!stem.empty() && (isDigit(stem.back()) || stem.back() == '_' || stem.back() == '-')) stem.pop_back();
  return stem;
}

bool naturalLess(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (isDigit(a[i]) && isDigit(b[j])) {
      size_t ie = i, je = j;
      while (ie < a.size() && isDigit(a[ie])) ++ie;
      while (je < b.size() && isDigit(b[je])) ++je;
      if (const int c = compareNumbers(a.data() + i, ie - i, b.data() + j, je - j)) return c < 0;
      i = ie, j = je;
      continue;
    }
    const int ca = std::tolower(static_cast<unsigned char>(a[i])), cb = std::tolower(static_cast<unsigned char>(b[j]));
    if (ca != cb) return ca < cb;
    ++i, ++j;
  }
  if (i < a.size() || j < b.size()) return j < b.size();  // the shorter first
  return a < b;  // equal but for case or leading zeros: still one order
}

std::vector<std::vector<std::string>> splitImagesByCamera(const std::vector<std::string>& files) {
  std::map<std::string, std::vector<std::string>> groups;
  for (const std::string& f : files) groups[cameraOfImage(f)].push_back(f);
  auto sorted = [](std::vector<std::string> l) {
    std::sort(l.begin(), l.end(), naturalLess);
    return l;
  };
  if (groups.size() == 2 && groups.begin()->second.size() == std::next(groups.begin())->second.size())
    return {sorted(groups.begin()->second), sorted(std::next(groups.begin())->second)};
  return {sorted(files)};
}

}  // namespace tof::calib
