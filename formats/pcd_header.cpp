#include "formats/pcd_header.hpp"

#include <fmt/format.h>

#include <charconv>
#include <sstream>

#include "formats/text_scanner.hpp"

namespace texgrid::formats {

std::optional<ScalarType> pcd_scalar_type(char type, std::size_t size) {
  switch (type) {
    case 'I': return size == 1 ? ScalarType::kInt8 : size == 2 ? ScalarType::kInt16 : size == 4 ? ScalarType::kInt32
                   : size == 8 ? std::optional(ScalarType::kInt64) : std::nullopt;
    case 'U': return size == 1 ? ScalarType::kUInt8 : size == 2 ? ScalarType::kUInt16 : size == 4 ? ScalarType::kUInt32
                   : size == 8 ? std::optional(ScalarType::kUInt64) : std::nullopt;
    case 'F': return size == 4 ? ScalarType::kFloat32 : size == 8 ? std::optional(ScalarType::kFloat64) : std::nullopt;
    default: return std::nullopt;
  }
}

std::string_view pcd_encoding_name(PcdEncoding e) {
  switch (e) {
    case PcdEncoding::kAscii: return "ascii";
    case PcdEncoding::kBinary: return "binary";
    case PcdEncoding::kBinaryCompressed: return "binary_compressed";
  }
  return "?";
}

namespace {

struct HeaderParser {
  const std::string& source;
  PcdHeader header;
  std::vector<std::string> names, sizes, types, counts;
  bool have_width = false, have_points = false;

  Error fail(const std::string& what) const { return BadInput(fmt::format("{}: line {}: {}", source, header.lines, what)); }

  std::optional<Error> number(const std::vector<std::string>& w, std::uint64_t& value) const {
    if (w.size() != 2) return fail(fmt::format("{} needs one value", w[0]));
    const auto [ptr, ec] = std::from_chars(w[1].data(), w[1].data() + w[1].size(), value);
    if (ec != std::errc() || ptr != w[1].data() + w[1].size())
      return fail(fmt::format("{}: '{}' is not a non-negative integer", w[0], w[1]));
    return std::nullopt;
  }

  std::optional<Error> data(const std::vector<std::string>& w) {
    if (w.size() != 2) return fail("DATA needs one value");
    if (w[1] == "ascii") header.encoding = PcdEncoding::kAscii;
    else if (w[1] == "binary") header.encoding = PcdEncoding::kBinary;
    else if (w[1] == "binary_compressed") header.encoding = PcdEncoding::kBinaryCompressed;
    else return fail(fmt::format("unknown DATA format '{}'", w[1]));
    return std::nullopt;
  }

  std::optional<Error> line(const std::vector<std::string>& w) {
    const auto& key = w[0];
    const std::vector<std::string> rest(w.begin() + 1, w.end());
    if (key == "VERSION" || key == "VIEWPOINT") return std::nullopt;
    if (key == "FIELDS" || key == "COLUMNS") names = rest;
    else if (key == "SIZE") sizes = rest;
    else if (key == "TYPE") types = rest;
    else if (key == "COUNT") counts = rest;
    else if (key == "HEIGHT") return number(w, header.height);
    else if (key == "DATA") return data(w);
    else if (key == "WIDTH") {
      have_width = true;
      return number(w, header.width);
    } else if (key == "POINTS") {
      have_points = true;
      return number(w, header.points);
    } else {
      return fail(fmt::format("unknown header keyword '{}'", key));
    }
    return std::nullopt;
  }

  /// Builds the field list once DATA is seen: lengths agree, types are known, offsets assigned.
  std::optional<Error> finish() {
    if (names.empty()) return fail("header has no FIELDS line");
    const auto check = [&](const std::vector<std::string>& v, const char* what) -> std::optional<Error> {
      if (!v.empty() && v.size() != names.size())
        return fail(fmt::format("{} has {} entries but FIELDS has {}", what, v.size(), names.size()));
      return std::nullopt;
    };
    for (auto [v, what] : {std::pair{&sizes, "SIZE"}, {&types, "TYPE"}, {&counts, "COUNT"}})
      if (auto err = check(*v, what)) return err;
    for (std::size_t i = 0; i < names.size(); ++i) {
      PcdField f;
      f.name = names[i];
      const std::string size = sizes.empty() ? "4" : sizes[i], type = types.empty() ? "F" : types[i];
      std::size_t size_n = 0;
      std::from_chars(size.data(), size.data() + size.size(), size_n);
      const auto t = type.size() == 1 ? pcd_scalar_type(type[0], size_n) : std::nullopt;
      if (!t) return fail(fmt::format("field '{}': unknown TYPE '{}' with SIZE '{}'", f.name, type, size));
      f.type = *t;
      if (!counts.empty()) {
        const auto [ptr, ec] = std::from_chars(counts[i].data(), counts[i].data() + counts[i].size(), f.count);
        if (ec != std::errc() || ptr != counts[i].data() + counts[i].size() || f.count == 0 || f.count > 1u << 20)
          return fail(fmt::format("field '{}': bad COUNT '{}'", f.name, counts[i]));
      }
      f.offset = header.record_bytes;
      f.first_value = header.values_per_point;
      header.record_bytes += f.bytes();
      header.values_per_point += f.count;
      header.fields.push_back(std::move(f));
    }
    return shape();
  }

  std::optional<Error> shape() {
    if (!have_width && !have_points) return fail("header has neither WIDTH nor POINTS");
    if (!have_width) header.width = header.points, header.height = 1;
    if (!have_points) header.points = header.width * header.height;
    std::uint64_t product = 0;
    if (__builtin_mul_overflow(header.width, header.height, &product) || product != header.points)
      return fail(fmt::format("POINTS {} does not match WIDTH {} x HEIGHT {}", header.points, header.width, header.height));
    return std::nullopt;
  }
};

}  // namespace

Result<PcdHeader> read_pcd_header(std::istream& in, const std::string& source) {
  HeaderParser p{source, {}, {}, {}, {}, {}};
  std::string text;
  for (;;) {
    const HeaderLine got = read_header_line(in, text, p.header.bytes);
    if (got == HeaderLine::kEnd) {
      if (p.header.lines == 0) return BadInput(fmt::format("{}: empty file", source));
      return BadInput(fmt::format("{}: header ends after line {} without a DATA line", source, p.header.lines));
    }
    ++p.header.lines;
    if (got == HeaderLine::kTooLong) return p.fail("header line too long (not a PCD file?)");
    std::istringstream words(text);
    std::vector<std::string> w;
    for (std::string s; words >> s;) w.push_back(s);
    if (w.empty() || w[0][0] == '#') continue;
    if (auto err = p.line(w)) return *err;
    if (w[0] == "DATA") break;
  }
  if (auto err = p.finish()) return *err;
  return p.header;
}

}  // namespace texgrid::formats
