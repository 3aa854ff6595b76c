#include "formats/cloud_ops.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <optional>
#include <stdexcept>

#include "formats/voxel_key.hpp"

namespace texgrid::formats {
namespace {

/// Copies point i of `src` with all its attributes to the end of `dst`.
void append_point(const ColorCloud& src, std::size_t i, ColorCloud& dst) {
  dst.points.push_back(src.points[i]);
  if (src.has_colors()) dst.colors.push_back(src.colors[i]);
  if (src.has_normals()) dst.normals.push_back(src.normals[i]);
  if (src.has_intensity()) dst.intensity.push_back(src.intensity[i]);
}

/// 64-bit voxel coordinates: a cloud at a fine voxel edge can reach past formats::VoxelKey's 32 bits.
using WideVoxelKey = std::array<std::int64_t, 3>;

WideVoxelKey voxel_key(const Eigen::Vector3f& p, double voxel_m) {
  return {voxel_coordinate(p.x(), voxel_m), voxel_coordinate(p.y(), voxel_m), voxel_coordinate(p.z(), voxel_m)};
}

/// Appends the mean of points index_at(begin) .. index_at(end - 1) (one voxel) to `dst`.
template <class IndexAt>
void append_mean(const ColorCloud& src, const IndexAt& index_at, std::size_t begin, std::size_t end, ColorCloud& dst) {
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), n = Eigen::Vector3d::Zero(), rgb = Eigen::Vector3d::Zero();
  double intensity = 0.0;
  for (std::size_t k = begin; k < end; ++k) {
    const std::size_t i = index_at(k);
    p += src.points[i].cast<double>();
    if (src.has_colors()) rgb += Eigen::Vector3d(src.colors[i].r, src.colors[i].g, src.colors[i].b);
    if (src.has_normals()) n += src.normals[i].cast<double>();
    if (src.has_intensity()) intensity += src.intensity[i];
  }
  const double count = double(end - begin);
  dst.points.push_back((p / count).cast<float>());
  if (src.has_colors()) {
    const Eigen::Vector3d c = (rgb / count).array().round();
    dst.colors.push_back({std::uint8_t(c.x()), std::uint8_t(c.y()), std::uint8_t(c.z())});
  }
  if (src.has_normals()) dst.normals.push_back((n.norm() > 0.0 ? n.normalized() : n).cast<float>());
  if (src.has_intensity()) dst.intensity.push_back(float(intensity / count));
}

/// One mean per run of points with equal keys along the order, in that order.
template <class SameVoxel, class IndexAt>
ColorCloud voxel_means(const ColorCloud& cloud, std::size_t n, const SameVoxel& same, const IndexAt& index_at) {
  ColorCloud out;
  out.origin = cloud.origin;
  for (std::size_t begin = 0; begin < n;) {
    std::size_t end = begin + 1;
    while (end < n && same(begin, end)) ++end;
    append_mean(cloud, index_at, begin, end, out);
    begin = end;
  }
  return out;
}

/// Voxel keys packed into one integer: offsets from the cloud's lowest voxel, `bits` per axis,
/// x first, so that packed keys order like WideVoxelKey.
struct Packing {
  WideVoxelKey lo;
  int bits[3];
  int total;
  std::uint64_t pack(const WideVoxelKey& k) const {
    const auto offset = [&](std::size_t a) {  // unsigned: defined (and right) for any k >= lo
      return static_cast<std::uint64_t>(k[a]) - static_cast<std::uint64_t>(lo[a]);
    };
    return ((offset(0) << bits[1] | offset(1)) << bits[2]) | offset(2);
  }
};

/// The packing of the cloud's voxel keys; nullopt when they would need all 64 bits (then no
/// shift in pack reaches 64), the cloud is empty or too large for 32-bit indices.
std::optional<Packing> packing_of(const ColorCloud& cloud, double voxel_m) {
  if (cloud.empty() || cloud.size() > std::numeric_limits<std::uint32_t>::max()) return std::nullopt;
  // floor(x / voxel) never decreases with x: the corners' keys bound every point's key.
  Eigen::Vector3f min = cloud.points.front(), max = min;
  for (const auto& point : cloud.points) min = min.cwiseMin(point), max = max.cwiseMax(point);
  Packing p{voxel_key(min, voxel_m), {0, 0, 0}, 0};
  const WideVoxelKey hi = voxel_key(max, voxel_m);
  for (std::size_t a = 0; a < 3; ++a) {
    p.bits[a] = 64 - std::countl_zero(static_cast<std::uint64_t>(hi[a]) - static_cast<std::uint64_t>(p.lo[a]));
    p.total += p.bits[a];
  }
  if (p.total > 63) return std::nullopt;
  return p;
}

/// voxel_downsample by a stable LSD radix sort of (packed key, index), a byte per pass over the
/// bytes the keys use: linear in the point count, where a comparison sort of a scan's millions of
/// indices (two key lookups per comparison) was the whole cost of thinning it. Key is uint32_t when
/// the packed keys fit (a room at cm voxels), halving the memory that the sort walks.
template <class Key>
ColorCloud radix_downsample(const ColorCloud& cloud, double voxel_m, const Packing& packing) {
  struct Item {
    Key key;
    std::uint32_t index;
  };
  std::vector<Item> items(cloud.size()), next(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i)
    items[i] = {static_cast<Key>(packing.pack(voxel_key(cloud.points[i], voxel_m))), static_cast<std::uint32_t>(i)};
  for (int shift = 0; shift < packing.total; shift += 8) {
    std::array<std::size_t, 257> start{};
    for (const auto& item : items) ++start[((item.key >> shift) & 0xFF) + 1];
    for (std::size_t b = 1; b < start.size(); ++b) start[b] += start[b - 1];
    for (const auto& item : items) next[start[(item.key >> shift) & 0xFF]++] = item;  // stable: input order kept
    items.swap(next);
  }
  next = {};
  return voxel_means(
      cloud, items.size(), [&](std::size_t a, std::size_t b) { return items[a].key == items[b].key; },
      [&](std::size_t k) { return items[k].index; });
}

}  // namespace

ColorCloud crop(const ColorCloud& cloud, const Eigen::Vector3f& min, const Eigen::Vector3f& max) {
  ColorCloud out;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud.points[i];
    if ((p.array() >= min.array()).all() && (p.array() <= max.array()).all()) append_point(cloud, i, out);
  }
  out.origin = cloud.origin;
  return out;
}

ColorCloud voxel_downsample(const ColorCloud& cloud, double voxel_m) {
  if (!(voxel_m > 0.0)) throw std::invalid_argument("voxel_downsample: voxel_m must be positive");
  // A NaN or a coordinate beyond 2^62 voxels has no voxel key (the integer cast would be undefined).
  const double limit = 0x1p62 * voxel_m;
  const auto keyable = [limit](const Eigen::Vector3f& p) { return (p.cast<double>().array().abs() < limit).all(); };
  if (!std::all_of(cloud.points.begin(), cloud.points.end(), keyable)) {
    ColorCloud kept;
    kept.origin = cloud.origin;
    for (std::size_t i = 0; i < cloud.size(); ++i)
      if (keyable(cloud.points[i])) append_point(cloud, i, kept);
    return voxel_downsample(kept, voxel_m);
  }
  // Points of one voxel are averaged in input order, so the result is bit-for-bit repeatable.
  if (const auto packing = packing_of(cloud, voxel_m))
    return packing->total <= 32 ? radix_downsample<std::uint32_t>(cloud, voxel_m, *packing)
                                : radix_downsample<std::uint64_t>(cloud, voxel_m, *packing);
  std::vector<WideVoxelKey> keys(cloud.size());  // keys wider than 63 bits, or an empty cloud
  for (std::size_t i = 0; i < cloud.size(); ++i) keys[i] = voxel_key(cloud.points[i], voxel_m);
  std::vector<std::size_t> order(cloud.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return keys[a] < keys[b]; });
  return voxel_means(
      cloud, order.size(), [&](std::size_t a, std::size_t b) { return keys[order[a]] == keys[order[b]]; },
      [&](std::size_t k) { return order[k]; });
}

ColorCloud transformed(const ColorCloud& cloud, const Pose3& T) {
  ColorCloud out = cloud;
  const Eigen::Matrix3d R = T.linear();
  out.origin = R * cloud.origin;  // T(origin + p) = R origin + T(p)
  for (auto& p : out.points) p = (T * p.cast<double>()).cast<float>();
  for (auto& n : out.normals) n = (R * n.cast<double>()).cast<float>();
  return out;
}

}  // namespace texgrid::formats
