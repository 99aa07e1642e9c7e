#pragma once
// The order people number files in: "img2" before "img10". The importers sort a folder's
// frames by it, calibration a selection of checkerboard images, the experiments a data set's
// instances.
#include <string>

namespace tof::serial {

/// Natural order of names and paths: runs of digits compare by value ("left2" before "left10",
/// "007" as 7), the rest letter by letter ignoring case; names equal but for case or leading
/// zeros compare byte by byte, so that it is a strict order (std::sort, std::map).
bool naturalLess(const std::string& a, const std::string& b);

}  // namespace tof::serial
