#include "pipeline/grid/openvdb/vdb_file_check.hpp"

#include <openvdb/version.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "formats/file_digest.hpp"

namespace texgrid::pipeline {
namespace {

constexpr std::uint32_t kMaxString = 4096;      // names, type names: texgrid's are < 32 bytes
constexpr std::uint32_t kMaxMetaValue = 1 << 20;
constexpr std::int32_t kMaxMetaEntries = 1024;
constexpr std::int32_t kMaxGrids = 64;
/// The header's UUID (36 characters) follows magic, file version, library version and the offsets flag.
constexpr std::uint64_t kUuidOffset = 8 + 4 + 4 + 4 + 1;

/// Little-endian records read with bounds: every length is checked against the bytes left.
class Reader {
 public:
  Reader(std::istream& in, std::uint64_t size, std::string path) : in_(in), size_(size), path_(std::move(path)) {}

  template <class T>
  bool read(T& value) {
    if (size_ - at_ < sizeof(T) || !in_.read(reinterpret_cast<char*>(&value), sizeof(T))) return fail("file ends early");
    at_ += sizeof(T);
    return true;
  }
  bool read_string(std::string& text, std::uint32_t max) {
    std::uint32_t length = 0;
    if (!read(length)) return false;
    if (length > max || length > size_ - at_) return fail("string length " + std::to_string(length) + " out of range");
    text.resize(length);
    if (!in_.read(text.data(), length)) return fail("file ends early");
    at_ += length;
    return true;
  }
  bool skip(std::uint64_t bytes) {
    if (bytes > size_ - at_) return fail("record of " + std::to_string(bytes) + " bytes runs past the end");
    in_.seekg(static_cast<std::streamoff>(bytes), std::ios::cur);
    at_ += bytes;
    return static_cast<bool>(in_) || fail("cannot seek");
  }
  bool fail(const std::string& why) {
    if (error_.empty()) error_ = path_ + ": byte " + std::to_string(at_) + ": " + why;
    return false;
  }
  /// FNV-1a 64 of the bytes from here to the end of the file; the read position is kept.
  std::uint64_t digest_rest() {
    const auto here = in_.tellg();
    std::vector<char> chunk(1 << 20);
    std::uint64_t digest = formats::kFnv1a64Offset;
    while (in_.read(chunk.data(), static_cast<std::streamsize>(chunk.size())) || in_.gcount() > 0) {
      digest = formats::fnv1a64({chunk.data(), static_cast<std::size_t>(in_.gcount())}, digest);
    }
    in_.clear();
    in_.seekg(here);
    return digest;
  }
  std::uint64_t at() const { return at_; }
  std::uint64_t size() const { return size_; }
  Status status() const { return error_.empty() ? Status() : Status(BadInput(error_)); }

 private:
  std::istream& in_;
  std::uint64_t size_;
  std::uint64_t at_ = 0;
  std::string path_;
  std::string error_;
};

bool check_header(Reader& r) {
  std::int64_t magic = 0;
  std::uint32_t version = 0, major = 0, minor = 0;
  char offsets = 0;
  std::string uuid(36, '\0');
  if (!r.read(magic)) return false;
  if (magic != openvdb::OPENVDB_MAGIC) return r.fail("not an OpenVDB file (bad magic number)");
  if (!r.read(version) || !r.read(major) || !r.read(minor) || !r.read(offsets)) return false;
  if (version < openvdb::OPENVDB_FILE_VERSION_NODE_MASK_COMPRESSION || version > openvdb::OPENVDB_FILE_VERSION) {
    return r.fail("OpenVDB file version " + std::to_string(version) + " is not one this build reads");
  }
  if (offsets != 1) return r.fail("file has no grid offsets (texgrid writes them)");
  for (char& c : uuid) {
    if (!r.read(c)) return false;
    if (!(std::isxdigit(static_cast<unsigned char>(c)) || c == '-')) return r.fail("bad UUID");
  }
  return true;
}

/// The file-level digest entry: where its 16 hex digits sit and what they say.
struct DigestField {
  std::uint64_t at = 0;
  std::string hex;
};

bool check_metadata(Reader& r, std::optional<DigestField>& digest) {
  std::int32_t count = 0;
  if (!r.read(count)) return false;
  if (count < 0 || count > kMaxMetaEntries) return r.fail("metadata count " + std::to_string(count) + " out of range");
  std::string name, type;
  for (std::int32_t i = 0; i < count; ++i) {
    std::uint32_t bytes = 0;
    if (!r.read_string(name, kMaxString) || !r.read_string(type, kMaxString) || !r.read(bytes)) return false;
    if (bytes > kMaxMetaValue) return r.fail("metadata '" + name + "' of " + std::to_string(bytes) + " bytes");
    if (name != kOpenVdbDigestName) {
      if (!r.skip(bytes)) return false;
      continue;
    }
    if (type != "string" || bytes != 16) return r.fail("metadata '" + name + "' is not 16 hex digits");
    DigestField field{r.at(), std::string(16, '\0')};
    for (char& c : field.hex) {
      if (!r.read(c)) return false;
      if (!std::isxdigit(static_cast<unsigned char>(c))) return r.fail("metadata '" + name + "' is not 16 hex digits");
    }
    digest = field;
  }
  return true;
}

/// The grid data (everything after the file metadata) against the digest texgrid wrote: a damaged
/// file is refused here, before OpenVDB reads a byte of its trees (they trust every size they read).
bool check_digest(Reader& r, const std::optional<DigestField>& digest) {
  if (!digest) {
    return r.fail("no '" + std::string(kOpenVdbDigestName) +
                  "' metadata: not a grid.vdb written by this texgrid (rebuild the map with `texgrid build`)");
  }
  const std::uint64_t stored = std::stoull(digest->hex, nullptr, 16);
  if (stored != r.digest_rest()) {
    return r.fail("grid data does not match the file's digest (the file is damaged or was changed after texgrid wrote it)");
  }
  return true;
}

bool check_grids(Reader& r) {
  std::int32_t count = 0;
  if (!r.read(count)) return false;
  if (count < 1 || count > kMaxGrids) return r.fail("grid count " + std::to_string(count) + " out of range");
  const std::string types[] = {"Tree_float_5_4_3", "Tree_vec3i_5_4_3", "Tree_int32_5_4_3"};
  for (std::int32_t i = 0; i < count; ++i) {
    std::string name, type, parent;
    std::int64_t grid = 0, block = 0, end = 0;
    if (!r.read_string(name, kMaxString) || !r.read_string(type, kMaxString) || !r.read_string(parent, kMaxString)) return false;
    if (std::find(std::begin(types), std::end(types), type) == std::end(types)) return r.fail("grid type '" + type + "' is not texgrid's");
    if (!parent.empty()) return r.fail("instanced grid '" + name + "' (texgrid writes none)");
    if (!r.read(grid) || !r.read(block) || !r.read(end)) return false;
    // Each grid's data follows its descriptor; the next descriptor starts at the grid's end.
    const auto at = static_cast<std::int64_t>(r.at()), size = static_cast<std::int64_t>(r.size());
    if (!(at <= grid && grid < block && block <= end && end <= size)) {
      return r.fail("grid '" + name + "' data range [" + std::to_string(grid) + ", " + std::to_string(end) + ") outside the file");
    }
    if (!r.skip(static_cast<std::uint64_t>(end - at))) return false;
  }
  return true;
}

}  // namespace

Status check_openvdb_file(const std::filesystem::path& file) {
  const std::string path = file.string();
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  if (ec) return BadInput(path + ": cannot read: " + ec.message());
  std::ifstream in(file, std::ios::binary);
  if (!in) return BadInput(path + ": cannot open");
  Reader r(in, size, path);
  std::optional<DigestField> digest;
  if (check_header(r) && check_metadata(r, digest) && check_digest(r, digest)) (void)check_grids(r);
  return r.status();
}

Status stamp_openvdb_digest(const std::filesystem::path& file) {
  const std::string path = file.string();
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  if (ec) return BadInput(path + ": cannot read: " + ec.message());
  std::fstream io(file, std::ios::binary | std::ios::in | std::ios::out);
  if (!io) return BadInput(path + ": cannot open for writing");
  Reader r(io, size, path);
  std::optional<DigestField> digest;
  if (!check_header(r) || !check_metadata(r, digest)) return r.status();
  if (!digest) return BadInput(path + ": no '" + std::string(kOpenVdbDigestName) + "' metadata to stamp");
  const std::uint64_t grids_digest = r.digest_rest();
  const std::string hex = formats::digest_hex(grids_digest);
  io.seekp(static_cast<std::streamoff>(digest->at));
  io.write(hex.data(), static_cast<std::streamsize>(hex.size()));
  // OpenVDB writes a random UUID into the header; one made from the grid data instead makes
  // equal maps equal files (a sharded build's merge, a rebuild).
  const std::string digits = hex + formats::digest_hex(formats::fnv1a64(hex, grids_digest));
  const std::string uuid = digits.substr(0, 8) + "-" + digits.substr(8, 4) + "-" + digits.substr(12, 4) + "-" +
                           digits.substr(16, 4) + "-" + digits.substr(20, 12);
  io.seekp(static_cast<std::streamoff>(kUuidOffset));
  io.write(uuid.data(), static_cast<std::streamsize>(uuid.size()));
  io.flush();
  if (!io) return BadInput(path + ": cannot write the digest");
  return {};
}

}  // namespace texgrid::pipeline
