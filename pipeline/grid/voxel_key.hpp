#pragma once
// Integer voxel coordinates shared by every backend: voxel (x, y, z) spans
// [x, x + 1) * resolution along each axis, so its centre is (x + 0.5) * resolution.
#include <Eigen/Core>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>

#include "formats/voxel_key.hpp"

namespace texgrid::pipeline {

using formats::VoxelKey;
using formats::VoxelKeyHash;

/// Keys stay within +-kMaxKey on every axis so that every backend can hold them
/// (OctoMap's 16-level tree addresses 2^16 voxels per axis).
inline constexpr std::int32_t kMaxKey = 32767 - 1;

inline VoxelKey key_of(const Eigen::Vector3d& p, double resolution) {
  return {static_cast<std::int32_t>(std::floor(p.x() / resolution)),
          static_cast<std::int32_t>(std::floor(p.y() / resolution)),
          static_cast<std::int32_t>(std::floor(p.z() / resolution))};
}

inline Eigen::Vector3d center_of(const VoxelKey& k, double resolution) {
  return {(k.x + 0.5) * resolution, (k.y + 0.5) * resolution, (k.z + 0.5) * resolution};
}

inline bool key_in_range(const Eigen::Vector3d& p, double resolution) {
  const double limit = kMaxKey * resolution;
  return std::abs(p.x()) < limit && std::abs(p.y()) < limit && std::abs(p.z()) < limit;
}

/// 8 x 8 x 8 voxels with a bit each, at an origin whose coordinates are multiples of 8. Bit n of the
/// 512 (word n / 64) is voxel origin + (n >> 6, (n >> 3) & 7, n & 7): OpenVDB's leaf-node layout,
/// so a block maps onto one leaf of the OpenVDB backend.
struct VoxelBlock {
  static constexpr std::int32_t kDim = 8;
  VoxelKey origin;
  std::array<std::uint64_t, 8> words{};

  static VoxelKey origin_of(const VoxelKey& k) { return {k.x & ~7, k.y & ~7, k.z & ~7}; }
  static unsigned offset_of(const VoxelKey& k) {
    return (static_cast<unsigned>(k.x & 7) << 6) | (static_cast<unsigned>(k.y & 7) << 3) | static_cast<unsigned>(k.z & 7);
  }
  VoxelKey key_at(unsigned offset) const {
    return {origin.x + static_cast<std::int32_t>(offset >> 6), origin.y + static_cast<std::int32_t>((offset >> 3) & 7),
            origin.z + static_cast<std::int32_t>(offset & 7)};
  }
  bool test(unsigned offset) const { return (words[offset >> 6] >> (offset & 63)) & 1u; }
  void reset(unsigned offset) { words[offset >> 6] &= ~(std::uint64_t{1} << (offset & 63)); }
  void set(unsigned offset) { words[offset >> 6] |= std::uint64_t{1} << (offset & 63); }
  std::size_t count() const;
  /// Calls fn(offset) for every set bit, in increasing offset order.
  template <class Fn>
  void for_each(Fn&& fn) const {
    for (unsigned w = 0; w < 8; ++w) {
      for (std::uint64_t bits = words[w]; bits != 0; bits &= bits - 1) fn(w * 64 + static_cast<unsigned>(std::countr_zero(bits)));
    }
  }
};
inline std::size_t VoxelBlock::count() const {
  std::size_t n = 0;
  for (const std::uint64_t w : words) n += static_cast<std::size_t>(std::popcount(w));
  return n;
}

/// The six faces of a voxel, as bits of a face mask.
enum class Face : std::uint8_t { kPosX = 0, kNegX = 1, kPosY = 2, kNegY = 3, kPosZ = 4, kNegZ = 5 };
inline constexpr std::uint8_t face_bit(Face f) { return static_cast<std::uint8_t>(1u << static_cast<int>(f)); }
inline constexpr std::uint8_t kAllFaces = 0x3f;

/// Faces a ray of direction `dir` (unit length) sees when it hits a voxel: those whose outward
/// normal n has dot(n, dir) < -min_cosine, i.e. the faces turned towards the sensor.
inline std::uint8_t faces_seen(const Eigen::Vector3d& dir, double min_cosine) {
  std::uint8_t mask = 0;
  for (int axis = 0; axis < 3; ++axis) {
    if (dir[axis] < -min_cosine) mask |= static_cast<std::uint8_t>(1u << (2 * axis));      // + face
    if (dir[axis] > min_cosine) mask |= static_cast<std::uint8_t>(1u << (2 * axis + 1));   // - face
  }
  return mask;
}

/// What a voxel accumulated from the points that fell into it (the paper's mean-color rule):
/// a color sum and a count, so "no color yet" (count 0) is never a color, plus the seen faces.
struct VoxelTexture {
  std::array<std::uint32_t, 3> color_sum{};  ///< sum of r, g, b over `color_count` points
  std::uint32_t color_count = 0;             ///< points with a color that fell into the voxel
  std::uint8_t face_mask = 0;                ///< bit Face::k* set when that face was seen

  /// Past this many points a voxel's mean no longer changes visibly; stopping there keeps every
  /// sum within a signed 32-bit integer in every backend (255 * 2^23 < 2^31).
  static constexpr std::uint32_t kMaxColorCount = 1u << 23;

  void add(const VoxelTexture& scan) {
    face_mask |= scan.face_mask;
    if (scan.color_count == 0 || color_count + scan.color_count > kMaxColorCount) return;
    for (int c = 0; c < 3; ++c) color_sum[c] += scan.color_sum[c];
    color_count += scan.color_count;
  }
  friend bool operator==(const VoxelTexture&, const VoxelTexture&) = default;
};

}  // namespace texgrid::pipeline
