// The dense top view of floor_color.png: the empty columns a scanner's rings leave on the floor are
// filled from the floor beside them, never from furniture, never past the edge of what was scanned.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pipeline/floor/top_view_fill.hpp"

namespace texgrid {
namespace {

constexpr int kW = 40, kH = 30;
constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

std::size_t at(int ix, int iy) { return static_cast<std::size_t>(iy) * kW + ix; }

/// A 30 x 20 cell room (x 5..34, y 5..24) seen free, the rest never seen; floor at z = 0 in a
/// colour that varies along x, a table top (z = 0.8, red) at x 20..24, y 10..14, and a wall
/// column (occupied, no top voxel) at x 12, y 8. Every third row of the floor is empty (the rings).
struct StripedRoom {
  formats::Grid2D occupancy;
  pipeline::TopView top;
  std::size_t striped = 0;  ///< empty floor cells inside the room

  static bool in_room(int ix, int iy) { return ix >= 5 && ix < 35 && iy >= 5 && iy < 25; }
  static bool table(int ix, int iy) { return ix >= 20 && ix < 25 && iy >= 10 && iy < 15; }
  static std::uint8_t floor_grey(int ix) { return static_cast<std::uint8_t>(100 + 3 * ix); }

  StripedRoom() {
    occupancy.width = kW, occupancy.height = kH, occupancy.resolution = 0.05;
    occupancy.cells.assign(kW * kH, formats::Cell::kUnknown);
    top.top_z.assign(kW * kH, kNan);
    top.color.assign(kW * kH, {});
    top.has_color.assign(kW * kH, 0);
    for (int iy = 0; iy < kH; ++iy) {
      for (int ix = 0; ix < kW; ++ix) {
        if (!in_room(ix, iy)) continue;
        const std::size_t c = at(ix, iy);
        occupancy.cells[c] = formats::Cell::kFree;
        if (table(ix, iy)) {
          top.top_z[c] = 0.8f, top.color[c] = {220, 20, 20}, top.has_color[c] = 1;
          occupancy.cells[c] = formats::Cell::kOccupied;
        } else if (iy % 3 == 0) {
          ++striped;
        } else {
          top.top_z[c] = 0.0f, top.color[c] = {floor_grey(ix), floor_grey(ix), floor_grey(ix)}, top.has_color[c] = 1;
        }
      }
    }
    occupancy.cells[at(12, 8)] = formats::Cell::kOccupied;  // not a ring row: already has its floor voxel
    occupancy.cells[at(12, 9)] = formats::Cell::kOccupied;  // a ring row: a wall cell, left empty
    --striped;
  }
};

TEST(TopViewFill, FillsTheRingsFromTheFloorBesideThem) {
  const StripedRoom room;
  ASSERT_GT(room.striped, 150u);
  std::size_t filled = 0;
  const pipeline::TopView dense = pipeline::fill_top_view_gaps(room.top, room.occupancy, {}, &filled);
  EXPECT_EQ(filled, room.striped);
  for (int iy = 5; iy < 25; ++iy) {
    for (int ix = 5; ix < 35; ++ix) {
      const std::size_t c = at(ix, iy);
      if (StripedRoom::table(ix, iy) || (ix == 12 && iy == 9)) continue;
      ASSERT_FALSE(std::isnan(dense.top_z[c])) << ix << "," << iy;
      EXPECT_FLOAT_EQ(dense.top_z[c], 0.0f) << ix << "," << iy << ": the floor, not the table beside it";
      ASSERT_TRUE(dense.has_color[c]);
      // the floor's colour near the cell, never the table's red
      EXPECT_NEAR(dense.color[c].r, StripedRoom::floor_grey(ix), 4) << ix << "," << iy;
      EXPECT_EQ(dense.color[c].r, dense.color[c].g) << ix << "," << iy;
    }
  }
}

TEST(TopViewFill, KeepsWallsTheTableAndTheUnscannedOutside) {
  const StripedRoom room;
  const pipeline::TopView dense = pipeline::fill_top_view_gaps(room.top, room.occupancy);
  EXPECT_TRUE(std::isnan(dense.top_z[at(12, 9)])) << "an occupied cell is a wall, not a gap";
  EXPECT_FLOAT_EQ(dense.top_z[at(22, 12)], 0.8f);
  EXPECT_EQ(dense.color[at(22, 12)].r, 220);
  // never seen and outside the room's straight edges: left empty (no growth past the scan)
  for (int iy = 0; iy < kH; ++iy) {
    for (int ix = 0; ix < kW; ++ix) {
      if (!StripedRoom::in_room(ix, iy)) {
        EXPECT_TRUE(std::isnan(dense.top_z[at(ix, iy)])) << ix << "," << iy;
      }
    }
  }
}

TEST(TopViewFill, FillsOnlyGapsNarrowerThanItsLimit) {
  StripedRoom room;
  // an 8 x 18 cell hole in the floor (a region nobody saw, not a ring)
  for (int iy = 6; iy < 24; ++iy)
    for (int ix = 26; ix < 34; ++ix) room.top.top_z[at(ix, iy)] = kNan, room.occupancy.cells[at(ix, iy)] = formats::Cell::kUnknown;
  pipeline::TopFillConfig config;
  config.max_gap_cells = 2;
  const pipeline::TopView dense = pipeline::fill_top_view_gaps(room.top, room.occupancy, config);
  EXPECT_TRUE(std::isnan(dense.top_z[at(30, 15)])) << "the middle of a wide unseen hole stays empty";
  EXPECT_FALSE(std::isnan(dense.top_z[at(10, 12)])) << "a ring row is still filled";
}

TEST(TopViewFill, FillsOneCellPitsInATableTopButNotTheFloorBesideIt) {
  StripedRoom room;
  room.top.top_z[at(22, 11)] = 0.0f, room.top.color[at(22, 11)] = {30, 30, 30};  // the floor seen through
  const pipeline::TopView dense = pipeline::fill_top_view_gaps(room.top, room.occupancy);
  EXPECT_FLOAT_EQ(dense.top_z[at(22, 11)], 0.8f);
  EXPECT_EQ(dense.color[at(22, 11)].r, 220);
  // a floor cell at the table's edge has at most five table neighbours: it stays the floor
  EXPECT_FLOAT_EQ(dense.top_z[at(19, 11)], 0.0f);
  EXPECT_FLOAT_EQ(dense.top_z[at(25, 13)], 0.0f);
}

}  // namespace
}  // namespace texgrid
