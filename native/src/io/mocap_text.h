// Private helpers of the mocap readers (ASF/AMC, BVH, CSV takes): tokenising
// by line, number parsing with locations, atomic writes.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "midimotion/core/error.h"
#include "midimotion/core/file_io.h"

namespace midimotion::io::detail {

// Writes `text` to a temporary file beside `path`, then renames it over
// `path`, so a reader never sees a half-written file.
inline void write_text_file_atomic(const std::string& path, const std::string& text) {
  core::write_file_atomically(path, text);
}

inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

inline std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

// Splits text into lines (LF, CRLF or CR), without the terminators.
inline std::vector<std::string_view> split_lines(std::string_view text) {
  std::vector<std::string_view> lines;
  std::size_t start = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n' || text[i] == '\r') {
      lines.push_back(text.substr(start, i - start));
      if (text[i] == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      start = i + 1;
    }
  }
  if (start < text.size()) lines.push_back(text.substr(start));
  return lines;
}

// Whitespace-separated tokens; `extra` characters also separate (ASF: "(),").
inline void split_tokens(std::string_view line, std::vector<std::string_view>& out,
                         const char* extra = "") {
  out.clear();
  std::size_t i = 0;
  auto sep = [extra](char c) {
    if (is_space(c)) return true;
    for (const char* e = extra; *e; ++e)
      if (*e == c) return true;
    return false;
  };
  while (i < line.size()) {
    while (i < line.size() && sep(line[i])) ++i;
    const std::size_t b = i;
    while (i < line.size() && !sep(line[i])) ++i;
    if (i > b) out.push_back(line.substr(b, i - b));
  }
}

// Parses a whole token as a double (accepts a leading '+', "inf", "-inf").
inline bool parse_double(std::string_view s, double& out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const char* b = s.data();
  const char* e = s.data() + s.size();
  auto r = std::from_chars(b, e, out);
  return r.ec == std::errc() && r.ptr == e;
}

inline std::string format_double(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

inline bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

inline std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}

inline core::Location at_line(const std::string& path, std::int64_t line, std::string field = {}) {
  core::Location where;
  where.path = path;
  where.line = line;
  where.field = std::move(field);
  return where;
}

}  // namespace midimotion::io::detail
