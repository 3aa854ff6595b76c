// CDR alignment (OMG DDS-XTypes 1.3, section 7.4.1, XCDR1 as ROS 2's Fast CDR writes it): a primitive of
// size n starts at an offset, counted from the end of the 4-byte encapsulation header, that is a
// multiple of n (8-byte types included). ROS 1 packs everything with no padding.
#include "formats/rosbag/wire.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>

namespace texgrid::formats::rosbag {

WireReader::WireReader(std::span<const std::uint8_t> data, Wire wire) : data_(data), wire_(wire) {
  if (wire_ != Wire::kCdr) return;
  if (data_.size() < 4) {
    error_ = fmt::format("{} bytes: too short for the CDR encapsulation header", data_.size());
    return;
  }
  // Representation identifier: 0x0000 CDR_BE, 0x0001 CDR_LE (0x0002/0x0003: PL_CDR, not used by ROS 2).
  if (data_[0] != 0 || data_[1] > 1) {
    error_ = fmt::format("byte 0: unsupported CDR encapsulation {:02x} {:02x}", data_[0], data_[1]);
    return;
  }
  big_endian_ = data_[1] == 0;
  pos_ = base_ = 4;
}

void WireReader::fail(const std::string& what) {
  if (error_.empty()) error_ = fmt::format("byte {}: {}", pos_, what);
}

bool WireReader::take(std::size_t size, std::size_t alignment, const std::uint8_t*& out) {
  if (!ok()) return false;
  std::size_t at = pos_;
  if (wire_ == Wire::kCdr && alignment > 1) at += (alignment - (at - base_) % alignment) % alignment;
  if (at > data_.size() || data_.size() - at < size) {
    fail(fmt::format("message ends after {} bytes, {} more needed", data_.size(), at + size - data_.size()));
    return false;
  }
  out = data_.data() + at;
  pos_ = at + size;
  return true;
}

namespace {
template <class T>
T load(const std::uint8_t* p, bool big_endian) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  if (big_endian) {
    auto bytes = std::bit_cast<std::array<std::uint8_t, sizeof(T)>>(v);
    std::reverse(bytes.begin(), bytes.end());
    v = std::bit_cast<T>(bytes);
  }
  return v;
}
}  // namespace

std::uint8_t WireReader::u8() {
  const std::uint8_t* p = nullptr;
  return take(1, 1, p) ? *p : 0;
}
std::uint16_t WireReader::u16() {
  const std::uint8_t* p = nullptr;
  return take(2, 2, p) ? load<std::uint16_t>(p, big_endian_) : 0;
}
std::span<const std::uint8_t> WireReader::raw(std::size_t n) {
  const std::uint8_t* p = nullptr;
  return take(n, 1, p) ? std::span<const std::uint8_t>(p, n) : std::span<const std::uint8_t>();
}
std::uint32_t WireReader::u32() {
  const std::uint8_t* p = nullptr;
  return take(4, 4, p) ? load<std::uint32_t>(p, big_endian_) : 0;
}
std::uint64_t WireReader::u64() {
  const std::uint8_t* p = nullptr;
  return take(8, 8, p) ? load<std::uint64_t>(p, big_endian_) : 0;
}
float WireReader::f32() {
  const std::uint8_t* p = nullptr;
  return take(4, 4, p) ? load<float>(p, big_endian_) : 0.0f;
}
double WireReader::f64() {
  const std::uint8_t* p = nullptr;
  return take(8, 8, p) ? load<double>(p, big_endian_) : 0.0;
}

std::uint32_t WireReader::sequence_length(std::size_t min_element_bytes) {
  const std::uint32_t n = u32();
  if (ok() && min_element_bytes > 0 && n > (data_.size() - pos_) / min_element_bytes) {
    fail(fmt::format("sequence of {} elements does not fit in the {} bytes left", n, data_.size() - pos_));
    return 0;
  }
  return n;
}

std::string WireReader::string() {
  const std::uint32_t n = sequence_length(1);
  if (!ok()) return {};
  if (wire_ == Wire::kCdr && n == 0) {
    fail("CDR string of length 0 (the length counts the terminating NUL)");
    return {};
  }
  const std::uint8_t* p = nullptr;
  if (!take(n, 1, p)) return {};
  std::size_t len = n;
  if (wire_ == Wire::kCdr) {
    if (p[n - 1] != 0) {
      fail("CDR string without its terminating NUL");
      return {};
    }
    --len;
  }
  return std::string(reinterpret_cast<const char*>(p), len);
}

std::vector<float> WireReader::f32_sequence() {
  const std::uint32_t n = sequence_length(4);
  std::vector<float> v(ok() ? n : 0);
  for (auto& x : v) x = f32();
  return v;
}

std::vector<double> WireReader::f64_sequence() {
  const std::uint32_t n = sequence_length(8);
  std::vector<double> v(ok() ? n : 0);
  for (auto& x : v) x = f64();
  return v;
}

std::vector<std::uint8_t> WireReader::u8_sequence() {
  const std::uint32_t n = sequence_length(1);
  const std::uint8_t* p = nullptr;
  if (!ok() || !take(n, 1, p)) return {};
  return std::vector<std::uint8_t>(p, p + n);
}

void WireReader::f64_array(double* out, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out[i] = f64();
}

WireWriter::WireWriter(Wire wire) : wire_(wire) {
  if (wire_ == Wire::kCdr) out_ = {0x00, 0x01, 0x00, 0x00};  // CDR_LE, options 0
}

void WireWriter::align(std::size_t n) {
  if (wire_ != Wire::kCdr) return;
  while ((out_.size() - 4) % n != 0) out_.push_back(0);
}

void WireWriter::raw(const void* p, std::size_t n) {
  const auto* b = static_cast<const std::uint8_t*>(p);
  out_.insert(out_.end(), b, b + n);
}

void WireWriter::u8(std::uint8_t v) { out_.push_back(v); }
void WireWriter::u32(std::uint32_t v) { align(4), raw(&v, 4); }
void WireWriter::f32(float v) { align(4), raw(&v, 4); }
void WireWriter::f64(double v) { align(8), raw(&v, 8); }
void WireWriter::string(const std::string& s) {
  const bool cdr = wire_ == Wire::kCdr;
  u32(static_cast<std::uint32_t>(s.size() + (cdr ? 1 : 0)));
  raw(s.data(), s.size());
  if (cdr) out_.push_back(0);
}

}  // namespace texgrid::formats::rosbag
