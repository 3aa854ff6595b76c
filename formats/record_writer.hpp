#pragma once
// Block-wise writing shared by the cloud writers (PLY, PCD, XYZ): binary records through a 64k
// record buffer, text lines through a string buffer, shortest round-trip number formatting.
#include <cstddef>
#include <cstring>
#include <functional>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>

#include <Eigen/Core>

#include "formats/cloud_io.hpp"
#include "formats/color_cloud.hpp"
#include "formats/status.hpp"

namespace texgrid::formats {

/// Writes `n` records of `record_bytes` each; `fill(i, dst)` encodes record i into dst.
Status write_records(std::ostream& out, std::size_t n, std::size_t record_bytes,
                     const std::function<void(std::size_t, unsigned char*)>& fill, const ProgressFn& progress);

/// Writes `n` lines; `append(i, line)` appends record i without the newline.
Status write_text_lines(std::ostream& out, std::size_t n, const std::function<void(std::size_t, std::string&)>& append,
                        const ProgressFn& progress);

/// What the PLY and PCD writers start with: kBadInput naming `writer` ("write_ply") when the
/// cloud's attributes do not match its point count or the stream fails, else `header` written.
Status write_preamble(std::ostream& out, const ColorCloud& cloud, const std::string& header, std::string_view writer);

/// The PLY and PCD text body: a line per point, `x y z [nx ny nz] [color] [intensity]`;
/// `append_color(line, rgb)` writes the color columns as the format spells them.
Status write_ascii_points(std::ostream& out, const ColorCloud& cloud, void (*append_color)(std::string&, const Rgb&),
                         const ProgressFn& progress);

/// Appends a space (unless `s` is at a line start) and the shortest text that reads back to
/// exactly `v` ("0.1", "1e-05", "nan"). Text writers build lines from these alone.
void append_float(std::string& s, float v);
void append_floats(std::string& s, const Eigen::Vector3f& v);
void append_uint(std::string& s, unsigned long long v);

/// Stores `v` at `dst` in the host's byte order, or reversed when `swap`; returns the next byte.
template <class T>
unsigned char* put_scalar(unsigned char* dst, T v, bool swap = false) {
  std::memcpy(dst, &v, sizeof(T));
  if (swap)
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(dst[i], dst[sizeof(T) - 1 - i]);
  return dst + sizeof(T);
}

}  // namespace texgrid::formats
