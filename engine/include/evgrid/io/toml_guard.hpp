// evgrid/io/toml_guard.hpp — bounds checked on TOML text before toml++ parses it.
//
// toml++ parses dotted keys and nested arrays and inline tables recursively: a hostile or broken
// file (a key of 50 000 dotted parts, 10 000 nested brackets) would exhaust the stack and crash
// the process instead of giving an error. Every TOML input evgrid reads (scenarios, --set values,
// study files, grid files) goes through check_toml_bounds() first. (Built into evgrid_grid, the
// lowest library that reads TOML, and so into libevgrid.)
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

namespace evgrid::io {

inline constexpr std::size_t kTomlMaxBytes = 64u << 20;   ///< 64 MiB per file or value
inline constexpr int kTomlMaxDottedParts = 64;            ///< parts of one dotted key
inline constexpr int kTomlMaxNesting = 64;                ///< nested [ ] and { } in one value

/// Throws InputError(file, line, ...) if `text` is larger than kTomlMaxBytes, has a key of more
/// than kTomlMaxDottedParts parts, or nests arrays / inline tables deeper than kTomlMaxNesting.
/// Strings (basic, literal, multi-line) and comments are skipped; a dot between two digits
/// (a number) does not count. `first_line` is the line number of the text's first line.
void check_toml_bounds(std::string_view text, const std::filesystem::path& file, int first_line = 1);

/// The whole file as text (bounds not checked). Throws InputError if it cannot be read.
std::string read_toml_text(const std::filesystem::path& file);

}  // namespace evgrid::io
