#include "lexer.hpp"

#include <cctype>
#include <cstdio>

namespace ctamp::pddl::detail {

namespace {
bool is_symbol_char(unsigned char c) {
  return std::isalnum(c) || c == '-' || c == '_' || c == ':' || c == '.' || c == '+' || c == '*' ||
         c == '/' || c == '<' || c == '>' || c == '=' || c == '!' || c == '@' || c == '#' || c == '$' ||
         c == '%' || c == '&' || c == '^' || c == '~' || c == '[' || c == ']';
}

bool looks_numeric(const std::string& s) {
  if (s.empty()) return false;
  std::size_t i = (s[0] == '-' || s[0] == '+') ? 1 : 0;
  if (i == s.size()) return false;
  bool digit = false, dot = false;
  for (; i < s.size(); ++i) {
    if (std::isdigit(static_cast<unsigned char>(s[i]))) {
      digit = true;
    } else if (s[i] == '.' && !dot) {
      dot = true;
    } else {
      return false;
    }
  }
  return digit;
}
}  // namespace

std::string describe(const Token& t) {
  switch (t.kind) {
    case Token::Kind::kLParen: return "'('";
    case Token::Kind::kRParen: return "')'";
    case Token::Kind::kEnd: return "end of input";
    default: return "'" + t.text + "'";
  }
}

std::vector<Token> tokenize(const std::string& text, const std::string& file, const ParseLimits& limits) {
  std::vector<Token> out;
  int line = 1, col = 1, depth = 0;
  std::size_t i = 0;
  const std::size_t n = text.size();
  auto error = [&](const std::string& msg, const std::string& found) {
    throw ParseError({file, line, col}, msg, "", found);
  };
  while (i < n) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      ++line;
      col = 1;
      ++i;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
      ++col;
      ++i;
      continue;
    }
    if (c == ';') {
      while (i < n && text[i] != '\n') {
        ++i;
        ++col;
      }
      continue;
    }
    Token t;
    t.line = line;
    t.column = col;
    if (c == '(') {
      if (++depth > limits.max_nesting_depth) {
        error("nesting deeper than the limit of " + std::to_string(limits.max_nesting_depth) + " parentheses",
              "'('");
      }
      t.kind = Token::Kind::kLParen;
      ++i;
      ++col;
    } else if (c == ')') {
      if (--depth < 0) error("unbalanced ')': no matching '('", "')'");
      t.kind = Token::Kind::kRParen;
      ++i;
      ++col;
    } else if (c == '?' || is_symbol_char(c)) {
      const std::size_t start = i;
      ++i;
      while (i < n && is_symbol_char(static_cast<unsigned char>(text[i]))) ++i;
      t.text = text.substr(start, i - start);
      for (char& ch : t.text) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
      col += static_cast<int>(i - start);
      if (c == '?') {
        if (t.text.size() == 1) {
          col -= static_cast<int>(i - start);
          error("a variable needs a name after '?'", "'?'");
        }
        t.kind = Token::Kind::kVariable;
      } else {
        t.kind = looks_numeric(t.text) ? Token::Kind::kNumber : Token::Kind::kSymbol;
      }
    } else {
      char buf[16];
      if (c >= 0x20 && c < 0x7f) {
        std::snprintf(buf, sizeof buf, "'%c'", c);
      } else {
        std::snprintf(buf, sizeof buf, "byte 0x%02x", c);
      }
      error(std::string("unexpected character ") + buf + " (not valid in PDDL)", buf);
    }
    out.push_back(std::move(t));
  }
  Token end;
  end.kind = Token::Kind::kEnd;
  end.line = line;
  end.column = col;
  out.push_back(end);
  return out;
}

}  // namespace ctamp::pddl::detail
