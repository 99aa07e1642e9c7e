#pragma once
// JSON documents with a format name and version, read and written one way, for every core
// module that stores one. Public within core (and its tests); nlohmann is in the signatures, so
// widgets and app use the modules' own read/write functions instead.
#include <nlohmann/json.hpp>
#include <string>

namespace tof::serial {

/// Parses a JSON file; throws FileNotFoundError / BadInputError naming the file and the line.
nlohmann::json readJsonFile(const std::string& path);

/// Checks "format" and "version": UnsupportedFormatError for another format or a newer version.
int checkFormat(const nlohmann::json& j, const std::string& format, int newestVersion,
                const std::string& path);

/// Pretty-printed, written atomically. WriteError naming `path` (nothing written) when a text in
/// `j` is not UTF-8, the only text JSON holds (a Latin-1 folder name, a name typed in a Latin-1
/// terminal): a caller that takes such text from the user says so first (core/serial/utf8.h).
void writeJsonFile(const std::string& path, const nlohmann::json& j);

/// FNV-1a 64 (hex, basis kModelDigestBasis) of the compact dump: stored beside a document's content
/// to detect corruption.
std::string contentDigest(const nlohmann::json& content);

/// The current time as documents record it: ISO 8601 UTC to the second ("2026-12-16T23:15:32Z").
std::string utcNow();

/// Field access with messages that name the file and the field.
const nlohmann::json& field(const nlohmann::json& j, const char* key, const std::string& path);
double numberField(const nlohmann::json& j, const char* key, const std::string& path);
int intField(const nlohmann::json& j, const char* key, const std::string& path);
std::string stringField(const nlohmann::json& j, const char* key, const std::string& path);

}  // namespace tof::serial
