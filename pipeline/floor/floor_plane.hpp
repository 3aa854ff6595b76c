#pragma once
// Where the floor is: a RANSAC plane through the occupied voxel centres of the lowest large
// horizontal surface of the map.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>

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

/// Finds the floor: the lowest voxel layer that is "large" (see config) and the layers next to it
/// are the candidates; RANSAC with plane hypotheses through three candidate centres, tilt-limited;
/// the best plane is refit by least squares. kStageFailed when the grid has no occupied voxels or
/// no horizontal plane is found. Deterministic for a given seed.
Result<FloorPlane> estimate_floor(const FrozenGrid& grid, const FloorRansacConfig& config = {});

}  // namespace texgrid::pipeline
