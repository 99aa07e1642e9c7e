#pragma once
// UTF-8, the only text the project's files hold (JSON): text a user gives in another encoding (a
// Latin-1 folder name, a class name typed in a Latin-1 terminal) is found before it is stored.
#include <cstddef>
#include <string>
#include <vector>

namespace tof::serial {

/// One character of a UTF-8 text: its code point and its bytes.
struct CodePoint {
  char32_t code;
  size_t bytes;
  bool valid;  ///< false: the byte at the offset begins no whole, shortest sequence of a Unicode
               ///< scalar value (code U+FFFD, bytes 1)
};
/// The character that begins at byte `i` (< text.size()) of `text`.
CodePoint codePointAt(const std::string& text, size_t i);

/// The offset of the first byte of `text` that is not part of a whole, shortest UTF-8 sequence of
/// a Unicode scalar value, or std::string::npos when `text` is UTF-8.
size_t invalidUtf8At(const std::string& text);

/// "" when `text` is UTF-8, else the reason to put in a message: "is not UTF-8 text (byte 0xFC)".
std::string notUtf8(const std::string& text);

/// `text` as UTF-8, for a name or a path that a file only shows (a model's sources, a rig's name):
/// UTF-8 stays as it is, and each byte that is not UTF-8 is read as its Latin-1 letter (0xFC is
/// "ü"), the encoding such names most often come in. Never for a path that is read back to find
/// a file.
std::string asUtf8(const std::string& text);
/// asUtf8 of each.
std::vector<std::string> asUtf8(const std::vector<std::string>& texts);

}  // namespace tof::serial
