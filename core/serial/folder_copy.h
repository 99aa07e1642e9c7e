#pragma once
// Copying a folder with the reason a copy failed kept. std::filesystem::copy (libstdc++'s
// sendfile path) reports a short copy as "Input/output error" and names the source, so a full
// disk during File > Save Project As read as a broken disk; here the file written and the
// system's reason ("File too large", "No space left on device") are what the message says.
#include <string>

namespace tof::serial {

/// Copies the folder `from` (its files, folders and symbolic links, links copied as links) to
/// `to`, which must not exist yet (made here, parents included). Throws WriteError naming the
/// file of `to` that could not be made or written and why, and BadInputError naming a file of
/// `from` that could not be read. What was copied before a failure stays: copy into a staging
/// folder and remove it on failure.
void copyFolder(const std::string& from, const std::string& to);

/// Copies the file `from` to `to`, which must not exist yet, with the same messages: WriteError
/// naming `to` and the system's reason ("No space left on device"), BadInputError naming `from`.
/// On failure the part of `to` written is removed. (For copies std::filesystem::copy_file would
/// make: its failure on a full disk reads "Input/output error" and names the source.)
void copyFile(const std::string& from, const std::string& to);

}  // namespace tof::serial
