#pragma once
// The two ROS wire formats, read and written by one class each: ROS 2 CDR (XCDR1, 4-byte
// encapsulation header, little or big endian, primitives aligned to their size relative to the end of
// the header, strings with a length that counts the terminating NUL) and ROS 1 serialization (little
// endian, packed, strings without NUL). Message decoders are written once against these.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "formats/status.hpp"

namespace texgrid::formats::rosbag {

enum class Wire { kCdr, kRos1 };

/// Sequential reader over one serialized message. Every read checks the bounds; the first failure
/// sets `error()` (a description with the byte offset) and later reads return zeros.
class WireReader {
 public:
  WireReader(std::span<const std::uint8_t> data, Wire wire);
  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  std::size_t offset() const { return pos_; }

  std::uint8_t u8();
  std::uint16_t u16();
  std::uint32_t u32();
  std::int32_t i32() { return static_cast<std::int32_t>(u32()); }
  std::uint64_t u64();
  float f32();
  double f64();
  std::string string();
  /// Length of a sequence whose elements take at least `min_element_bytes` each (checked against
  /// what is left, so a corrupted length fails here instead of allocating gigabytes).
  std::uint32_t sequence_length(std::size_t min_element_bytes);
  std::vector<float> f32_sequence();
  std::vector<double> f64_sequence();
  std::vector<std::uint8_t> u8_sequence();
  void f64_array(double* out, std::size_t n);
  /// The next `n` bytes, unaligned (empty and an error when fewer are left).
  std::span<const std::uint8_t> raw(std::size_t n);
  std::size_t remaining() const { return data_.size() - pos_; }
  /// Sets the error `what` at the current offset (for decoders that find a bad value).
  void fail(const std::string& what);

 private:
  bool take(std::size_t size, std::size_t alignment, const std::uint8_t*& out);
  std::span<const std::uint8_t> data_;
  std::size_t pos_ = 0;
  std::size_t base_ = 0;  ///< CDR alignment origin: the end of the encapsulation header
  Wire wire_;
  bool big_endian_ = false;
  std::string error_;
};

/// Writes one message in CDR (little endian, with its encapsulation header) or ROS 1 serialization.
class WireWriter {
 public:
  explicit WireWriter(Wire wire);
  void u8(std::uint8_t v);
  void u32(std::uint32_t v);
  void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  void f32(float v);
  void f64(double v);
  void string(const std::string& s);
  void sequence_length(std::size_t n) { u32(static_cast<std::uint32_t>(n)); }
  void f64_array(const double* v, std::size_t n) { for (std::size_t i = 0; i < n; ++i) f64(v[i]); }
  const std::vector<std::uint8_t>& bytes() const { return out_; }

 private:
  void align(std::size_t n);
  void raw(const void* p, std::size_t n);
  std::vector<std::uint8_t> out_;
  Wire wire_;
};

}  // namespace texgrid::formats::rosbag
