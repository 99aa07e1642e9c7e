#pragma once
// Core's error messages in the user's language. Core has no Qt and writes its messages in
// English ("PATH: cannot create folder: Permission denied"); here the fixed part of the messages
// a user meets most (file not found, bad input, unsupported format, write errors) is looked up in
// a table of templates marked for lupdate (context "tof::CoreErrors") and translated, while the
// variable parts (paths, names, numbers, the system's reason) are kept as they came. A message
// not in the table stays in English.
#include <QString>
#include <exception>
#include <string>

#include "core/error/text.h"

namespace tof::widgets {

/// Core's descriptive texts (import plans' notes and sources, calibration's findings) in the
/// user's language: the template is translated (context "tof::CoreTexts", listed for lupdate in
/// core_error_text.cpp), the arguments put in, nested templates translated too, data kept as it
/// is. A template without a translation stays in English.
QString coreText(const Text& text);

/// `message` (an exception's what()) with its last fixed part translated.
QString coreErrorText(const std::string& message);
inline QString coreErrorText(const std::exception& e) { return coreErrorText(std::string(e.what())); }

}  // namespace tof::widgets
