#pragma once
// The storeys of a building in a textured grid: floor slabs are the heights where a large area of
// occupied voxels has observed free space right above it (a floor, not a ceiling or a slab's
// unseen inside), taken as peaks of that area over height at least a storey apart.
#include <cstddef>
#include <vector>

#include "pipeline/grid/frozen_grid.hpp"

namespace texgrid::pipeline {

struct StoreyConfig {
  double min_area_fraction = 0.3;  ///< a storey's floor holds this fraction of the largest floor's area ...
  double min_area_m2 = 4.0;        ///< [m^2] ... and at least this much
  double min_separation_m = 2.0;   ///< [m] floors closer than this are one storey (tables, steps, raised floors)
};

struct StoreyFloor {
  double floor_z = 0.0;  ///< [m] world z of the floor surface (top face of its voxels, area-weighted)
  double area_m2 = 0.0;  ///< [m^2] floor-top voxels of the peak and its two neighbouring layers
};

/// Per voxel layer (key z from `first_layer`), the occupied voxels with a free voxel right above.
struct FloorTopProfile {
  int first_layer = 0;
  std::vector<std::size_t> voxels;
};
FloorTopProfile floor_top_profile(const FrozenGrid& grid);

/// The storeys bottom up (one for a single floor; none for an empty grid). A layer is a peak when
/// its three-layer area is the largest within min_separation_m above and below (ties: the lowest).
std::vector<StoreyFloor> find_storeys(const FrozenGrid& grid, const StoreyConfig& config = {});

}  // namespace texgrid::pipeline
