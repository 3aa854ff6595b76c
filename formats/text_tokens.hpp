#pragma once
// Internal helpers for the line-oriented text formats (TUM, KITTI, CARMEN, CSV): splitting a line
// into tokens without copies and parsing numbers strictly (the whole token must be a number).
#include <charconv>
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

namespace texgrid::formats::text {

/// Splits on spaces and tabs (and a trailing '\r'); the views point into `line`.
inline void split_tokens(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  std::size_t i = 0;
  const std::size_t n = line.size();
  while (i < n) {
    while (i < n && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r' || line[i] == '\n')) ++i;
    const std::size_t start = i;
    while (i < n && line[i] != ' ' && line[i] != '\t' && line[i] != '\r' && line[i] != '\n') ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
}

/// True when the line is empty, blank or a `#` comment.
inline bool is_blank_or_comment(std::string_view line) {
  const auto first = line.find_first_not_of(" \t\r\n");
  return first == std::string_view::npos || line[first] == '#';
}

/// Parses the whole token as a finite double; false on anything else ("1.5x", "nan", "", "1e999").
inline bool parse_double(std::string_view token, double& out) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, out);
  return ec == std::errc() && ptr == end && std::isfinite(out);
}

/// Parses the whole token as a base-10 integer.
inline bool parse_int(std::string_view token, long long& out) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, out);
  return ec == std::errc() && ptr == end;
}

/// A token shortened for an error message.
inline std::string quote(std::string_view token) {
  constexpr std::size_t kMax = 32;
  std::string out(1, '\'');
  out.append(token.substr(0, kMax));
  return out.append(token.size() > kMax ? "...'" : "'");
}

}  // namespace texgrid::formats::text
