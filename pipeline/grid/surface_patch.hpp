#pragma once
// A voxel's surface fitted to its points pooled with its neighbours' (voxel_surface.hpp): more
// points give a less noisy normal where a voxel holds few, while the plane still runs through the
// voxel's own mean.
#include <cstddef>
#include <optional>
#include <span>

#include "pipeline/grid/frozen_grid.hpp"
#include "pipeline/grid/voxel_surface.hpp"

namespace texgrid::pipeline {

/// A neighbour's moments for fit_pooled_surface: its key and its sums.
struct NeighbourSurface {
  VoxelKey key;
  const VoxelSurface* surface = nullptr;
};

/// fit_surface with the neighbours' points pooled into the covariance: the plane through the
/// voxel's own mean, across the smallest eigenvector of the pooled covariance; nullopt when the
/// voxel has no point, the pool fewer than `min_points`, or the pool does not span a plane.
std::optional<SurfacePatch> fit_pooled_surface(const VoxelSurface& surface, const VoxelKey& key, double resolution,
                                               std::uint8_t face_mask, std::uint32_t min_points,
                                               std::span<const NeighbourSurface> neighbours);

/// The surface inside grid.occupied()[i], its normal fitted with its 26 occupied neighbours' points.
std::optional<SurfacePatch> surface_patch(const FrozenGrid& grid, std::size_t i);

}  // namespace texgrid::pipeline
