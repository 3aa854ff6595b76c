#include "pipeline/grid/grid_part_file.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "formats/atomic_file.hpp"
#include "formats/file_digest.hpp"

namespace texgrid::pipeline {
namespace {

static_assert(std::endian::native == std::endian::little, "part files are written in the machine's byte order");

constexpr std::string_view kMagic = "TXGPART\n";  // 8 bytes
constexpr std::size_t kChecksumBytes = 8;
/// Longest input path a part holds (a file system's PATH_MAX).
constexpr std::uint32_t kMaxPathBytes = 4096;
/// Largest |D| a part may hold [2^-16]: 2^24 log-odds, past any scan count's sum, and far enough
/// from int64's end that merging millions of parts cannot overflow.
constexpr std::int64_t kMaxShift = std::int64_t{1} << 40;

class Writer {
 public:
  template <class T>
  void put(T value) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    data.append(bytes, sizeof(T));
  }
  void put_bytes(std::string_view s) { data.append(s); }
  std::string data;
};

class Reader {
 public:
  Reader(std::string_view data, std::string path) : data_(data), path_(std::move(path)) {}
  std::size_t offset() const { return at_; }
  std::size_t left() const { return data_.size() - at_; }
  template <class T>
  Result<T> get(const char* what) {
    if (left() < sizeof(T)) return error(fmt::format("file ends inside {}", what));
    T value;
    std::memcpy(&value, data_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  Result<std::string> get_bytes(std::size_t n, const char* what) {
    if (left() < n) return error(fmt::format("file ends inside {}", what));
    std::string s(data_.substr(at_, n));
    at_ += n;
    return s;
  }
  Error error(const std::string& message, std::size_t at) const {
    return BadInput(fmt::format("{}: byte {}: {}", path_, at, message));
  }
  Error error(const std::string& message) const { return error(message, at_); }

 private:
  std::string_view data_;
  std::string path_;
  std::size_t at_ = 0;
};

void put_voxel(Writer& w, const PartVoxel& v) {
  for (int a = 0; a < 3; ++a) w.put<std::int32_t>(v.key[a]);
  w.put<std::int64_t>(v.occupancy.shift);
  w.put<std::int64_t>(v.occupancy.lo);
  w.put<std::int64_t>(v.occupancy.hi);
  w.put<std::uint8_t>(static_cast<std::uint8_t>((v.hit ? 1 : 0) | (v.capped ? 2 : 0)));
  for (const std::uint32_t c : v.texture.color_sum) w.put(c);
  w.put(v.texture.color_count);
  w.put(v.texture.face_mask);
  w.put(v.surface.count);
  for (const auto* part : {&v.surface.sum, &v.surface.square, &v.surface.cross})
    for (const std::uint32_t x : *part) w.put(x);
}

#define TEXGRID_GET(var, type, what) \
  auto var##_read = r.get<type>(what);   \
  if (!var##_read) return var##_read.error(); \
  const type var = *var##_read

Result<PartVoxel> get_voxel(Reader& r) {
  PartVoxel v;
  for (int a = 0; a < 3; ++a) {
    TEXGRID_GET(k, std::int32_t, "a voxel key");
    v.key[a] = k;
  }
  TEXGRID_GET(shift, std::int64_t, "a belief");
  TEXGRID_GET(lo, std::int64_t, "a belief");
  TEXGRID_GET(hi, std::int64_t, "a belief");
  v.occupancy = {shift, lo, hi};
  TEXGRID_GET(flags, std::uint8_t, "voxel flags");
  if (flags > 3) return r.error(fmt::format("voxel flags {} (only bits 0 and 1 are defined)", flags), r.offset() - 1);
  v.hit = (flags & 1) != 0;
  v.capped = (flags & 2) != 0;
  for (std::uint32_t& c : v.texture.color_sum) {
    TEXGRID_GET(x, std::uint32_t, "a colour sum");
    c = x;
  }
  TEXGRID_GET(count, std::uint32_t, "a colour count");
  TEXGRID_GET(faces, std::uint8_t, "a face mask");
  v.texture.color_count = count;
  v.texture.face_mask = faces;
  TEXGRID_GET(points, std::uint32_t, "a point count");
  v.surface.count = points;
  for (auto* part : {&v.surface.sum, &v.surface.square, &v.surface.cross})
    for (std::uint32_t& x : *part) {
      TEXGRID_GET(s, std::uint32_t, "a position sum");
      x = s;
    }
  return v;
}

}  // namespace

Status write_grid_part(const std::filesystem::path& path, const GridPart& part) {
  Writer w;
  w.put_bytes(kMagic);
  w.put<std::uint32_t>(kGridPartVersion);
  w.put<std::uint32_t>(static_cast<std::uint32_t>(kGridPartRecordBytes));
  const GridConfig& c = part.config;
  for (const double v : {c.resolution, c.max_range, c.prob_hit, c.prob_miss, c.clamp_min, c.clamp_max,
                         c.occupied_threshold, c.face_min_cosine})
    w.put(v);
  w.put<std::uint64_t>(part.scan_begin);
  w.put<std::uint64_t>(part.scan_end);
  w.put<std::uint64_t>(part.scan_count);
  w.put<std::int32_t>(part.tiles.tile_voxels);
  w.put<std::uint32_t>(part.tiles.index);
  w.put<std::uint32_t>(part.tiles.count);
  w.put<std::uint32_t>(static_cast<std::uint32_t>(part.inputs.size()));
  for (const MapInput& in : part.inputs) {
    const std::string p = in.path.string();
    w.put<std::uint32_t>(static_cast<std::uint32_t>(p.size()));
    w.put_bytes(p);
    w.put_bytes(in.fnv1a64);
  }
  w.put<std::uint64_t>(part.voxels.size());
  w.data.reserve(w.data.size() + part.voxels.size() * kGridPartRecordBytes + kChecksumBytes);
  for (const PartVoxel& v : part.voxels) put_voxel(w, v);
  w.put<std::uint64_t>(formats::fnv1a64(w.data));
  return formats::write_file_atomic(path, [&](std::ostream& out) -> Status {
    out.write(w.data.data(), static_cast<std::streamsize>(w.data.size()));
    return {};
  });
}

Result<GridPart> read_grid_part(const std::filesystem::path& file) {
  const std::string path = file.string();
  std::ifstream in(file, std::ios::binary);
  if (!in) return BadInput(path + ": cannot open");
  const std::string data{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  Reader r(data, path);
  GridPart part;
  auto magic = r.get_bytes(kMagic.size(), "the magic");
  if (!magic) return magic.error();
  if (*magic != kMagic) return r.error("not a texgrid part file (no TXGPART magic)", 0);
  TEXGRID_GET(version, std::uint32_t, "the version");
  if (version != kGridPartVersion)
    return r.error(fmt::format("part file version {} (this texgrid reads version {})", version, kGridPartVersion), 8);
  TEXGRID_GET(record_bytes, std::uint32_t, "the record size");
  if (record_bytes != kGridPartRecordBytes)
    return r.error(fmt::format("record size {} (version {} has {})", record_bytes, version, kGridPartRecordBytes), 12);
  GridConfig& c = part.config;
  for (double* v : {&c.resolution, &c.max_range, &c.prob_hit, &c.prob_miss, &c.clamp_min, &c.clamp_max,
                    &c.occupied_threshold, &c.face_min_cosine}) {
    TEXGRID_GET(x, double, "the grid parameters");
    *v = x;
  }
  if (!(c.resolution > 0.0) || !(c.max_range >= 0.0) || !(c.prob_hit > 0.5 && c.prob_hit < 1.0) ||
      !(c.prob_miss > 0.0 && c.prob_miss < 0.5) || !(c.clamp_min > 0.0 && c.clamp_min < c.clamp_max && c.clamp_max < 1.0) ||
      !(c.occupied_threshold > 0.0 && c.occupied_threshold < 1.0) || !(c.face_min_cosine >= 0.0 && c.face_min_cosine < 1.0))
    return r.error("grid parameters out of range (resolution, max_range, probabilities)", 16);
  TEXGRID_GET(scan_begin, std::uint64_t, "the scan range");
  TEXGRID_GET(scan_end, std::uint64_t, "the scan range");
  TEXGRID_GET(scan_count, std::uint64_t, "the scan range");
  if (!(scan_begin <= scan_end && scan_end <= scan_count))
    return r.error(fmt::format("scan range {}..{} of {} is not one", scan_begin, scan_end, scan_count), 80);
  part.scan_begin = scan_begin, part.scan_end = scan_end, part.scan_count = scan_count;
  TEXGRID_GET(tile_voxels, std::int32_t, "the tiling");
  TEXGRID_GET(tile_index, std::uint32_t, "the tiling");
  TEXGRID_GET(tile_count, std::uint32_t, "the tiling");
  if (tile_voxels < 0 || tile_count == 0 || tile_index >= tile_count || (tile_voxels == 0 && tile_count != 1))
    return r.error(fmt::format("tiling {} voxels, group {} of {} is not one", tile_voxels, tile_index, tile_count), 104);
  part.tiles = {tile_voxels, tile_index, tile_count};
  const std::size_t inputs_at = r.offset();
  TEXGRID_GET(input_count, std::uint32_t, "the input count");
  if (input_count != scan_end - scan_begin + 1)
    return r.error(fmt::format("{} inputs for {} scans (the scan set file and one per scan)", input_count,
                               scan_end - scan_begin), inputs_at);
  for (std::uint32_t i = 0; i < input_count; ++i) {
    const std::size_t at = r.offset();
    TEXGRID_GET(length, std::uint32_t, "an input path length");
    if (length == 0 || length > kMaxPathBytes) return r.error(fmt::format("input path length {}", length), at);
    auto p = r.get_bytes(length, "an input path");
    if (!p) return p.error();
    auto hash = r.get_bytes(16, "an input hash");
    if (!hash) return hash.error();
    if (hash->find_first_not_of("0123456789abcdef") != std::string::npos)
      return r.error("input hash is not 16 hex digits", r.offset() - 16);
    part.inputs.push_back({*p, *hash});
  }
  const std::size_t count_at = r.offset();
  TEXGRID_GET(voxel_count, std::uint64_t, "the voxel count");
  const std::size_t records_at = r.offset();
  if (voxel_count > (r.left() / kGridPartRecordBytes) || r.left() != voxel_count * kGridPartRecordBytes + kChecksumBytes)
    return r.error(fmt::format("{} voxels need {} bytes after byte {}, the file has {}", voxel_count,
                               voxel_count * kGridPartRecordBytes + kChecksumBytes, records_at, r.left()),
                   count_at);
  const std::size_t checksum_at = data.size() - kChecksumBytes;
  std::uint64_t stored = 0;
  std::memcpy(&stored, data.data() + checksum_at, kChecksumBytes);
  if (formats::fnv1a64(std::string_view(data).substr(0, checksum_at)) != stored)
    return r.error("checksum mismatch: the file is damaged", checksum_at);
  const OccupancyModel model(c);
  const std::int64_t lo = log_odds_units(model.clamp_min), hi = log_odds_units(model.clamp_max);
  part.voxels.reserve(static_cast<std::size_t>(voxel_count));
  for (std::uint64_t i = 0; i < voxel_count; ++i) {
    const std::size_t at = r.offset();
    auto v = get_voxel(r);
    if (!v) return v.error();
    const auto bad = [&](const std::string& what) { return r.error(fmt::format("voxel record {}: {}", i, what), at); };
    for (int a = 0; a < 3; ++a)
      if (v->key[a] < -kMaxKey - 1 || v->key[a] > kMaxKey) return bad("voxel key out of range");
    if (!part.voxels.empty() && !(part.voxels.back().key < v->key)) return bad("voxel keys not in increasing order");
    if (!part.tiles.contains(v->key)) return bad("voxel outside the part's tiles");
    const ClampedShift& s = v->occupancy;
    if (!(lo <= s.lo && s.lo <= s.hi && s.hi <= hi) || s.shift < -kMaxShift || s.shift > kMaxShift)
      return bad("belief outside the clamps");
    const bool textured = v->texture != VoxelTexture{} || v->surface.count > 0;
    if (!v->hit && (textured || v->capped)) return bad("colour or surface sums on a voxel never hit");
    if (v->hit && (v->surface.count == 0 || !v->surface.plausible())) return bad("surface sums that no points give");
    if (v->texture.color_count > VoxelTexture::kMaxColorCount ||
        std::any_of(v->texture.color_sum.begin(), v->texture.color_sum.end(),
                    [&](std::uint32_t sum) { return sum > 255ull * v->texture.color_count; }))
      return bad("colour sums that no points give");
    if (v->texture.face_mask > 63) return bad("face mask with undefined bits");
    part.voxels.push_back(*v);
  }
  return part;
}

}  // namespace texgrid::pipeline
