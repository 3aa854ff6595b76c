#include "formats/text_scanner.hpp"

#include <charconv>
#include <cmath>
#include <cstring>

namespace texgrid::formats {
namespace {
constexpr bool is_separator(char c) { return c == ' ' || c == '\t' || c == ',' || c == '\r' || c == '\f' || c == '\v'; }
}  // namespace

LineReader::LineReader(std::istream& in, std::size_t lines_before, std::size_t chunk_bytes)
    : in_(in), buf_(chunk_bytes > 0 ? chunk_bytes : 1), line_number_(lines_before) {}

bool LineReader::fill() {
  if (eof_) return false;
  if (begin_ > 0) {  // keep the partial line at the front
    std::memmove(buf_.data(), buf_.data() + begin_, end_ - begin_);
    end_ -= begin_;
    begin_ = 0;
  }
  if (end_ == buf_.size()) buf_.resize(buf_.size() * 2);  // a line longer than the buffer
  in_.read(buf_.data() + end_, static_cast<std::streamsize>(buf_.size() - end_));
  const auto got = static_cast<std::size_t>(in_.gcount());
  end_ += got;
  bytes_read_ += got;
  if (got == 0) eof_ = true;
  return got > 0;
}

bool LineReader::next(std::string_view& line) {
  std::size_t scanned = begin_;
  for (;;) {
    const void* nl = std::memchr(buf_.data() + scanned, '\n', end_ - scanned);
    if (nl != nullptr) {
      const auto pos = static_cast<std::size_t>(static_cast<const char*>(nl) - buf_.data());
      line = std::string_view(buf_.data() + begin_, pos - begin_);
      begin_ = pos + 1;
      break;
    }
    const std::size_t offset = end_ - begin_;  // bytes already scanned, relative to begin_
    if (!fill()) {
      if (begin_ == end_) return false;
      line = std::string_view(buf_.data() + begin_, end_ - begin_);  // last line without '\n'
      begin_ = end_;
      break;
    }
    scanned = begin_ + offset;
  }
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  ++line_number_;
  return true;
}

std::size_t split_tokens(std::string_view line, std::string_view* tokens, std::size_t max_tokens) {
  std::size_t count = 0, i = 0;
  const std::size_t n = line.size();
  while (i < n) {
    while (i < n && is_separator(line[i])) ++i;
    if (i == n) break;
    const std::size_t start = i;
    while (i < n && !is_separator(line[i])) ++i;
    if (count < max_tokens) tokens[count] = line.substr(start, i - start);
    ++count;
  }
  return count;
}

bool parse_double(std::string_view token, double& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  if (ptr != end) return false;
  if (ec == std::errc::result_out_of_range) {  // from_chars leaves `value` alone: saturate ourselves
    const auto e = token.find_first_of("eE");
    const bool negative = token.front() == '-';
    const bool underflow = e != std::string_view::npos && e + 1 < token.size() && token[e + 1] == '-';
    value = underflow ? (negative ? -0.0 : 0.0) : (negative ? -HUGE_VAL : HUGE_VAL);
    return true;
  }
  return ec == std::errc();
}

HeaderLine read_header_line(std::istream& in, std::string& line, std::uint64_t& bytes, std::size_t max_bytes) {
  line.clear();
  std::istream::sentry ok(in, true);
  if (!ok) return HeaderLine::kEnd;
  std::streambuf* sb = in.rdbuf();
  for (;;) {
    const int c = sb->sbumpc();
    if (c == std::char_traits<char>::eof()) {
      in.setstate(std::ios::eofbit);
      if (line.empty()) return HeaderLine::kEnd;
      break;
    }
    ++bytes;
    if (c == '\n') break;
    if (line.size() >= max_bytes) return HeaderLine::kTooLong;
    line.push_back(static_cast<char>(c));
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return HeaderLine::kOk;
}

bool is_blank(std::string_view line) {
  for (char c : line)
    if (!is_separator(c)) return false;
  return true;
}

}  // namespace texgrid::formats
