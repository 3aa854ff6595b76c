// The floor map's defences against what registration and voxelization do to a floor plan: a local
// floor height per tile (a scan registered 8 cm high puts its floor into the obstacle band), and
// the 2D clean-up steps (range-noise spill, holes in walls, streaks between rays).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "pipeline/floor/floor_map.hpp"
#include "pipeline/floor/floor_refine.hpp"

namespace texgrid {
namespace {
using formats::Cell;

/// A 6 m x 6 m floor at z = 0 (layer -1) with free space above it. In the half x >= 3 m a second
/// scan, registered 8 cm too high, saw the floor again in layer 1 (every third voxel missing, as
/// its rings thin out); a 0.4 m crate stands in that half (x, y 4.0..4.4 m).
pipeline::FrozenGrid leaking_floor() {
  std::vector<pipeline::OccupiedVoxel> occupied;
  std::vector<pipeline::FreeVoxel> free;
  const auto crate = [](int x, int y) { return x >= 80 && x < 88 && y >= 80 && y < 88; };
  for (int x = 0; x < 120; ++x) {
    for (int y = 0; y < 120; ++y) {
      pipeline::OccupiedVoxel floor;
      floor.key = {x, y, -1}, floor.log_odds = 2.0f, floor.texture.color_count = 4;
      occupied.push_back(floor);
      const bool leak = x >= 60 && (x + y) % 3 != 0 && !crate(x, y);
      if (leak) {
        floor.key.z = 1;
        occupied.push_back(floor);
      }
      for (int z = 0; z < 12; ++z) {
        if (crate(x, y) && z < 8) {
          occupied.push_back({{x, y, z}, 2.0f, {{}, 4, 0}, {}});
        } else if (!(leak && z == 1)) {
          free.push_back({{x, y, z}, -2.0f});
        }
      }
    }
  }
  return pipeline::FrozenGrid(0.05, std::move(occupied), std::move(free));
}

TEST(LocalFloor, RaisedFloorOfAMisregisteredScanStaysOutOfTheBand) {
  const pipeline::FrozenGrid grid = leaking_floor();
  pipeline::FloorConfig global;
  global.local_floor.max_rise_m = 0.0;
  const auto leaking = pipeline::make_floor_maps(grid, global);
  const auto local = pipeline::make_floor_maps(grid);
  ASSERT_TRUE(leaking && local);
  EXPECT_NEAR(local->floor_z, 0.0, 1e-6);
  const auto count = [](const formats::Grid2D& g, int x0, int x1, Cell kind) {
    std::size_t n = 0;
    for (int iy = 0; iy < g.height; ++iy) {
      for (int ix = x0; ix < x1; ++ix) n += g.at(ix, iy) == kind;
    }
    return n;
  };
  // One floor height for the map: the raised floor fills the band (the demo's rings).
  EXPECT_GT(count(leaking->occupancy, 60, 120, Cell::kOccupied), 5000u);
  // Per tile: the right half's floor is found 0.1 m up; only the crate is left there.
  EXPECT_EQ(local->stats.raised_floor_tiles, 18u);  // 1 m tiles: x 3..6 m by y 0..6 m
  EXPECT_EQ(count(local->occupancy, 60, 120, Cell::kOccupied), 64u);
  EXPECT_EQ(local->occupancy.at(84, 84), Cell::kOccupied);
  EXPECT_EQ(local->occupancy.at(100, 30), Cell::kFree);
  EXPECT_EQ(count(local->occupancy, 0, 60, Cell::kFree), 60u * 120u);  // the left half is untouched
}

formats::Grid2D grid_of(const std::vector<std::string>& rows) {  // rows[0] = top; '#' '.' '?'
  formats::Grid2D g;
  g.height = static_cast<int>(rows.size()), g.width = static_cast<int>(rows[0].size());
  g.cells.resize(static_cast<std::size_t>(g.width) * g.height);
  for (int r = 0; r < g.height; ++r) {
    for (int ix = 0; ix < g.width; ++ix) {
      const char c = rows[r][ix];
      g.at(ix, g.height - 1 - r) = c == '#' ? Cell::kOccupied : c == '.' ? Cell::kFree : Cell::kUnknown;
    }
  }
  return g;
}

TEST(FloorRefine, SpillInFrontOfAFaceIsFreedByTheBinomialTest) {
  // Row: free, V (spill), W (face), unknown inside the solid.
  formats::Grid2D g = grid_of({"..##??", "..##??", "..##.."});
  std::vector<std::uint32_t> points(g.cells.size(), 0);
  const auto at = [&](int ix, int iy) -> std::uint32_t& { return points[static_cast<std::size_t>(iy) * g.width + ix]; };
  at(2, 2) = 48, at(3, 2) = 52;  // an even split: spill
  at(2, 1) = 90, at(3, 1) = 10;  // the face lies in V: kept
  at(2, 0) = 40, at(3, 0) = 60;  // behind W is free: a thin object, kept
  const auto freed = pipeline::thin_range_spill(g, points, 2.0);
  EXPECT_EQ(g.at(2, 2), Cell::kFree);
  EXPECT_EQ(g.at(2, 1), Cell::kOccupied);
  EXPECT_EQ(g.at(2, 0), Cell::kOccupied);
  EXPECT_EQ(g.at(3, 2), Cell::kOccupied);
  EXPECT_EQ(std::count(freed.begin(), freed.end(), 1), 1);
  formats::Grid2D off = grid_of({"..##??"});
  const auto none = pipeline::thin_range_spill(off, {0, 0, 50, 50, 0, 0}, -1.0);
  EXPECT_EQ(std::count(none.begin(), none.end(), 1), 0);
  EXPECT_EQ(off.at(2, 0), Cell::kOccupied);
}

TEST(FloorRefine, WallHolesCloseAndStreaksFill) {
  formats::Grid2D walls = grid_of({"#.#??#...#", "..........", ".?.??.???."});
  EXPECT_EQ(pipeline::close_occupied_gaps(walls, 2, {}), 3u);  // "#.#" and "#??#"; "#...#" is too wide
  EXPECT_EQ(walls.at(1, 2), Cell::kOccupied);
  EXPECT_EQ(walls.at(3, 2), Cell::kOccupied);
  EXPECT_EQ(walls.at(7, 2), Cell::kFree);
  std::vector<std::uint8_t> keep(walls.cells.size(), 0);
  formats::Grid2D kept = grid_of({"#.#"});
  keep[1] = 1;
  EXPECT_EQ(pipeline::close_occupied_gaps(kept, 2, keep), 0u);
  EXPECT_EQ(pipeline::fill_free_gaps(walls, 2), 3u);  // ".?." and ".??."; ".???." is too wide
  EXPECT_EQ(walls.at(1, 0), Cell::kFree);
  EXPECT_EQ(walls.at(6, 0), Cell::kUnknown);
  EXPECT_EQ(pipeline::close_occupied_gaps(walls, 0, {}), 0u);
  EXPECT_EQ(pipeline::fill_free_gaps(walls, 0), 0u);
}

}  // namespace
}  // namespace texgrid
