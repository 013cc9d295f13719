#include "ctamp/pddl/error.hpp"

namespace ctamp::pddl {

std::string SourceLocation::str() const {
  std::string s = file.empty() ? std::string("<input>") : file;
  if (line > 0) {
    s += ":" + std::to_string(line);
    if (column > 0) s += ":" + std::to_string(column);
  }
  return s;
}

ParseError::ParseError(SourceLocation loc, std::string message, std::string expected, std::string found)
    : std::runtime_error(loc.str() + ": error: " + message),
      loc_(std::move(loc)),
      message_(std::move(message)),
      expected_(std::move(expected)),
      found_(std::move(found)) {}

}  // namespace ctamp::pddl
