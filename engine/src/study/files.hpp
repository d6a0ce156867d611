// Small file helpers of the study runner and summary (internal).
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "evgrid/errors.hpp"

namespace evgrid::study::detail {

/// The whole file, or "" if it cannot be read.
inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return "";
  std::ostringstream b;
  b << in.rdbuf();
  return b.str();
}

/// Writes `text` to `p` atomically (a temporary file beside it, then rename): a reader never
/// sees half a file, an interrupted write leaves the old one. Throws evgrid::Error.
inline void write_atomic(const std::filesystem::path& p, const std::string& text) {
  const std::filesystem::path tmp = p.string() + ".tmp";
  {
    std::ofstream o(tmp, std::ios::binary | std::ios::trunc);
    if (!o) throw Error("cannot write " + tmp.string());
    o << text;
    if (!o.flush()) throw Error("cannot write " + tmp.string());
  }
  std::filesystem::rename(tmp, p);
}

}  // namespace evgrid::study::detail
