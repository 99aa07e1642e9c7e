#pragma once
// One exception hierarchy for all of core. Every message says what was wrong and where
// (file, frame, field), so the GUI and tofcli can show it as it is.
#include <stdexcept>
#include <string>

namespace tof {

/// Base of every error core reports.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// A file or folder that exists but whose content is wrong (truncated, wrong size, bad JSON).
class BadInputError : public Error {
 public:
  BadInputError(const std::string& where, const std::string& what)
      : Error(where.empty() ? what : where + ": " + what), where_(where) {}
  const std::string& where() const { return where_; }

 private:
  std::string where_;
};

/// A file that cannot be found or opened.
class FileNotFoundError : public BadInputError {
 public:
  explicit FileNotFoundError(const std::string& path, const std::string& what = "file not found")
      : BadInputError(path, what) {}
};

/// Content in a format (or format version) this build does not read.
class UnsupportedFormatError : public BadInputError {
 public:
  using BadInputError::BadInputError;
};

/// Writing failed (disk full, read-only folder, ...). Nothing was half-written.
class WriteError : public Error {
 public:
  WriteError(const std::string& path, const std::string& what) : Error(path + ": " + what) {}
};

/// An argument outside what a function accepts (a programming or settings error).
class InvalidArgumentError : public Error {
 public:
  using Error::Error;
};

/// Calibration cannot be done with the data given; the message says what to change.
class CalibrationError : public Error {
 public:
  using Error::Error;
};

/// A long job was cancelled by its caller; whatever it was writing was discarded.
class CancelledError : public Error {
 public:
  CancelledError() : Error("cancelled") {}
};

}  // namespace tof
