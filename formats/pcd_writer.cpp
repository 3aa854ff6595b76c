// write_pcd: x y z [normal_x normal_y normal_z] [rgba] [intensity], PCD v0.7 binary or ascii.
#include <fmt/format.h>

#include "formats/atomic_file.hpp"
#include "formats/pcd.hpp"
#include "formats/pcd_header.hpp"
#include "formats/record_writer.hpp"

namespace texgrid::formats {
namespace {

std::uint32_t pack_rgba(const Rgb& c) {
  return 0xFF000000u | std::uint32_t(c.r) << 16 | std::uint32_t(c.g) << 8 | std::uint32_t(c.b);
}

/// The `rgba` column: one packed 32-bit number, as PCL writes it.
void append_rgba(std::string& s, const Rgb& c) { append_uint(s, pack_rgba(c)); }

std::string pcd_header_text(const ColorCloud& c, PcdEncoding encoding) {
  std::string fields = "x y z", sizes = "4 4 4", types = "F F F", counts = "1 1 1";
  const auto add = [&](const char* name, char type) {
    fields += fmt::format(" {}", name);
    sizes += " 4";
    types += fmt::format(" {}", type);
    counts += " 1";
  };
  if (c.has_normals())
    for (const char* n : {"normal_x", "normal_y", "normal_z"}) add(n, 'F');
  if (c.has_colors()) add("rgba", 'U');
  if (c.has_intensity()) add("intensity", 'F');
  return fmt::format(
      "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS {}\nSIZE {}\nTYPE {}\nCOUNT {}\n"
      "WIDTH {}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {}\nDATA {}\n",
      fields, sizes, types, counts, c.size(), c.size(), pcd_encoding_name(encoding));
}

Status write_binary_body(std::ostream& out, const ColorCloud& c, const ProgressFn& progress) {
  const std::size_t rec = 12 + (c.has_normals() ? 12 : 0) + (c.has_colors() ? 4 : 0) + (c.has_intensity() ? 4 : 0);
  return write_records(
      out, c.size(), rec,
      [&](std::size_t i, unsigned char* d) {
        for (int k = 0; k < 3; ++k) d = put_scalar(d, c.points[i][k]);
        if (c.has_normals())
          for (int k = 0; k < 3; ++k) d = put_scalar(d, c.normals[i][k]);
        if (c.has_colors()) d = put_scalar(d, pack_rgba(c.colors[i]));
        if (c.has_intensity()) put_scalar(d, c.intensity[i]);
      },
      progress);
}

}  // namespace

Status write_pcd(std::ostream& out, const ColorCloud& cloud, const PcdWriteOptions& options, const ProgressFn& progress) {
  if (options.encoding == PcdEncoding::kBinaryCompressed)
    return BadInput("write_pcd: binary_compressed output is not supported; use binary or ascii");
  if (auto st = write_preamble(out, cloud, pcd_header_text(cloud, options.encoding), "write_pcd"); !st) return st;
  if (options.encoding == PcdEncoding::kAscii)
    return write_ascii_points(out, cloud, append_rgba, progress);
  return write_binary_body(out, cloud, progress);
}

Status write_pcd(const std::filesystem::path& path, const ColorCloud& cloud, const PcdWriteOptions& options,
                 const ProgressFn& progress) {
  return write_file_atomic(path, [&](std::ostream& out) { return write_pcd(out, cloud, options, progress); });
}

}  // namespace texgrid::formats
