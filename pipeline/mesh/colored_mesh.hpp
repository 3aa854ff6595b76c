#pragma once
// Meshes made from the occupied voxels of a textured grid, and the voxel sets they are made from.
// The meshers take in-memory voxel sets, never paths; mesh_io.hpp writes the result.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "formats/color_cloud.hpp"
#include "formats/voxel_key.hpp"

namespace texgrid::pipeline {

/// One occupied voxel: its integer key and its appearance (mean color of the points in it).
struct ColoredVoxel {
  formats::VoxelKey key;
  formats::Rgb color;
};

/// Occupied voxels on a regular lattice: voxel `key` covers the world box
/// [origin + key * resolution, origin + (key + 1) * resolution).
struct VoxelSet {
  double resolution = 0.05;                          ///< [m] voxel edge
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< [m] world min corner of key (0, 0, 0)
  std::vector<ColoredVoxel> voxels;                  ///< no duplicate keys

  Eigen::Vector3d center(const formats::VoxelKey& key) const {
    return origin + resolution * (Eigen::Vector3d(key.x, key.y, key.z) + Eigen::Vector3d::Constant(0.5));
  }
};

/// A triangle mesh in the world frame with optional per-vertex colors.
struct ColoredMesh {
  std::vector<Eigen::Vector3f> vertices;   ///< [m] world frame
  std::vector<formats::Rgb> colors;        ///< one per vertex, or empty (no color)
  std::vector<Eigen::Vector3i> triangles;  ///< vertex indices, counter-clockwise seen from outside

  std::size_t num_triangles() const { return triangles.size(); }
  bool has_colors() const { return !colors.empty(); }
  bool valid() const;  ///< colors empty or one per vertex; every index in range
};

/// Axis-aligned bounds of the mesh's vertices (empty when it has none).
formats::Bounds3 compute_bounds(const ColoredMesh& mesh);

/// Signed volume enclosed by the mesh (divergence theorem) [m^3]. Positive for a closed surface
/// wound counter-clockwise from outside; meaningful only for closed surfaces (T-junctions allowed).
double signed_volume(const ColoredMesh& mesh);

}  // namespace texgrid::pipeline
