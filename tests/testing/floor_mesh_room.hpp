#pragma once
// A synthetic closed box room for the floor and mesh tests, in voxel keys at 5 cm:
// interior x [0, 60) y [0, 50) z [0, 48) (3 m x 2.5 m x 2.4 m) inside a one-voxel shell (floor = layer
// z -1, so the floor surface is at z = 0), a table (top layer 14 = 0.70..0.75 m on four one-voxel
// legs) and a crate (0.3 m high). Free space is every interior voxel except the space under the
// table top, which a scanner above it never sees (unknown).
#include <Eigen/Core>
#include <vector>

#include "pipeline/grid/frozen_grid.hpp"

namespace texgrid::test {

/// Given voxel by voxel (unlike the scanned AnalyticBoxRoom of grid_scenes.hpp).
struct FurnishedVoxelRoom {
  static constexpr double kResolution = 0.05;
  static constexpr int kNx = 60, kNy = 50, kNz = 48;
  static constexpr int kTableX0 = 20, kTableX1 = 36, kTableY0 = 15, kTableY1 = 27, kTableTopZ = 14;
  static constexpr int kCrateX0 = 45, kCrateX1 = 51, kCrateY0 = 35, kCrateY1 = 41, kCrateTopZ = 6;  // z [0, 6)

  static constexpr formats::Rgb kFloor{150, 120, 90}, kWallX{200, 200, 180}, kWallY{180, 200, 220},
      kTable{180, 40, 30}, kCrate{40, 90, 200};

  static bool shell(int x, int y, int z) {
    const bool inside_box = x >= -1 && x <= kNx && y >= -1 && y <= kNy && z >= -1 && z <= kNz;
    const bool interior = x >= 0 && x < kNx && y >= 0 && y < kNy && z >= 0 && z < kNz;
    return inside_box && !interior;
  }
  static bool leg_column(int x, int y) {
    return (x == kTableX0 || x == kTableX1 - 1) && (y == kTableY0 || y == kTableY1 - 1);
  }
  static bool under_table(int x, int y) { return x >= kTableX0 && x < kTableX1 && y >= kTableY0 && y < kTableY1; }
  static bool crate_column(int x, int y) { return x >= kCrateX0 && x < kCrateX1 && y >= kCrateY0 && y < kCrateY1; }

  /// Color of an occupied voxel; nullopt = not occupied. The ceiling is occupied but never colored.
  static std::optional<std::optional<formats::Rgb>> voxel(int x, int y, int z) {
    if (shell(x, y, z)) {
      if (z == kNz) return std::optional<formats::Rgb>{};
      if (z == -1) return std::optional<formats::Rgb>{kFloor};
      return std::optional<formats::Rgb>{(x == -1 || x == kNx) ? kWallX : kWallY};
    }
    if (z == kTableTopZ && under_table(x, y)) return std::optional<formats::Rgb>{kTable};
    if (z >= 0 && z < kTableTopZ && leg_column(x, y)) return std::optional<formats::Rgb>{kTable};
    if (z >= 0 && z < kCrateTopZ && crate_column(x, y)) return std::optional<formats::Rgb>{kCrate};
    return std::nullopt;
  }

  /// The true floor plan in the band 0.05..0.5 m for column (x, y) in [-1, kNx] x [-1, kNy]:
  /// walls, legs and the crate are occupied, the rest of the interior is free.
  static bool truly_occupied(int x, int y) {
    return x == -1 || x == kNx || y == -1 || y == kNy || leg_column(x, y) || crate_column(x, y);
  }

  static pipeline::FrozenGrid frozen_grid() {
    std::vector<pipeline::OccupiedVoxel> occupied;
    std::vector<pipeline::FreeVoxel> free;
    for (int x = -1; x <= kNx; ++x) {
      for (int y = -1; y <= kNy; ++y) {
        for (int z = -1; z <= kNz; ++z) {
          const auto v = voxel(x, y, z);
          if (v) {
            pipeline::OccupiedVoxel o;
            o.key = {x, y, z};
            o.log_odds = 2.0f;
            o.texture.face_mask = pipeline::kAllFaces;
            if (*v) {
              const formats::Rgb c = **v;
              o.texture.color_count = 4;
              o.texture.color_sum = {4u * c.r, 4u * c.g, 4u * c.b};
            }
            occupied.push_back(o);
          } else if (!(under_table(x, y) && z < kTableTopZ)) {
            free.push_back({{x, y, z}, -2.0f});
          }
        }
      }
    }
    return pipeline::FrozenGrid(kResolution, std::move(occupied), std::move(free));
  }
};

}  // namespace texgrid::test
