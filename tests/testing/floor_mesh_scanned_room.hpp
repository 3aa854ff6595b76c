#pragma once
// A furnished box room scanned by panoramic scanners through the real TexturedGrid (ray casting
// against axis-aligned boxes): the floor/mesh CLI test and the benchmark build their MAPDIR from it.
// Surfaces sit a quarter voxel off the 5 cm lattice, so each wall falls into one voxel column.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "testing/panoramic_scan.hpp"
#include "formats/color_cloud.hpp"
#include "formats/pose.hpp"

namespace texgrid::test {

struct Box {
  Eigen::Vector3d min, max;
  formats::Rgb color;
  bool contains_xy(double x, double y) const { return x >= min.x() && x <= max.x() && y >= min.y() && y <= max.y(); }
};

struct ScannedRoom {
  Eigen::Vector3d interior_min{0.0125, 0.0125, 0.0125}, interior_max{3.0125, 2.5125, 2.4125};
  std::vector<Box> obstacles;  ///< solid boxes inside the room

  /// A 3 m x 2.5 m bay holds a table (top 0.70..0.75 m above the floor, four 5 cm legs) and a
  /// 0.3 m crate; `repeat_x` x `repeat_y` bays make one bigger room.
  explicit ScannedRoom(int repeat_x = 1, int repeat_y = 1) {
    interior_max.x() = interior_min.x() + 3.0 * repeat_x;
    interior_max.y() = interior_min.y() + 2.5 * repeat_y;
    const formats::Rgb table{180, 40, 30}, crate{40, 90, 200};
    for (int i = 0; i < repeat_x; ++i) {
      for (int j = 0; j < repeat_y; ++j) {
        const Eigen::Vector3d o(3.0 * i, 2.5 * j, 0.0), f = interior_min;  // f: floor corner
        const auto add = [&](Eigen::Vector3d lo, Eigen::Vector3d hi, formats::Rgb c) {
          obstacles.push_back({f + o + lo, f + o + hi, c});
        };
        add({1.0, 0.75, 0.70}, {1.8, 1.35, 0.75}, table);
        for (const double x : {1.0, 1.75}) {
          for (const double y : {0.75, 1.30}) add({x, y, 0.0}, {x + 0.05, y + 0.05, 0.70}, table);
        }
        add({2.25, 1.75, 0.0}, {2.55, 2.05, 0.30}, crate);
      }
    }
  }

  /// Distance and color where the ray from `origin` along unit `dir` first meets a surface.
  std::pair<double, formats::Rgb> cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) const {
    double best = std::numeric_limits<double>::infinity();
    int axis = 2;
    for (int a = 0; a < 3; ++a) {  // the room, from inside
      if (dir[a] == 0.0) continue;
      const double t = ((dir[a] > 0.0 ? interior_max[a] : interior_min[a]) - origin[a]) / dir[a];
      if (t > 0.0 && t < best) best = t, axis = a;
    }
    formats::Rgb color = axis == 2 ? (dir.z() < 0 ? formats::Rgb{150, 120, 90} : formats::Rgb{230, 230, 230})
                                   : (axis == 0 ? formats::Rgb{200, 200, 180} : formats::Rgb{180, 200, 220});
    for (const Box& box : obstacles) {  // slab test, entry face only
      double t_in = 0.0, t_out = std::numeric_limits<double>::infinity();
      int entry_axis = -1;
      for (int a = 0; a < 3; ++a) {
        if (dir[a] == 0.0) {
          if (origin[a] < box.min[a] || origin[a] > box.max[a]) t_in = t_out + 1;
          continue;
        }
        double t0 = (box.min[a] - origin[a]) / dir[a], t1 = (box.max[a] - origin[a]) / dir[a];
        if (t0 > t1) std::swap(t0, t1);
        if (t0 > t_in) t_in = t0, entry_axis = a;
        t_out = std::min(t_out, t1);
      }
      if (entry_axis >= 0 && t_in <= t_out && t_in > 0.0 && t_in < best) best = t_in, color = box.color;
    }
    return {best, color};
  }

  /// Panoramic scan from `station` (sensor frame = world axes at the station), `n` directions.
  formats::ColorCloud scan(const Eigen::Vector3d& station, std::size_t n, double noise_m, std::uint64_t seed) const {
    return testing::panoramic_scan(station, n, noise_m, seed,
                                   [this](const Eigen::Vector3d& o, const Eigen::Vector3d& d) { return cast(o, d); });
  }

  /// Scanner stations at 1.5 m: one per 3 m x 2.5 m bay, both sides of its table.
  std::vector<Eigen::Vector3d> stations() const {
    std::vector<Eigen::Vector3d> s;
    for (double x = interior_min.x() + 0.5; x < interior_max.x(); x += 1.5) {
      for (double y = interior_min.y() + 0.4; y < interior_max.y(); y += 1.7) s.emplace_back(x, y, 1.5);
    }
    return s;
  }

  /// True floor plan in the band above the floor: occupied when the cell square touches a wall or
  /// an obstacle footprint, free when it is inside the room clear of obstacles; outside: neither.
  enum class Truth { kOutside, kFree, kOccupied };
  Truth truth(double x0, double y0, double cell) const {
    const double x1 = x0 + cell, y1 = y0 + cell;
    const bool touches_wall = (x0 <= interior_min.x() && interior_min.x() <= x1) || (x0 <= interior_max.x() && interior_max.x() <= x1) ||
                              (y0 <= interior_min.y() && interior_min.y() <= y1) || (y0 <= interior_max.y() && interior_max.y() <= y1);
    const bool inside = x0 >= interior_min.x() && x1 <= interior_max.x() && y0 >= interior_min.y() && y1 <= interior_max.y();
    if (!inside && !touches_wall) return Truth::kOutside;
    if (touches_wall) return Truth::kOccupied;
    for (const Box& b : obstacles) {
      const bool in_band = b.min.z() < interior_min.z() + 0.5 && b.max.z() > interior_min.z() + 0.05;
      if (in_band && x0 <= b.max.x() && x1 >= b.min.x() && y0 <= b.max.y() && y1 >= b.min.y()) return Truth::kOccupied;
    }
    return Truth::kFree;
  }
};

}  // namespace texgrid::test
