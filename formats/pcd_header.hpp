#pragma once
// The PCD header (internal to formats/): fields with their byte layout, cloud shape, DATA kind.
#include <cstdint>
#include <istream>
#include <optional>
#include <string>
#include <vector>

#include "formats/pcd.hpp"
#include "formats/scalar_type.hpp"
#include "formats/status.hpp"

namespace texgrid::formats {

struct PcdField {
  std::string name;
  ScalarType type = ScalarType::kFloat32;
  std::size_t count = 1;      ///< elements per point (COUNT)
  std::size_t offset = 0;     ///< byte offset in a binary record
  std::size_t first_value = 0;  ///< index of its first value in an ascii line

  std::size_t bytes() const { return scalar_size(type) * count; }
};

struct PcdHeader {
  std::vector<PcdField> fields;
  std::uint64_t width = 0, height = 1, points = 0;
  PcdEncoding encoding = PcdEncoding::kAscii;
  std::size_t record_bytes = 0;  ///< sum of field bytes
  std::size_t values_per_point = 0;  ///< sum of COUNTs (ascii tokens per line)
  std::size_t lines = 0;         ///< header lines, DATA included
  std::uint64_t bytes = 0;       ///< header bytes: the body starts at this offset
};

/// Parses the header up to and including the DATA line. Errors name `source` and the line.
Result<PcdHeader> read_pcd_header(std::istream& in, const std::string& source);

/// PCD TYPE letter (I, U, F) and SIZE to a scalar type.
std::optional<ScalarType> pcd_scalar_type(char type, std::size_t size);
std::string_view pcd_encoding_name(PcdEncoding encoding);

}  // namespace texgrid::formats
