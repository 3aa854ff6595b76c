#pragma once
// The fast line reader and tokenizer shared by the ascii readers (PLY ascii, PCD ascii, XYZ/PTS):
// reads the stream in fixed-size chunks, so a 2 GB file never becomes 2 GB of strings.
#include <cstddef>
#include <cstdint>
#include <istream>
#include <string>
#include <string_view>
#include <vector>

namespace texgrid::formats {

class LineReader {
 public:
  /// `lines_before`: lines already consumed from `in` (headers), so numbers match the file.
  explicit LineReader(std::istream& in, std::size_t lines_before = 0, std::size_t chunk_bytes = 1 << 20);

  /// The next line without its terminator ("\n" or "\r\n"); false at the end of input.
  /// The view stays valid until the next call.
  bool next(std::string_view& line);
  /// 1-based number of the line `next` returned last.
  std::size_t line_number() const { return line_number_; }
  /// Bytes of the stream handed out as lines so far (for progress).
  std::uint64_t bytes_consumed() const { return bytes_read_ - (end_ - begin_); }

 private:
  bool fill();

  std::istream& in_;
  std::vector<char> buf_;
  std::size_t begin_ = 0, end_ = 0;
  std::uint64_t bytes_read_ = 0;
  std::size_t line_number_;
  bool eof_ = false;
};

/// Splits `line` on spaces, tabs and commas. Stores at most `max_tokens` views in `tokens` and
/// returns the total number of tokens on the line (which may exceed `max_tokens`).
std::size_t split_tokens(std::string_view line, std::string_view* tokens, std::size_t max_tokens);

/// Parses a whole token as a number ("1.5", "+2", "-3e-4", "nan", "inf"); false if it is not one.
bool parse_double(std::string_view token, double& value);

/// Reads one header line (up to '\n', "\r\n" stripped) of at most `max_bytes` bytes, for headers
/// read straight from the stream before a binary body. Adds the bytes consumed to `bytes`.
enum class HeaderLine { kOk, kEnd, kTooLong };
HeaderLine read_header_line(std::istream& in, std::string& line, std::uint64_t& bytes, std::size_t max_bytes = 1 << 16);

/// True for lines that hold nothing but whitespace.
bool is_blank(std::string_view line);

}  // namespace texgrid::formats
