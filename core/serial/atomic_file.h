#pragma once
// Every file the project writes goes through here: written to a temporary file in the same
// folder, flushed to disk, then renamed over the target, so a reader never sees half a file
// and a failed write leaves the old file as it was.
#include <string>
#include <vector>

namespace tof::serial {

void writeFileAtomic(const std::string& path, const std::string& bytes);
void writeFileAtomic(const std::string& path, const std::vector<unsigned char>& bytes);

/// Reads a whole file; throws FileNotFoundError if it cannot be opened.
std::string readFileBytes(const std::string& path);

}  // namespace tof::serial
