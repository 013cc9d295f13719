#pragma once
// Internal to src/robot: a guard run before TinyXML sees a file (URDF, SRDF).

#include <algorithm>
#include <cstddef>
#include <string>

namespace ctamp::robot::detail {

// TinyXML parses nested elements by recursion: a hostile file nested some ten
// thousand levels deep overflows the stack. URDF needs five levels; this many
// is far more than any robot description and far less than a stack holds.
inline constexpr int kMaxXmlDepth = 256;

// The line of the first element start tag nested deeper than `limit`, or 0.
// Skips comments, CDATA, processing instructions, declarations and quoted
// attribute values the way TinyXML reads them; errs on the side of counting
// an element (unknown '<' constructs count as one level).
inline int line_too_deep(const std::string& xml, int limit) {
  int depth = 0, line = 1;
  const std::size_t n = xml.size();
  auto skip_to = [&](std::size_t& i, const char* end) {
    const std::size_t k = xml.find(end, i);
    const std::size_t stop = k == std::string::npos ? n : k + std::char_traits<char>::length(end);
    line += static_cast<int>(std::count(xml.begin() + static_cast<std::ptrdiff_t>(i),
                                        xml.begin() + static_cast<std::ptrdiff_t>(stop), '\n'));
    i = stop;
  };
  std::size_t i = 0;
  while (i < n) {
    const char c = xml[i];
    if (c == '\n') ++line;
    if (c != '<') {
      ++i;
      continue;
    }
    if (xml.compare(i, 4, "<!--") == 0) {
      skip_to(i, "-->");
    } else if (xml.compare(i, 9, "<![CDATA[") == 0) {
      skip_to(i, "]]>");
    } else if (xml.compare(i, 2, "<?") == 0) {
      skip_to(i, "?>");
    } else if (xml.compare(i, 2, "<!") == 0 || xml.compare(i, 2, "</") == 0) {
      if (xml[i + 1] == '/' && depth > 0) --depth;
      skip_to(i, ">");
    } else {
      // A start tag: up to '>' outside quoted attribute values ('=' then a quote).
      const int tag_line = line;
      ++i;
      bool self_closing = false, after_equals = false;
      while (i < n && xml[i] != '>') {
        const char t = xml[i];
        if (t == '\n') ++line;
        if (after_equals && (t == '"' || t == '\'')) {
          const char quote[2] = {t, '\0'};
          ++i;
          skip_to(i, quote);
          after_equals = false;
          continue;
        }
        if (t == '=') after_equals = true;
        else if (t != ' ' && t != '\t' && t != '\r' && t != '\n') after_equals = false;
        self_closing = t == '/';
        ++i;
      }
      if (i < n) ++i;  // '>'
      if (!self_closing && ++depth > limit) return tag_line;
    }
  }
  return 0;
}

}  // namespace ctamp::robot::detail
