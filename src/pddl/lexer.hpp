#pragma once
// Internal: the PDDL tokenizer. Not installed.
#include <string>
#include <vector>

#include "ctamp/pddl/error.hpp"

namespace ctamp::pddl::detail {

struct Token {
  enum class Kind { kLParen, kRParen, kSymbol, kVariable, kNumber, kEnd };
  Kind kind = Kind::kEnd;
  std::string text;  // lower-cased for symbols and variables
  int line = 0;
  int column = 0;
};

// Splits `text` into tokens; throws ParseError on characters that cannot start a
// token, on unbalanced parentheses beyond the nesting limit.
std::vector<Token> tokenize(const std::string& text, const std::string& file, const ParseLimits& limits);

// How a token is shown in "found ..." parts of messages.
std::string describe(const Token& t);

}  // namespace ctamp::pddl::detail
