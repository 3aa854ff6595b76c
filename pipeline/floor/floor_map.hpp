#pragma once
// 2D maps on the floor plane from a textured grid: the navigation map (occupied / free / unknown
// from a height band above the floor, plus the occupancy belief), a horizontal slice at one
// height, and a top-down view (topmost voxel's height and color per cell).
#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <vector>

#include "formats/color_cloud.hpp"
#include "formats/grid2d.hpp"
#include "formats/status.hpp"
#include "pipeline/floor/floor_plane.hpp"
#include "pipeline/grid/frozen_grid.hpp"

namespace texgrid::pipeline {

struct FloorConfig {
  std::optional<double> floor_z;     ///< [m] world z of the floor surface; empty = estimate_floor
  double z_min = 0.05;               ///< [m] above the floor: bottom of the obstacle band
  double z_max = 0.5;                ///< [m] above the floor: top of the band (the robot's height)
  std::optional<double> resolution;  ///< [m/cell] of the 2D maps; empty = the grid's
  std::optional<double> slice_z;     ///< [m] above the floor: also make the horizontal slice there
  double view_z_max = 2.0;           ///< [m] above the floor: voxels higher up (ceilings) are left out of the top view
  std::size_t min_free_voxels = 1;   ///< a cell is free when no band voxel is occupied and this many were seen free
  double spill_sigmas = 2.0;         ///< thin_range_spill: binomial test of a front cell's points against an even split; < 0 = off
  double close_gap_m = 0.2;          ///< [m] close_occupied_gaps: holes in walls up to this wide (narrower than any robot) are closed; 0 = off
  double fill_free_gap_m = 0.1;      ///< [m] fill_free_gaps: unknown streaks up to this wide between free cells become free; 0 = off
  FloorRansacConfig ransac;
  LocalFloorConfig local_floor;      ///< per-tile floor height (the band starts z_min above it); max_rise_m = 0: off
};

/// Top-down view: per cell, the topmost occupied voxel up to view_z_max (Grid2D's cell layout).
struct TopView {
  std::vector<float> top_z;          ///< [m] world z of the voxel's top face; NaN = no voxel in the column
  std::vector<formats::Rgb> color;   ///< its mean color (valid where has_color)
  std::vector<std::uint8_t> has_color;  ///< 1 when top_z is set and the voxel had colored points
};

struct FloorStats {
  std::size_t occupied_cells = 0, free_cells = 0, unknown_cells = 0;
  std::size_t band_voxels = 0;  ///< occupied + free voxels inside the band
  std::size_t spill_cells = 0, closed_cells = 0, filled_free_cells = 0;  ///< what floor_refine.hpp's steps changed
  std::size_t raised_floor_tiles = 0;  ///< tiles whose local floor lies above floor_z
};

struct FloorMaps {
  double floor_z = 0.0;                 ///< [m] floor surface height used
  std::optional<FloorPlane> plane;      ///< when the floor was estimated
  double band_min_z = 0.0, band_max_z = 0.0;  ///< [m] world z of the band
  formats::Grid2D occupancy;            ///< trinary cells + occupancy_probability (max over band voxels)
  std::optional<formats::Grid2D> slice; ///< when slice_z was asked for
  double slice_world_z = 0.0;           ///< [m] world z of the slice
  TopView top;                          ///< same width/height/origin as `occupancy`
  FloorStats stats;
};

/// Builds every 2D map. Errors: kUsage for an inconsistent config (z_max <= z_min, resolution
/// <= 0), kStageFailed for an empty grid or when no floor is found.
Result<FloorMaps> make_floor_maps(const FrozenGrid& grid, const FloorConfig& config = {});

}  // namespace texgrid::pipeline
