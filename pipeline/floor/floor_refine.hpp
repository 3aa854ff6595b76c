#pragma once
// Clean-up of the navigation map after the band projection (floor_map.cpp): three 2D steps that
// undo what voxelization and sparse rays do to a floor plan. Each works on the trinary cells only
// and is deterministic (decisions are taken on the input map, then applied).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "formats/grid2d.hpp"

namespace texgrid::pipeline {

/// Range-noise spill. A surface lying on or just behind a voxel boundary puts about half of its
/// noisy points (6 mm sigma is enough) into the voxel in front of it, so the map shows a two-cell
/// thick face. A cell V is spill, and becomes free, when along x or y: the cell in front of it is
/// free, the cell W behind it is occupied, the cell behind W is unknown (the unseen inside of a
/// solid: W is its face, not a thin object seen from both sides), and V's points are consistent
/// with an even split of the pair's n points (a surface on their common boundary): at most
/// n / 2 + `sigmas` * sqrt(n) / 2, the binomial test at `sigmas` standard deviations.
/// `points` = band points per cell (cells without points: no decision). Returns the cells freed
/// (as a mask, 1 = freed); sigmas < 0 frees nothing.
std::vector<std::uint8_t> thin_range_spill(formats::Grid2D& map, const std::vector<std::uint32_t>& points,
                                           double sigmas);

/// Holes in walls. Rays grazing a wall cross the wall's own voxels between two returns and mark
/// them free, and far from the scanner returns lie several cells apart. A run of at most
/// `max_gap` non-occupied cells along a row or a column between two occupied cells becomes
/// occupied, unless it holds a cell of `keep_free` (thin_range_spill's output, may be empty).
/// Returns the cells filled.
std::size_t close_occupied_gaps(formats::Grid2D& map, int max_gap, const std::vector<std::uint8_t>& keep_free);

/// Streaks between rays. Far from the scanner the free band voxels of neighbouring rays lie
/// cells apart. A run of at most `max_gap` unknown cells along a row or a column between two free
/// cells becomes free. Returns the cells filled.
std::size_t fill_free_gaps(formats::Grid2D& map, int max_gap);

}  // namespace texgrid::pipeline
