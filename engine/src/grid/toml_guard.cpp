#include "evgrid/io/toml_guard.hpp"

#include <cctype>
#include <fstream>
#include <sstream>

#include "evgrid/errors.hpp"

namespace evgrid::io {

void check_toml_bounds(std::string_view t, const std::filesystem::path& file, int first_line) {
  if (t.size() > kTomlMaxBytes)
    throw InputError(file, 0, std::to_string(t.size()) + " bytes: expected at most " + std::to_string(kTomlMaxBytes) +
                                  " bytes of TOML");
  int line = first_line, dots = 0, depth = 0;
  auto digit = [&](std::size_t i) { return i < t.size() && std::isdigit(static_cast<unsigned char>(t[i])) != 0; };
  for (std::size_t i = 0; i < t.size(); ++i) {
    const char c = t[i];
    if (c == '\n') {
      ++line;
      dots = 0;  // a key cannot span lines
      continue;
    }
    if (c == '#') {  // a comment, to the end of the line
      while (i + 1 < t.size() && t[i + 1] != '\n') ++i;
      continue;
    }
    if (c == '"' || c == '\'') {
      const bool multi = t.substr(i, 3) == std::string(3, c);
      const std::string_view close = multi ? std::string_view(c == '"' ? "\"\"\"" : "'''") : std::string_view(&t[i], 1);
      std::size_t j = i + (multi ? 3 : 1);
      for (; j < t.size(); ++j) {
        if (t[j] == '\n') ++line;
        if (c == '"' && t[j] == '\\') {
          ++j;
          if (j < t.size() && t[j] == '\n') ++line;
          continue;
        }
        if (!multi && t[j] == '\n') break;  // unterminated: the parser says so
        if (t.substr(j, close.size()) == close) break;
      }
      i = j + close.size() - 1;
      if (i >= t.size()) break;
      continue;
    }
    if (c == '.' && !(i > 0 && digit(i - 1) && digit(i + 1))) {
      if (++dots >= kTomlMaxDottedParts)
        throw InputError(file, line, "a key of more than " + std::to_string(kTomlMaxDottedParts) +
                                         " dotted parts; expected a shorter key");
    } else if (c == '=' || c == ',' || c == ']') {
      dots = 0;
    }
    if (c == '[' || c == '{') {
      if (++depth > kTomlMaxNesting)
        throw InputError(file, line, "arrays or inline tables nested more than " + std::to_string(kTomlMaxNesting) +
                                         " deep; expected a flatter value");
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
}

std::string read_toml_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, 0, "cannot open the file");
  std::ostringstream b;
  b << in.rdbuf();
  return b.str();
}

}  // namespace evgrid::io
