#include "formats/record_writer.hpp"

#include <algorithm>
#include <charconv>
#include <vector>

#include <fmt/format.h>

namespace texgrid::formats {
namespace {
constexpr std::size_t kBlock = 1 << 16;

Status stream_failed() { return BadInput("write failed (disk full or stream error)"); }

void separate(std::string& s) {
  if (!s.empty() && s.back() != '\n') s.push_back(' ');
}
}  // namespace

Status write_records(std::ostream& out, std::size_t n, std::size_t record_bytes,
                     const std::function<void(std::size_t, unsigned char*)>& fill, const ProgressFn& progress) {
  std::vector<unsigned char> block(std::min(n, kBlock) * record_bytes);
  for (std::size_t done = 0; done < n;) {
    const std::size_t m = std::min(n - done, kBlock);
    for (std::size_t i = 0; i < m; ++i) fill(done + i, block.data() + i * record_bytes);
    if (!out.write(reinterpret_cast<const char*>(block.data()), static_cast<std::streamsize>(m * record_bytes)))
      return stream_failed();
    done += m;
    if (progress) progress(double(done) / double(n));
  }
  return {};
}

Status write_text_lines(std::ostream& out, std::size_t n, const std::function<void(std::size_t, std::string&)>& append,
                        const ProgressFn& progress) {
  std::string text;
  for (std::size_t done = 0; done < n;) {
    const std::size_t m = std::min(n - done, kBlock);
    text.clear();
    for (std::size_t i = 0; i < m; ++i) {
      append(done + i, text);
      text.push_back('\n');
    }
    if (!out.write(text.data(), static_cast<std::streamsize>(text.size()))) return stream_failed();
    done += m;
    if (progress) progress(double(done) / double(n));
  }
  return {};
}

Status write_preamble(std::ostream& out, const ColorCloud& cloud, const std::string& header, std::string_view writer) {
  if (!cloud.valid()) return BadInput(fmt::format("{}: cloud attributes do not match its point count", writer));
  if (!out.write(header.data(), static_cast<std::streamsize>(header.size())))
    return BadInput(fmt::format("{}: write failed (disk full or stream error)", writer));
  return {};
}

Status write_ascii_points(std::ostream& out, const ColorCloud& c, void (*append_color)(std::string&, const Rgb&),
                          const ProgressFn& progress) {
  return write_text_lines(
      out, c.size(),
      [&](std::size_t i, std::string& s) {
        append_floats(s, c.points[i]);
        if (c.has_normals()) append_floats(s, c.normals[i]);
        if (c.has_colors()) append_color(s, c.colors[i]);
        if (c.has_intensity()) append_float(s, c.intensity[i]);
      },
      progress);
}

void append_float(std::string& s, float v) {
  separate(s);
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

void append_floats(std::string& s, const Eigen::Vector3f& v) {
  for (int k = 0; k < 3; ++k) append_float(s, v[k]);
}

void append_uint(std::string& s, unsigned long long v) {
  separate(s);
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

}  // namespace texgrid::formats
