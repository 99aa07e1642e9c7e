#pragma once
// Core-internal: finding a recording's files by name pattern and pairing them.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace tof::importers {

/// Files under `folder` matching `pattern` (relative, may contain one sub-folder level such as
/// "depth/*.png"; one '*' matches any run of characters without '/'). Maps what '*' matched to
/// the path. Files matching one of the `exclude` patterns (in the same folder) are skipped.
std::map<std::string, std::string> matchFiles(const std::string& folder, const std::string& pattern,
                                              const std::vector<std::string>& exclude = {});

/// Whether any file under `folder` matches `pattern` (as matchFiles).
bool hasFiles(const std::string& folder, const std::string& pattern);

/// Whether `path` is a file of at most 8 MiB that contains `text` (a calibration file's marker).
bool fileContains(const std::string& path, const std::string& text);

/// The extension in lower case, with its dot (".png").
std::string extensionOf(const std::string& path);

/// Keys in natural order (naturalLess, core/serial/natural_order.h: "frame2" before "frame10").
std::vector<std::string> sortedKeys(const std::map<std::string, std::string>& files);

/// A timestamp in a frame's name: seconds with a fraction ("1305031102.175304", TUM) or
/// "YYYYMMDDTHHMMSS.ffffff" (PCL's grabbers). Nanoseconds, nothing if the name has none.
std::optional<std::int64_t> timestampFromName(const std::string& key);

/// One line of a TUM-style list ("timestamp path"; '#' comments).
struct TimedFile {
  double seconds = 0;
  std::string path;
  int line = 0;
};
/// Reads a TUM list file; BadInputError naming the file and line for a malformed line or
/// timestamps that go back in time.
std::vector<TimedFile> readTimedList(const std::string& path);

/// Pairs each entry of `a` with the nearest of `b` in time if within maxGapS, each `b` used
/// once (greedy by smallest gap, as TUM's associate.py). Result: pairs of indices, by a's order.
std::vector<std::pair<size_t, size_t>> associateByTime(const std::vector<TimedFile>& a,
                                                       const std::vector<TimedFile>& b, double maxGapS);

}  // namespace tof::importers
