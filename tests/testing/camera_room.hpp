#pragma once
// A synthetic textured voxel room for the camera tests: a 2 x 2 x 1 m box (5 cm voxels, keys
// [0, 40) x [0, 40) x [0, 20)) with random per-voxel colors, a table slab whose top was observed
// and whose underside never was, and a window-sized hole in the +x wall that opens onto unknown space.
// camera_room_patchwork_floor(): the same room with its floor split into two voxel layers.
#include <Eigen/Geometry>
#include <random>

#include "formats/pose.hpp"
#include "render/voxel_scene.hpp"

namespace texgrid::test {

inline constexpr double kRoomRes = 0.05;
inline constexpr int kTableZ = 8;  ///< table slab at z in [0.40, 0.45) m, x and y in [0.70, 1.30) m

inline bool in_table(int x, int y, int z) { return z == kTableZ && x >= 14 && x < 26 && y >= 14 && y < 26; }
inline bool in_hole(int x, int y, int z) { return x == 39 && y >= 16 && y < 24 && z >= 4 && z < 12; }

inline render::VoxelSceneInput camera_room() {
  render::VoxelSceneInput in;
  in.resolution = kRoomRes;
  in.free_dilation_voxels = 0;  // the room's free space has no gaps
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> color(20, 235);
  for (int z = 0; z < 20; ++z) {
    for (int y = 0; y < 40; ++y) {
      for (int x = 0; x < 40; ++x) {
        const bool shell = x == 0 || x == 39 || y == 0 || y == 39 || z == 0 || z == 19;
        if (in_hole(x, y, z)) continue;  // unknown: neither free nor occupied
        if (shell || in_table(x, y, z)) {
          render::SceneVoxel v;
          v.key = {x, y, z};
          v.rgb = {std::uint8_t(color(rng)), std::uint8_t(color(rng)), std::uint8_t(color(rng))};
          v.has_color = true;
          v.face_mask = in_table(x, y, z) ? std::uint8_t(0x3f & ~render::face_bit(2, false)) : std::uint8_t(0x3f);
          in.occupied.push_back(v);
        } else {
          in.free.push_back({x, y, z});
        }
      }
    }
  }
  return in;
}

/// The room with a floor of two layers, as range noise splits a floor that lies on the voxel
/// boundary z = 0: the inner floor columns x = 2, 3, 6, 7, ... one voxel lower (z = -1), the
/// voxels they left at z = 0 free.
inline render::VoxelSceneInput camera_room_patchwork_floor() {
  render::VoxelSceneInput in = camera_room();
  for (auto& v : in.occupied)
    if (v.key[2] == 0 && v.key[0] > 0 && v.key[0] < 39 && v.key[1] > 0 && v.key[1] < 39 && (v.key[0] / 2) % 2 == 1) v.key[2] = -1;
  for (int y = 1; y < 39; ++y)
    for (int x = 1; x < 39; ++x)
      if ((x / 2) % 2 == 1) in.free.push_back({x, y, 0});
  return in;
}

/// A camera at `position` looking along `forward` (world), image x axis ~ `right`.
inline formats::Pose3 look(const Eigen::Vector3d& position, const Eigen::Vector3d& forward, const Eigen::Vector3d& right) {
  formats::Pose3 T = formats::Pose3::Identity();
  const Eigen::Vector3d z = forward.normalized(), x = right.normalized(), y = z.cross(x);
  T.linear().col(0) = x, T.linear().col(1) = y, T.linear().col(2) = z;
  T.translation() = position;
  return T;
}

}  // namespace texgrid::test
