#include "core/serial/utf8.h"

#include <cstdio>

namespace tof::serial {

CodePoint codePointAt(const std::string& text, size_t i) {
  const auto byte = [&](size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned c = byte(i);
  if (c < 0x80) return {c, 1, true};
  const size_t length = c >= 0xC2 && c <= 0xDF ? 2 : c >= 0xE0 && c <= 0xEF ? 3 : c >= 0xF0 && c <= 0xF4 ? 4 : 0;
  if (length == 0 || i + length > text.size()) return {0xFFFD, 1, false};
  char32_t code = c & (0x7Fu >> length);
  for (size_t k = 1; k < length; ++k) {
    if ((byte(i + k) & 0xC0) != 0x80) return {0xFFFD, 1, false};
    code = (code << 6) | (byte(i + k) & 0x3Fu);
  }
  // Overlong forms, UTF-16 surrogates and values past U+10FFFF are not UTF-8.
  if ((length == 3 && code < 0x800) || (length == 4 && (code < 0x10000 || code > 0x10FFFF)) || (code >= 0xD800 && code <= 0xDFFF))
    return {0xFFFD, 1, false};
  return {code, length, true};
}

size_t invalidUtf8At(const std::string& text) {
  for (size_t i = 0; i < text.size();) {
    const CodePoint p = codePointAt(text, i);
    if (!p.valid) return i;
    i += p.bytes;
  }
  return std::string::npos;
}

std::string asUtf8(const std::string& text) {
  if (invalidUtf8At(text) == std::string::npos) return text;
  std::string out;
  for (size_t i = 0; i < text.size();) {
    const CodePoint p = codePointAt(text, i);
    if (p.valid) {
      out.append(text, i, p.bytes);
    } else {  // a Latin-1 byte, U+0080 to U+00FF
      const auto b = static_cast<unsigned char>(text[i]);
      out += static_cast<char>(0xC0 | (b >> 6));
      out += static_cast<char>(0x80 | (b & 0x3F));
    }
    i += p.bytes;
  }
  return out;
}

std::vector<std::string> asUtf8(const std::vector<std::string>& texts) {
  std::vector<std::string> out;
  out.reserve(texts.size());
  for (const std::string& t : texts) out.push_back(asUtf8(t));
  return out;
}

std::string notUtf8(const std::string& text) {
  const size_t at = invalidUtf8At(text);
  if (at == std::string::npos) return {};
  char b[8];
  std::snprintf(b, sizeof b, "0x%02X", static_cast<unsigned char>(text[at]));
  return std::string("is not UTF-8 text (byte ") + b + ")";
}

}  // namespace tof::serial
