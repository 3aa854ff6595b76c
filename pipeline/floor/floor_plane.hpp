#pragma once
// Where the floor is: a RANSAC plane through the occupied voxel centres of the lowest large
// horizontal surface of the map.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "formats/status.hpp"
#include "pipeline/grid/frozen_grid.hpp"

namespace texgrid::pipeline {

struct FloorRansacConfig {
  double min_layer_fraction = 0.25;  ///< a voxel layer is a candidate floor when it holds this fraction of the fullest layer
  std::size_t min_layer_voxels = 30; ///< ... and at least this many voxels
  int iterations = 200;              ///< RANSAC hypotheses
  double inlier_voxels = 0.75;       ///< [voxels] point-plane distance of an inlier (< 1: one layer of a flat floor)
  double max_tilt_deg = 5.0;         ///< [deg] planes tilted more than this from horizontal are rejected
  std::uint64_t seed = 1;            ///< RANSAC sampling seed
};

struct FloorPlane {
  double z = 0.0;  ///< [m] floor surface height: mean inlier voxel centre + half a voxel (top of the floor voxels)
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< least-squares plane normal of the inliers, z > 0
  double tilt_deg = 0.0;     ///< [deg] angle between normal and +z
  std::size_t inliers = 0;   ///< voxel centres within inlier distance of the plane
  std::size_t candidates = 0;  ///< voxel centres of the candidate layers
};

/// Where the floor lies in each tile of the map when it is not one plane: scans registered a few
/// centimetres apart in height, or tilted, put their floors at different heights, and a floor
/// above the global estimate then fills the obstacle band ("floor leak").
struct LocalFloorConfig {
  double max_rise_m = 0.15;  ///< [m] a tile's floor may lie this far above the global floor; 0 = off
  double tile_m = 1.0;       ///< [m] tile edge
  double dense_share = 0.3;  ///< a layer is floor when it holds this share of the tile's fullest candidate layer ...
  std::size_t min_voxels = 8;  ///< ... and at least this many top voxels
};

/// Floor surface height per tile (x fastest), never below the global `floor_z`.
struct LocalFloor {
  Eigen::Vector2i first_tile = Eigen::Vector2i::Zero();  ///< tile index of tiles[0] (tile = floor(key / tile voxels))
  int width = 0, height = 0, tile_voxels = 1;
  std::vector<float> surface_z;  ///< [m] world z of the floor surface per tile
  std::size_t raised_tiles = 0;  ///< tiles whose floor lies above floor_z
  double surface_at(const VoxelKey& key) const;  ///< of the tile holding the voxel column; inside the tiles
};

/// Per tile, the candidate layers are those from two voxels below `floor_z` to `max_rise_m`
/// above it; their "top" voxels (nothing occupied right above) are counted, and the highest layer
/// holding a dense share is the tile's floor. Its surface is that layer's top, or its bottom when
/// the layer below is dense too (a surface on a voxel boundary fills both). Deterministic.
LocalFloor estimate_local_floor(const FrozenGrid& grid, double floor_z, const LocalFloorConfig& config = {});

/// Finds the floor: the lowest voxel layer that is "large" (see config) and the layers next to it
/// are the candidates; RANSAC with plane hypotheses through three candidate centres, tilt-limited;
/// the best plane is refit by least squares. kStageFailed when the grid has no occupied voxels or
/// no horizontal plane is found. Deterministic for a given seed.
Result<FloorPlane> estimate_floor(const FrozenGrid& grid, const FloorRansacConfig& config = {});

}  // namespace texgrid::pipeline
