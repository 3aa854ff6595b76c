#pragma once
// The one voxel vocabulary: integer voxel coordinates, their spatial hash and their packing into one
// integer. Voxel (x, y, z) of edge `size` spans [x, x + 1) * size along each axis. Modelled on
// small_gicp's vector3i_hash.hpp (Teschner et al. 2003 hash primes).
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <compare>
#include <cstddef>
#include <cstdint>

namespace texgrid::formats {

struct VoxelKey {
  std::int32_t x = 0, y = 0, z = 0;
  friend bool operator==(const VoxelKey&, const VoxelKey&) = default;
  friend auto operator<=>(const VoxelKey&, const VoxelKey&) = default;  ///< lexicographic (x, y, z)
  std::int32_t operator[](int axis) const { return axis == 0 ? x : (axis == 1 ? y : z); }
  std::int32_t& operator[](int axis) { return axis == 0 ? x : (axis == 1 ? y : z); }
};

/// The spatial hash of voxel coordinates (Teschner et al. 2003: XOR of coordinate x large prime).
constexpr std::size_t voxel_hash(std::int32_t x, std::int32_t y, std::int32_t z) {
  return static_cast<std::size_t>(static_cast<std::uint32_t>(x) * 73856093u ^ static_cast<std::uint32_t>(y) * 19349669u ^
                                  static_cast<std::uint32_t>(z) * 83492791u);
}

/// For unordered containers of any of the three spellings of a voxel's coordinates.
struct VoxelKeyHash {
  std::size_t operator()(const VoxelKey& k) const { return voxel_hash(k.x, k.y, k.z); }
  std::size_t operator()(const Eigen::Vector3i& k) const { return voxel_hash(k.x(), k.y(), k.z()); }
  std::size_t operator()(const std::array<std::int32_t, 3>& k) const { return voxel_hash(k[0], k[1], k[2]); }
};

/// floor(v / size): the voxel coordinate of v along one axis (wide, so that no cast overflows).
inline std::int64_t voxel_coordinate(double v, double size) { return static_cast<std::int64_t>(std::floor(v / size)); }

/// The voxel of edge `size` holding p.
inline VoxelKey voxel_key_of(const Eigen::Vector3d& p, double size) {
  return {static_cast<std::int32_t>(std::floor(p.x() / size)), static_cast<std::int32_t>(std::floor(p.y() / size)),
          static_cast<std::int32_t>(std::floor(p.z() / size))};
}

/// True when every coordinate lies in [-2^(bits-1), 2^(bits-1)): pack_voxel_key keeps them apart.
constexpr bool voxel_key_fits(std::int64_t x, std::int64_t y, std::int64_t z, int bits = 21) {
  const std::int64_t half = std::int64_t{1} << (bits - 1);
  return -half <= x && x < half && -half <= y && y < half && -half <= z && z < half;
}

/// Three coordinates in one integer, `bits` per axis (3 * bits <= 64), x in the highest bits, each
/// offset by 2^(bits-1) so negative coordinates pack and packed keys order like (x, y, z).
/// Coordinates outside voxel_key_fits wrap onto others (21 bits: +-2^20 voxels, 52 km at 5 cm).
constexpr std::uint64_t pack_voxel_key(std::int64_t x, std::int64_t y, std::int64_t z, int bits = 21) {
  const std::int64_t half = std::int64_t{1} << (bits - 1);
  const std::uint64_t mask = (std::uint64_t{1} << bits) - 1;
  const auto u = [&](std::int64_t v) { return static_cast<std::uint64_t>(v + half) & mask; };
  return (u(x) << (2 * bits)) | (u(y) << bits) | u(z);
}
inline std::uint64_t pack_voxel_key(const VoxelKey& k, int bits = 21) { return pack_voxel_key(k.x, k.y, k.z, bits); }

}  // namespace texgrid::formats
