#pragma once
// The top view for pictures, dense: a terrestrial scanner's beams reach the floor far from the
// station in rings a few cells apart, so the topmost-voxel view is striped with empty columns, and a
// table top it misses a voxel of shows the floor below as a pit. A gap cell takes the lowest surface
// among its neighbours (the floor the beams skipped), a one-cell pit the surface around it, each with
// the mean color of the neighbours on that surface. floor_height.png and the navigation maps keep the voxels.
#include "formats/grid2d.hpp"
#include "pipeline/floor/floor_map.hpp"

namespace texgrid::pipeline {

struct TopFillConfig {
  int max_gap_cells = 4;      ///< fills gaps up to about twice this wide (one ring of cells per pass)
  int min_known_free = 3;     ///< a cell the band saw free (beams crossed its column): known neighbours needed
  int min_known_unknown = 5;  ///< a cell the band never saw: known neighbours needed (inside gaps, not past edges)
  int min_higher_around_pit = 7;  ///< a one-cell pit: neighbours (of 8) higher than it ...
  double pit_depth_voxels = 2.0;  ///< ... by more than this many voxels
};

/// `top` with its gaps filled (`occupancy` is the navigation map of the same frame). Cells that stay
/// empty are outside what was scanned. `filled` (optional) counts the cells filled.
TopView fill_top_view_gaps(const TopView& top, const formats::Grid2D& occupancy, const TopFillConfig& config = {},
                           std::size_t* filled = nullptr);

}  // namespace texgrid::pipeline
