#pragma once
// Test helper: an E57 file as its logical bytes (checksums stripped), so a test can edit the XML
// or the binary sections and write the pages back with fresh (or deliberately bad) checksums.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>

#include "formats/crc32c.hpp"

namespace texgrid::formats::testing {

class E57Bytes {
 public:
  explicit E57Bytes(const std::string& file) {
    for (std::size_t p = 0; p + 1024 <= file.size(); p += 1024) logical_.append(file, p, 1020);
    xml_begin_ = logical_of(u64(24));
    xml_length_ = u64(32);
  }
  std::string xml() const { return logical_.substr(xml_begin_, xml_length_); }
  /// Replaces the XML section (it is the last thing in the file, as every writer puts it).
  void set_xml(const std::string& xml) {
    logical_.resize(xml_begin_);
    logical_ += xml;
    xml_length_ = xml.size();
  }
  /// Inserts bytes at a logical offset before the XML (the XML moves along).
  void insert(std::size_t logical, const std::string& bytes) {
    logical_.insert(logical, bytes);
    xml_begin_ += bytes.size();
  }
  void put_u64(std::size_t logical, std::uint64_t v) { std::memcpy(logical_.data() + logical, &v, 8); }
  std::uint64_t get_u64(std::size_t logical) const { return u64(logical); }
  std::string& logical() { return logical_; }
  /// The file: header fields updated, pages with their CRC-32C (big endian).
  std::string file() const {
    std::string l = logical_;
    const std::uint64_t pages = (l.size() + 1019) / 1020;
    l.resize(pages * 1020, '\0');
    const std::uint64_t length = pages * 1024, xml_offset = physical_of(xml_begin_);
    std::memcpy(l.data() + 16, &length, 8);
    std::memcpy(l.data() + 24, &xml_offset, 8);
    std::memcpy(l.data() + 32, &xml_length_, 8);
    std::string out;
    for (std::uint64_t p = 0; p < pages; ++p) {
      const std::string payload = l.substr(p * 1020, 1020);
      const std::uint32_t crc = crc32c(reinterpret_cast<const unsigned char*>(payload.data()), 1020);
      out += payload;
      for (int s = 24; s >= 0; s -= 8) out += static_cast<char>((crc >> s) & 0xFF);
    }
    return out;
  }
  static std::uint64_t logical_of(std::uint64_t physical) { return physical / 1024 * 1020 + physical % 1024; }
  static std::uint64_t physical_of(std::uint64_t logical) { return logical / 1020 * 1024 + logical % 1020; }

 private:
  std::uint64_t u64(std::size_t at) const {
    std::uint64_t v;
    std::memcpy(&v, logical_.data() + at, 8);
    return v;
  }
  std::string logical_;
  std::size_t xml_begin_ = 0, xml_length_ = 0;
};

/// `text` with the first `from` replaced by `to` (which must occur).
inline std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

}  // namespace texgrid::formats::testing
