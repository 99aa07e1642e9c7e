#include "core/serial/natural_order.h"

#include <cctype>

namespace tof::serial {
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

}  // namespace tof::serial
