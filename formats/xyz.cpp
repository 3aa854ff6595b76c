#include "formats/xyz.hpp"

#include <fmt/format.h>

#include <array>
#include <charconv>
#include <limits>
#include <memory>

#include "formats/atomic_file.hpp"
#include "formats/input_file.hpp"
#include "formats/point_decoder.hpp"
#include "formats/record_writer.hpp"
#include "formats/text_scanner.hpp"

namespace texgrid::formats {
namespace {

constexpr std::size_t kMaxColumns = 7;

bool is_comment(std::string_view line) {
  const auto first = line.find_first_not_of(" \t");
  if (first == std::string_view::npos) return true;  // blank
  return line[first] == '#' || line.substr(first, 2) == "//";
}

/// Column names and roles for 3, 4, 6 or 7 columns; false for any other count.
bool column_layout(std::size_t columns, PointLayout& layout, std::vector<std::string>& names) {
  static constexpr std::array<PointRole, 3> kRgb{PointRole::kRed, PointRole::kGreen, PointRole::kBlue};
  if (columns != 3 && columns != 4 && columns != 6 && columns != 7) return false;
  names = {"x", "y", "z"};
  for (std::size_t i = 0; i < 3; ++i) layout.set(static_cast<PointRole>(i), i, ScalarType::kFloat64);
  std::size_t next = 3;
  if (columns == 4 || columns == 7) {
    layout.set(PointRole::kIntensity, next++, ScalarType::kFloat64);
    names.push_back("intensity");
  }
  if (columns >= 6)
    for (std::size_t k = 0; k < 3; ++k) {
      layout.set(kRgb[k], next++, ScalarType::kUInt8);  // 0..255, clamped
      names.push_back(k == 0 ? "r" : k == 1 ? "g" : "b");
    }
  return true;
}

struct XyzParser {
  XyzParser(const std::string& src, std::optional<std::uint64_t> body) : source(src), body_bytes(body) {}

  const std::string& source;
  CloudRead out;
  PointLayout layout;
  std::unique_ptr<CloudAppender> add;
  std::size_t columns = 0, first_data_line = 0;
  std::optional<std::uint64_t> declared;
  std::optional<std::uint64_t> body_bytes;

  Error fail(std::size_t line, const std::string& what) const {
    return BadInput(fmt::format("{}: line {}: {}", source, line, what));
  }

  /// The first data line fixes the layout; a lone integer before it is the PTS point count.
  std::optional<Error> start(std::size_t line_no, const std::string_view* tokens, std::size_t n, bool& was_count) {
    std::uint64_t count = 0;
    const auto [ptr, ec] = std::from_chars(tokens[0].data(), tokens[0].data() + tokens[0].size(), count);
    if (n == 1 && !declared && ec == std::errc() && ptr == tokens[0].data() + tokens[0].size()) {
      declared = count;
      was_count = true;
      return std::nullopt;
    }
    if (!column_layout(n, layout, out.info.fields))
      return fail(line_no, fmt::format("{} columns; expected 3 (x y z), 4 (x y z intensity), 6 (x y z r g b) or 7 "
                                       "(x y z intensity r g b)", n));
    columns = n;
    first_data_line = line_no;
    const std::uint64_t limit = declared.value_or(std::numeric_limits<std::uint64_t>::max());
    add = std::make_unique<CloudAppender>(layout, out, reserve_count(limit, body_bytes, 4 * n));
    return std::nullopt;
  }

  std::optional<Error> point(std::size_t line_no, const std::string_view* tokens, std::size_t n) {
    if (n != columns)
      return fail(line_no, fmt::format("{} columns, but the first data line (line {}) has {}", n, first_data_line, columns));
    double values[kMaxColumns];
    for (std::size_t k = 0; k < n; ++k)
      if (!parse_double(tokens[k], values[k]))
        return fail(line_no, fmt::format("column {} ({}): '{}' is not a number", k + 1, out.info.fields[k], tokens[k]));
    add->add_values(values);
    return std::nullopt;
  }
};

}  // namespace

Result<CloudRead> read_xyz(std::istream& in, const std::string& source, const ProgressFn& progress) {
  XyzParser p(source, bytes_left(in));
  LineReader lines(in);
  std::string_view line;
  std::array<std::string_view, kMaxColumns> tokens;
  std::uint64_t records = 0;
  while (lines.next(line)) {
    if (is_comment(line)) continue;
    const std::size_t n = split_tokens(line, tokens.data(), tokens.size());  // may exceed kMaxColumns
    bool was_count = false;
    if (p.columns == 0)
      if (auto err = p.start(lines.line_number(), tokens.data(), n, was_count)) return *err;
    if (was_count) continue;
    if (auto err = p.point(lines.line_number(), tokens.data(), n)) return *err;
    if (++records % (1 << 16) == 0 && progress && p.body_bytes && *p.body_bytes > 0)
      progress(double(lines.bytes_consumed()) / double(*p.body_bytes));
  }
  if (p.declared && *p.declared != records)
    return BadInput(fmt::format("{}: the count line announces {} points but the file holds {}", source, *p.declared, records));
  if (p.columns == 0 && !p.declared) return BadInput(fmt::format("{}: empty file (no data lines)", source));
  if (p.columns == 0) p.out.info.fields = {"x", "y", "z"};
  p.out.info.format = p.declared ? "pts" : "xyz";
  p.out.info.declared_points = p.declared.value_or(0);
  p.out.info.width = p.out.cloud.size();
  p.out.info.height = 1;
  if (progress) progress(1.0);
  return std::move(p.out);
}

Result<CloudRead> read_xyz(const std::filesystem::path& path, const ProgressFn& progress) {
  auto in = open_input_file(path);
  if (!in) return in.error();
  return read_xyz(*in, path.string(), progress);
}

Status write_xyz(std::ostream& out, const ColorCloud& c, const XyzWriteOptions& options, const ProgressFn& progress) {
  if (!c.valid()) return BadInput("write_xyz: cloud attributes do not match its point count");
  const bool intensity = options.intensity && c.has_intensity();
  return write_text_lines(
      out, c.size(),
      [&](std::size_t i, std::string& s) {
        append_floats(s, c.points[i]);
        if (intensity) append_float(s, c.intensity[i]);
        if (c.has_colors())
          for (std::uint8_t ch : {c.colors[i].r, c.colors[i].g, c.colors[i].b}) append_uint(s, ch);
      },
      progress);
}

Status write_xyz(const std::filesystem::path& path, const ColorCloud& cloud, const XyzWriteOptions& options,
                 const ProgressFn& progress) {
  return write_file_atomic(path, [&](std::ostream& out) { return write_xyz(out, cloud, options, progress); });
}

}  // namespace texgrid::formats
