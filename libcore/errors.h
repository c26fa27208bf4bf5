#pragma once
//! \file The exceptions library code throws. Each type fixes the tool's exit code (CONTRACT.md):
//! usage 1, input 2, processing 3, output 4. Only a tool's main catches them.

#include <cstdint>
#include <stdexcept>
#include <string>

namespace core {

//! Where a problem is: a file and, for parse errors, a line (1-based) or a byte offset.
struct Location {
  std::string path;
  std::int64_t line = -1;  //!< 1-based line, or -1
  std::int64_t byte = -1;  //!< 0-based byte offset, or -1

  static Location at_line(std::string path, std::int64_t line) { return {std::move(path), line, -1}; }
  static Location at_byte(std::string path, std::int64_t byte) { return {std::move(path), -1, byte}; }
  //! "brain.ele, line 12", "a.ply, byte 300", "a.ply", or "" when nothing is known.
  std::string describe() const;
};

enum class ExitCode : int { ok = 0, usage = 1, input = 2, processing = 3, output = 4 };

//! Base of every medmesh error: a lowercase message without final period, and where.
class Error : public std::runtime_error {
 public:
  Error(ExitCode code, const std::string& what, Location where = {})
      : std::runtime_error(what), code_(code), where_(std::move(where)) {}
  ExitCode code() const { return code_; }
  const Location& where() const { return where_; }
  //! "WHAT (WHERE)" or "WHAT" when the location is empty.
  std::string message() const;

 private:
  ExitCode code_;
  Location where_;
};

struct UsageError : Error {
  explicit UsageError(const std::string& what, Location where = {})
      : Error(ExitCode::usage, what, std::move(where)) {}
};
//! The input is missing, unreadable, malformed, unsupported or empty.
struct InputError : Error {
  explicit InputError(const std::string& what, Location where = {})
      : Error(ExitCode::input, what, std::move(where)) {}
};
//! A malformed input, with the line or byte where parsing stopped.
struct ParseError : InputError {
  ParseError(const std::string& what, Location where) : InputError(what, std::move(where)) {}
};
struct ProcessingError : Error {
  explicit ProcessingError(const std::string& what, Location where = {})
      : Error(ExitCode::processing, what, std::move(where)) {}
};
struct OutputError : Error {
  explicit OutputError(const std::string& what, Location where = {})
      : Error(ExitCode::output, what, std::move(where)) {}
};

inline std::string Location::describe() const {
  std::string s = path;
  if (line >= 0) s += (s.empty() ? "" : ", ") + std::string("line ") + std::to_string(line);
  if (byte >= 0) s += (s.empty() ? "" : ", ") + std::string("byte ") + std::to_string(byte);
  return s;
}

inline std::string Error::message() const {
  const std::string where = where_.describe();
  return where.empty() ? std::string(what()) : std::string(what()) + " (" + where + ")";
}

}  // namespace core
