#pragma once
// Integer voxel coordinates shared by every backend: voxel (x, y, z) spans
// [x, x + 1) * resolution along each axis, so its centre is (x + 0.5) * resolution.
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>

namespace texgrid::pipeline {

struct VoxelKey {
  std::int32_t x = 0, y = 0, z = 0;
  friend bool operator==(const VoxelKey&, const VoxelKey&) = default;
  friend auto operator<=>(const VoxelKey&, const VoxelKey&) = default;  ///< lexicographic (x, y, z)
  std::int32_t operator[](int axis) const { return axis == 0 ? x : (axis == 1 ? y : z); }
  std::int32_t& operator[](int axis) { return axis == 0 ? x : (axis == 1 ? y : z); }
};

struct VoxelKeyHash {
  std::size_t operator()(const VoxelKey& k) const {
    // Teschner et al. spatial hash primes; cheap and well spread for voxel grids.
    return static_cast<std::size_t>(static_cast<std::uint32_t>(k.x) * 73856093u ^
                                    static_cast<std::uint32_t>(k.y) * 19349669u ^
                                    static_cast<std::uint32_t>(k.z) * 83492791u);
  }
};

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
