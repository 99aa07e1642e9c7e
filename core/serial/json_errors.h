#pragma once
// nlohmann's own errors in a reader of a JSON document (core/serial/json_file.h): a field of
// another type than the reader asks (j.value() or get<T>() on it), a number out of the type's
// range. Every reader of a JSON document ends in a catch that calls this (found by fuzz/).
#include <nlohmann/json.hpp>
#include <string>

namespace tof::serial {

/// Throws BadInputError naming the file and what nlohmann says.
[[noreturn]] void throwJsonContentError(const std::string& path, const nlohmann::json::exception& e);

}  // namespace tof::serial
