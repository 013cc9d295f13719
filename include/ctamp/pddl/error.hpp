#pragma once
/// Error types of the PDDL front end. Every error carries the place in the
/// input (file, 1-based line and column) so a user can jump straight to it.

#include <stdexcept>
#include <string>

namespace ctamp::pddl {

/// A position in a PDDL source: file name (or "<string>"), 1-based line and column.
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;

  /// "file:line:col", the form compilers and editors understand.
  std::string str() const;
};

/// Thrown for malformed input: lexical errors, syntax errors and semantic errors
/// (undefined names, wrong arity, duplicates, unsupported requirements).
/// `what()` reads "file:line:col: error: message".
class ParseError : public std::runtime_error {
 public:
  ParseError(SourceLocation loc, std::string message, std::string expected = {},
             std::string found = {});

  const SourceLocation& location() const noexcept { return loc_; }
  /// The message without the location prefix.
  const std::string& message() const noexcept { return message_; }
  /// What the parser expected at this point (may be empty for semantic errors).
  const std::string& expected() const noexcept { return expected_; }
  /// What it found instead (may be empty).
  const std::string& found() const noexcept { return found_; }

 private:
  SourceLocation loc_;
  std::string message_;
  std::string expected_;
  std::string found_;
};

/// Limits that protect against hostile or runaway input. Exceeding one is a
/// ParseError naming the limit, never an out-of-memory kill.
struct ParseLimits {
  std::size_t max_file_bytes = 64u << 20;  ///< 64 MiB
  int max_nesting_depth = 512;             ///< parentheses
};

}  // namespace ctamp::pddl
