#pragma once
// Turning file records into ColorCloud points, shared by the PLY, PCD and XYZ readers: which field
// plays which role (x, red, normal_x, ...), where it sits in a record, and how its value becomes a
// float coordinate or an 8-bit color. Non-finite points are dropped and counted here.
#include <array>
#include <cstddef>
#include <cstdint>
#include <istream>
#include <optional>
#include <string_view>

#include "formats/cloud_io.hpp"
#include "formats/scalar_type.hpp"

namespace texgrid::formats {

enum class PointRole : std::uint8_t {
  kX, kY, kZ, kRed, kGreen, kBlue, kNormalX, kNormalY, kNormalZ, kIntensity,
  kPackedRgb,  ///< PCD `rgb`/`rgba`: 4 bytes b, g, r, a (little endian), stored as float or uint32
  kCount
};

/// The role a PLY property or PCD field name plays, or nullopt for fields the cloud does not keep.
std::optional<PointRole> point_role(std::string_view name);

struct FieldSlot {
  bool present = false;
  std::size_t offset = 0;  ///< byte offset in a binary record, or value index in an ascii line
  ScalarType type = ScalarType::kFloat32;
};

/// Where each role lives in a record. The first field claiming a role wins.
struct PointLayout {
  std::array<FieldSlot, static_cast<std::size_t>(PointRole::kCount)> slots{};
  bool swap_bytes = false;  ///< binary file byte order differs from the host's

  void set(PointRole role, std::size_t offset, ScalarType type);
  const FieldSlot& slot(PointRole role) const { return slots[static_cast<std::size_t>(role)]; }
  bool has(PointRole role) const { return slot(role).present; }
  bool has_xyz() const { return has(PointRole::kX) && has(PointRole::kY) && has(PointRole::kZ); }
  bool has_channels() const { return has(PointRole::kRed) && has(PointRole::kGreen) && has(PointRole::kBlue); }
  bool has_colors() const { return has_channels() || has(PointRole::kPackedRgb); }
  bool has_normals() const { return has(PointRole::kNormalX) && has(PointRole::kNormalY) && has(PointRole::kNormalZ); }
};

/// Appends decoded points to `out.cloud`, counting non-finite ones in `out.info.dropped_nonfinite`.
class CloudAppender {
 public:
  CloudAppender(const PointLayout& layout, CloudRead& out, std::size_t reserve_points);
  /// One binary record; slot offsets are byte offsets into it.
  void add_record(const unsigned char* record);
  /// One ascii record already parsed to doubles; slot offsets index `values`.
  void add_values(const double* values);

 private:
  template <class Get>
  void add_point(const Get& get, std::uint32_t packed_rgb);

  const PointLayout& layout_;
  CloudRead& out_;
  bool colors_, normals_, intensity_;
};

struct FixedReadResult {
  bool complete = false;
  std::uint64_t bytes_read = 0;  ///< body bytes consumed (where the data ended when incomplete)
};

/// Reads `count` records of `record_bytes` each in blocks of 64k records and appends them.
FixedReadResult read_fixed_records(std::istream& in, std::uint64_t count, std::size_t record_bytes, CloudAppender& add,
                                   const ProgressFn& progress);

/// Bytes between the stream's position and its end, when the stream can seek.
std::optional<std::uint64_t> bytes_left(std::istream& in);

/// How many points to reserve: never more than the body can hold (no blind allocation when a
/// header announces 10^12 points), and at most a fixed cap when the body size is unknown.
std::size_t reserve_count(std::uint64_t declared, std::optional<std::uint64_t> body_bytes,
                          std::size_t min_bytes_per_point);

}  // namespace texgrid::formats
