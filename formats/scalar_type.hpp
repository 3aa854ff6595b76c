#pragma once
// Binary scalar types shared by the PLY and PCD readers, and loading one value from raw bytes.
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace texgrid::formats {

enum class ScalarType : std::uint8_t { kInt8, kUInt8, kInt16, kUInt16, kInt32, kUInt32, kInt64, kUInt64, kFloat32, kFloat64 };

constexpr std::size_t scalar_size(ScalarType t) {
  switch (t) {
    case ScalarType::kInt8: case ScalarType::kUInt8: return 1;
    case ScalarType::kInt16: case ScalarType::kUInt16: return 2;
    case ScalarType::kInt32: case ScalarType::kUInt32: case ScalarType::kFloat32: return 4;
    case ScalarType::kInt64: case ScalarType::kUInt64: case ScalarType::kFloat64: return 8;
  }
  return 0;
}

constexpr bool is_floating(ScalarType t) { return t == ScalarType::kFloat32 || t == ScalarType::kFloat64; }

namespace detail {
template <class T>
inline T load_raw(const unsigned char* p, bool swap) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if (swap)
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}
}  // namespace detail

/// The value at `p` as a double; `swap` when the file's byte order differs from the host's.
inline double load_scalar(const unsigned char* p, ScalarType t, bool swap) {
  using detail::load_raw;
  switch (t) {
    case ScalarType::kInt8: return static_cast<std::int8_t>(*p);
    case ScalarType::kUInt8: return *p;
    case ScalarType::kInt16: return load_raw<std::int16_t>(p, swap);
    case ScalarType::kUInt16: return load_raw<std::uint16_t>(p, swap);
    case ScalarType::kInt32: return load_raw<std::int32_t>(p, swap);
    case ScalarType::kUInt32: return load_raw<std::uint32_t>(p, swap);
    case ScalarType::kInt64: return static_cast<double>(load_raw<std::int64_t>(p, swap));
    case ScalarType::kUInt64: return static_cast<double>(load_raw<std::uint64_t>(p, swap));
    case ScalarType::kFloat32: return load_raw<float>(p, swap);
    case ScalarType::kFloat64: return load_raw<double>(p, swap);
  }
  return 0.0;
}

/// True when the file's byte order differs from the host's.
constexpr bool needs_swap(bool file_big_endian) {
  return file_big_endian != (std::endian::native == std::endian::big);
}

}  // namespace texgrid::formats
