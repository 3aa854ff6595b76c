// read_pcd: the PCD body. Binary records stream through a block buffer; the binary_compressed
// block is LZF-decompressed, then its field-by-field (SoA) layout is regrouped into records.
#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <vector>

#include "formats/input_file.hpp"
#include "formats/lzf.hpp"
#include "formats/pcd.hpp"
#include "formats/pcd_header.hpp"
#include "formats/point_decoder.hpp"
#include "formats/text_scanner.hpp"

namespace texgrid::formats {
namespace {

PointLayout pcd_layout(const PcdHeader& h, bool binary) {
  PointLayout layout;
  for (const auto& f : h.fields)
    if (const auto role = point_role(f.name)) {
      if (*role == PointRole::kPackedRgb && scalar_size(f.type) != 4) continue;  // not a packed color
      layout.set(*role, binary ? f.offset : f.first_value, f.type);
    }
  return layout;
}

/// The name of the field holding byte `at` of a record.
const std::string& field_at(const PcdHeader& h, std::size_t at) {
  for (const auto& f : h.fields)
    if (at < f.offset + f.bytes()) return f.name;
  return h.fields.back().name;
}

std::optional<Error> read_binary(std::istream& in, const std::string& source, const PcdHeader& h, CloudAppender& add,
                                 const ProgressFn& progress) {
  const auto r = read_fixed_records(in, h.points, h.record_bytes, add, progress);
  if (r.complete) return std::nullopt;
  return BadInput(fmt::format("{}: truncated body: point {} of {} (field '{}') at byte offset {}", source,
                              r.bytes_read / h.record_bytes, h.points, field_at(h, r.bytes_read % h.record_bytes),
                              h.bytes + r.bytes_read));
}

/// Decompresses the one LZF block, after checking its sizes against the header and the file.
Result<std::vector<unsigned char>> read_lzf_block(std::istream& in, const std::string& source, const PcdHeader& h) {
  unsigned char sizes[8];
  if (!in.read(reinterpret_cast<char*>(sizes), 8))
    return BadInput(fmt::format("{}: truncated body: no compressed block sizes at byte offset {}", source, h.bytes));
  const auto compressed = static_cast<std::uint64_t>(load_scalar(sizes, ScalarType::kUInt32, needs_swap(false)));
  const auto raw = static_cast<std::uint64_t>(load_scalar(sizes + 4, ScalarType::kUInt32, needs_swap(false)));
  const std::uint64_t expected = h.points * h.record_bytes;
  if (raw != expected)
    return BadInput(fmt::format("{}: byte offset {}: compressed block holds {} bytes, header needs {} ({} points x {} bytes)",
                                source, h.bytes + 4, raw, expected, h.points, h.record_bytes));
  const auto left = bytes_left(in);
  if (left && compressed > *left)
    return BadInput(fmt::format("{}: truncated body: compressed block of {} bytes at byte offset {} but only {} bytes follow",
                                source, compressed, h.bytes + 8, *left));
  if (raw > lzf_max_expansion(compressed))
    return BadInput(fmt::format("{}: byte offset {}: {} compressed bytes cannot expand to {}", source, h.bytes, compressed, raw));
  std::vector<unsigned char> packed(compressed);
  if (!in.read(reinterpret_cast<char*>(packed.data()), static_cast<std::streamsize>(compressed)))
    return BadInput(fmt::format("{}: truncated body: compressed block ends after {} of {} bytes (byte offset {})", source,
                                in.gcount(), compressed, h.bytes + 8 + static_cast<std::uint64_t>(in.gcount())));
  std::vector<unsigned char> out(raw);
  if (const auto err = lzf_decompress(packed.data(), packed.size(), out.data(), out.size()); !err.empty())
    return BadInput(fmt::format("{}: bad LZF data in the block at byte offset {}: {}", source, h.bytes + 8, err));
  return out;
}

std::optional<Error> read_compressed(std::istream& in, const std::string& source, const PcdHeader& h, CloudAppender& add,
                                     const ProgressFn& progress) {
  auto soa = read_lzf_block(in, source, h);
  if (!soa) return soa.error();
  std::vector<unsigned char> record(h.record_bytes);
  for (std::uint64_t i = 0; i < h.points; ++i) {
    for (const auto& f : h.fields)  // field f of point i sits in f's block, which starts at points * offset
      std::memcpy(record.data() + f.offset, soa->data() + h.points * f.offset + i * f.bytes(), f.bytes());
    add.add_record(record.data());
    if (progress && (i + 1) % (1 << 16) == 0) progress(double(i + 1) / double(h.points));
  }
  if (progress) progress(1.0);
  return std::nullopt;
}

std::optional<Error> read_ascii(std::istream& in, const std::string& source, const PcdHeader& h, CloudAppender& add,
                                const ProgressFn& progress) {
  LineReader lines(in, h.lines);
  std::vector<std::string_view> tokens(h.values_per_point);
  std::vector<double> values(h.values_per_point);
  for (std::uint64_t i = 0; i < h.points;) {
    std::string_view line;
    if (!lines.next(line))
      return BadInput(fmt::format("{}: line {}: file ends after {} of {} points", source, lines.line_number() + 1, i, h.points));
    if (is_blank(line)) continue;
    const std::size_t n = split_tokens(line, tokens.data(), tokens.size());
    if (n != h.values_per_point)
      return BadInput(fmt::format("{}: line {}: {} values, FIELDS need {}", source, lines.line_number(), n, h.values_per_point));
    for (const auto& f : h.fields)
      for (std::size_t k = f.first_value; k < f.first_value + f.count; ++k)
        if (!parse_double(tokens[k], values[k]))
          return BadInput(fmt::format("{}: line {}: field '{}': '{}' is not a number", source, lines.line_number(), f.name,
                                      tokens[k]));
    add.add_values(values.data());
    ++i;
    if (progress && (i % (1 << 16) == 0 || i == h.points)) progress(double(i) / double(h.points));
  }
  return std::nullopt;
}

}  // namespace

Result<CloudRead> read_pcd(std::istream& in, const std::string& source, const ProgressFn& progress) {
  auto header = read_pcd_header(in, source);
  if (!header) return header.error();
  const PcdHeader& h = *header;
  CloudRead out;
  out.info.format = fmt::format("pcd {}", pcd_encoding_name(h.encoding));
  for (const auto& f : h.fields) out.info.fields.push_back(f.name);
  out.info.declared_points = h.points;
  out.info.width = h.width;
  out.info.height = h.height;
  const bool binary = h.encoding != PcdEncoding::kAscii;
  const PointLayout layout = pcd_layout(h, binary);
  if (!layout.has_xyz()) return BadInput(fmt::format("{}: FIELDS lack x, y or z", source));
  const auto left = bytes_left(in);
  if (h.encoding == PcdEncoding::kBinary && left && h.points > *left / h.record_bytes)
    return BadInput(fmt::format("{}: truncated body: header announces {} points ({} bytes each) but only {} bytes follow at byte offset {}",
                                source, h.points, h.record_bytes, *left, h.bytes));
  // binary_compressed: LZF expands at most ~132x; ascii: at least 2 characters per value
  const std::size_t min_bytes = h.encoding == PcdEncoding::kBinary ? h.record_bytes
                                : binary ? std::max<std::size_t>(h.record_bytes / 132, 1)
                                         : 2 * h.values_per_point;
  CloudAppender add(layout, out, reserve_count(h.points, left, min_bytes));
  std::optional<Error> err;
  switch (h.encoding) {
    case PcdEncoding::kAscii: err = read_ascii(in, source, h, add, progress); break;
    case PcdEncoding::kBinary: err = read_binary(in, source, h, add, progress); break;
    case PcdEncoding::kBinaryCompressed: err = read_compressed(in, source, h, add, progress); break;
  }
  if (err) return *err;
  return out;
}

Result<CloudRead> read_pcd(const std::filesystem::path& path, const ProgressFn& progress) {
  auto in = open_input_file(path);
  if (!in) return in.error();
  return read_pcd(*in, path.string(), progress);
}

}  // namespace texgrid::formats
