#include "formats/point_decoder.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>
#include <vector>

namespace texgrid::formats {
namespace {

std::string lower(std::string_view s) {
  std::string r(s);
  for (auto& c : r) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return r;
}

std::uint8_t channel_to_u8(double v, ScalarType type) {
  if (is_floating(type)) v *= 255.0;  // float colors are 0..1
  if (!(v > 0.0)) return 0;           // also NaN
  return static_cast<std::uint8_t>(std::min(v, 255.0) + 0.5);
}

Rgb unpack_rgb(std::uint32_t packed) {
  return {static_cast<std::uint8_t>((packed >> 16) & 0xFFu), static_cast<std::uint8_t>((packed >> 8) & 0xFFu),
          static_cast<std::uint8_t>(packed & 0xFFu)};
}

}  // namespace

std::optional<PointRole> point_role(std::string_view name) {
  const std::string n = lower(name);
  if (n == "x") return PointRole::kX;
  if (n == "y") return PointRole::kY;
  if (n == "z") return PointRole::kZ;
  if (n == "red" || n == "diffuse_red" || n == "r") return PointRole::kRed;
  if (n == "green" || n == "diffuse_green" || n == "g") return PointRole::kGreen;
  if (n == "blue" || n == "diffuse_blue" || n == "b") return PointRole::kBlue;
  if (n == "nx" || n == "normal_x") return PointRole::kNormalX;
  if (n == "ny" || n == "normal_y") return PointRole::kNormalY;
  if (n == "nz" || n == "normal_z") return PointRole::kNormalZ;
  if (n == "intensity" || n == "scalar_intensity") return PointRole::kIntensity;
  if (n == "rgb" || n == "rgba") return PointRole::kPackedRgb;
  return std::nullopt;
}

void PointLayout::set(PointRole role, std::size_t offset, ScalarType type) {
  auto& s = slots[static_cast<std::size_t>(role)];
  if (!s.present) s = {true, offset, type};
}

CloudAppender::CloudAppender(const PointLayout& layout, CloudRead& out, std::size_t reserve_points)
    : layout_(layout),
      out_(out),
      colors_(layout.has_colors()),
      normals_(layout.has_normals()),
      intensity_(layout.has(PointRole::kIntensity)) {
  auto& c = out_.cloud;
  c.points.reserve(c.points.size() + reserve_points);
  if (colors_) c.colors.reserve(c.colors.size() + reserve_points);
  if (normals_) c.normals.reserve(c.normals.size() + reserve_points);
  if (intensity_) c.intensity.reserve(c.intensity.size() + reserve_points);
}

template <class Get>
void CloudAppender::add_point(const Get& get, std::uint32_t packed_rgb) {
  const float x = static_cast<float>(get(PointRole::kX));
  const float y = static_cast<float>(get(PointRole::kY));
  const float z = static_cast<float>(get(PointRole::kZ));
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
    ++out_.info.dropped_nonfinite;
    return;
  }
  auto& c = out_.cloud;
  c.points.emplace_back(x, y, z);
  if (colors_) {
    if (layout_.has_channels()) {
      c.colors.push_back({channel_to_u8(get(PointRole::kRed), layout_.slot(PointRole::kRed).type),
                          channel_to_u8(get(PointRole::kGreen), layout_.slot(PointRole::kGreen).type),
                          channel_to_u8(get(PointRole::kBlue), layout_.slot(PointRole::kBlue).type)});
    } else {
      c.colors.push_back(unpack_rgb(packed_rgb));
    }
  }
  if (normals_)
    c.normals.emplace_back(static_cast<float>(get(PointRole::kNormalX)), static_cast<float>(get(PointRole::kNormalY)),
                           static_cast<float>(get(PointRole::kNormalZ)));
  if (intensity_) c.intensity.push_back(static_cast<float>(get(PointRole::kIntensity)));
}

void CloudAppender::add_record(const unsigned char* record) {
  const bool swap = layout_.swap_bytes;
  std::uint32_t packed = 0;
  if (colors_ && !layout_.has_channels()) {
    // b, g, r, a bytes in little-endian order, whatever the declared type (float or uint32)
    const unsigned char* p = record + layout_.slot(PointRole::kPackedRgb).offset;
    packed = std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
  }
  add_point(
      [&](PointRole r) {
        const FieldSlot& s = layout_.slot(r);
        return load_scalar(record + s.offset, s.type, swap);
      },
      packed);
}

void CloudAppender::add_values(const double* values) {
  std::uint32_t packed = 0;
  if (colors_ && !layout_.has_channels()) {
    const FieldSlot& s = layout_.slot(PointRole::kPackedRgb);
    const double v = values[s.offset];
    // PCL writes a float `rgb` in ascii as the uint32 of its bits; other writers print the float
    // itself, whose value (a denormal or ~1e-38) is far below 1.
    if (s.type == ScalarType::kFloat32 && std::abs(v) < 1.0 && v != 0.0) {
      const float f = static_cast<float>(v);
      std::memcpy(&packed, &f, sizeof packed);
    } else if (v >= 0.0 && v <= 4294967295.0) {
      packed = static_cast<std::uint32_t>(v);
    }
  }
  add_point([&](PointRole r) { return values[layout_.slot(r).offset]; }, packed);
}

FixedReadResult read_fixed_records(std::istream& in, std::uint64_t count, std::size_t record_bytes, CloudAppender& add,
                                   const ProgressFn& progress) {
  constexpr std::uint64_t kBlockRecords = 1 << 16;
  std::vector<unsigned char> block(std::min(count, kBlockRecords) * record_bytes);
  for (std::uint64_t done = 0; done < count;) {
    const auto n = static_cast<std::size_t>(std::min(count - done, kBlockRecords));
    in.read(reinterpret_cast<char*>(block.data()), static_cast<std::streamsize>(n * record_bytes));
    const auto got = static_cast<std::size_t>(in.gcount());
    if (got < n * record_bytes) return {false, done * record_bytes + got};
    for (std::size_t i = 0; i < n; ++i) add.add_record(block.data() + i * record_bytes);
    done += n;
    if (progress) progress(double(done) / double(count));
  }
  return {true, count * record_bytes};
}

std::optional<std::uint64_t> bytes_left(std::istream& in) {
  const auto here = in.tellg();
  if (here < 0) return std::nullopt;
  in.seekg(0, std::ios::end);
  const auto end = in.tellg();
  in.seekg(here);
  if (end < 0 || !in) {
    in.clear();
    in.seekg(here);
    return std::nullopt;
  }
  return static_cast<std::uint64_t>(end - here);
}

std::size_t reserve_count(std::uint64_t declared, std::optional<std::uint64_t> body_bytes,
                          std::size_t min_bytes_per_point) {
  constexpr std::uint64_t kUnknownSizeCap = 1u << 16;  // vectors grow geometrically past it
  const std::uint64_t fits = body_bytes ? *body_bytes / std::max<std::size_t>(min_bytes_per_point, 1) : kUnknownSizeCap;
  return static_cast<std::size_t>(std::min(declared, fits));
}

}  // namespace texgrid::formats
