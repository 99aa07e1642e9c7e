#include "core/serial/json_file.h"

#include "core/serial/json_errors.h"

#include <ctime>

#include "core/error/errors.h"
#include "core/memory/memory_bound.h"
#include "core/serial/atomic_file.h"

#include "core/serial/digest.h"

namespace tof::serial {

std::string utcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

namespace {

// nlohmann's message without its "[json.exception.type_error.302] " prefix, at most 100 characters.
std::string nlohmannText(const nlohmann::json::exception& e) {
  std::string what = e.what();
  const size_t bracket = what.find("] ");
  if (bracket != std::string::npos) what.erase(0, bracket + 2);
  if (what.size() > 100) what = what.substr(0, 100) + "...";
  return what;
}

// An upper bound of what nlohmann::json allocates for `text` (x86-64, libstdc++, glibc malloc):
// a value 16 bytes in its parent, an array element up to three times that (a vector's capacity
// doubles, and the old and new buffers are both held while it moves),
// an array's vector 32 bytes, an object's map 64, a member's map node 96, a string 48 bytes plus
// its characters. One pass, outside strings: every element follows a '[' or a ','; every member
// has a ':'. Measured against the parse's peak resident growth in tests/core/resource.
std::uint64_t jsonParseBytes(const std::string& text) {
  std::uint64_t arrays = 0, objects = 0, members = 0, commas = 0, strings = 0, stringBytes = 0;
  bool inString = false, escaped = false;
  for (const char c : text) {
    if (inString) {
      ++stringBytes;
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        inString = false;
      continue;
    }
    switch (c) {
      case '"': inString = true, ++strings; break;
      case '[': ++arrays; break;
      case '{': ++objects; break;
      case ':': ++members; break;
      case ',': ++commas; break;
      default: break;
    }
  }
  return 48 * (commas + arrays + 1) + 32 * arrays + 64 * objects + 96 * members + 72 * strings + stringBytes;
}

}  // namespace

nlohmann::json readJsonFile(const std::string& path) {
  const std::string text = readFileBytes(path);
  // Refused before parsing when the document would not fit: a JSON file of 2 GB is 10 to 40 GB
  // parsed, which the out-of-memory killer would otherwise end halfway through.
  memory::checkFitsInMemory(path, text.size() + jsonParseBytes(text),
                            "parsing this " + memory::memorySizeText(text.size()) + " JSON file");
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is the offset of the error; turn it into a line number for the user.
    size_t line = 1;
    for (size_t i = 0; i < text.size() && i + 1 < e.byte; ++i)
      if (text[i] == '\n') ++line;
    throw BadInputError(path, "not valid JSON (line " + std::to_string(line) + ")");
  } catch (const nlohmann::json::exception& e) {
    // out_of_range 406: a number beyond double's range ("1e999"), found by the fuzz targets.
    throw BadInputError(path, "not valid JSON (" + nlohmannText(e) + ")");
  }
}

void throwJsonContentError(const std::string& path, const nlohmann::json::exception& e) {
  throw BadInputError(path, "not what this file should hold (" + nlohmannText(e) + ")");
}

int checkFormat(const nlohmann::json& j, const std::string& format, int newestVersion,
                const std::string& path) {
  if (!j.is_object()) throw BadInputError(path, "expected a JSON object at the top level");
  const auto f = j.find("format");
  if (f == j.end() || !f->is_string() || f->get<std::string>() != format)
    throw UnsupportedFormatError(path, "not a '" + format + "' file (its \"format\" field is " +
                                           (f == j.end() ? std::string("missing") : f->dump()) + ")");
  const auto v = j.find("version");
  if (v == j.end() || !v->is_number_integer())
    throw BadInputError(path, "missing or non-integer \"version\"");
  const int version = v->get<int>();
  if (version > newestVersion)
    throw UnsupportedFormatError(path, "written by a newer ToF Workbench (" + format + " version " +
                                           std::to_string(version) + "; this build reads up to " +
                                           std::to_string(newestVersion) + ")");
  if (version < 1) throw BadInputError(path, "invalid version " + std::to_string(version));
  return version;
}

void writeJsonFile(const std::string& path, const nlohmann::json& j) {
  std::string text;
  try {
    text = j.dump(2) + "\n";
  } catch (const nlohmann::json::type_error& e) {  // 316: a string that is not UTF-8
    throw WriteError(path, std::string("not written: it would hold text that is not UTF-8 (") + e.what() + ")");
  }
  writeFileAtomic(path, text);
}

std::string contentDigest(const nlohmann::json& content) {
  const std::string text = content.dump();
  return hex64(fnv1a(text.data(), text.size(), kModelDigestBasis));
}

const nlohmann::json& field(const nlohmann::json& j, const char* key, const std::string& path) {
  const auto it = j.find(key);
  if (it == j.end()) throw BadInputError(path, std::string("missing field \"") + key + "\"");
  return *it;
}

double numberField(const nlohmann::json& j, const char* key, const std::string& path) {
  const auto& v = field(j, key, path);
  if (!v.is_number()) throw BadInputError(path, std::string("field \"") + key + "\" is not a number");
  return v.get<double>();
}

int intField(const nlohmann::json& j, const char* key, const std::string& path) {
  const auto& v = field(j, key, path);
  if (!v.is_number_integer())
    throw BadInputError(path, std::string("field \"") + key + "\" is not an integer");
  return v.get<int>();
}

std::string stringField(const nlohmann::json& j, const char* key, const std::string& path) {
  const auto& v = field(j, key, path);
  if (!v.is_string()) throw BadInputError(path, std::string("field \"") + key + "\" is not a string");
  return v.get<std::string>();
}

}  // namespace tof::serial
