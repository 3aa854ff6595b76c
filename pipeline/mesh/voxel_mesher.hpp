#pragma once
// Two ways to turn occupied voxels into a surface:
//  - blocks: the exposed faces of the voxels (faces between two occupied voxels dropped), colored
//    per voxel, coplanar same-color faces merged into rectangles (greedy meshing);
//  - smooth: the zero level set of a signed distance field built from the voxels' topology
//    (OpenVDB topologyToLevelSet + volumeToMesh with adaptivity), vertex colors from the nearest
//    occupied voxel.
#include <cstddef>
#include <string>

#include "formats/status.hpp"
#include "pipeline/grid/frozen_grid.hpp"
#include "pipeline/mesh/colored_mesh.hpp"

namespace texgrid::pipeline {

struct BlockMeshConfig {
  bool greedy = true;  ///< merge coplanar same-color faces; false = one quad per exposed face
  int color_tolerance = 8;  ///< [0, 255] greedy: merge faces whose r, g, b each lie within this of the
                            ///< rectangle's first face (the rectangle gets their mean); 0 = exact match
};

struct SmoothMeshConfig {
  double adaptivity = 0.2;   ///< [0, 1] OpenVDB volumeToMesh: 0 = uniform triangles, 1 = merge flat areas most
  int half_width = 3;        ///< [voxels] narrow band of the level set
  int closing_steps = 1;     ///< [voxels] morphological closing of the voxel set (fills one-voxel holes)
  int smoothing_steps = 1;   ///< level-set smoothing passes (0 = surface follows the voxel faces)
  int color_search_radius = 2;  ///< [voxels] nearest occupied voxel searched this far from a vertex
};

/// What a mesher did, for logs and benchmarks.
struct MeshStats {
  std::size_t voxels = 0;          ///< occupied voxels in
  std::size_t exposed_faces = 0;   ///< blocks: voxel faces with no occupied neighbour
  std::size_t triangles = 0;       ///< out
  std::size_t uncolored_vertices = 0;  ///< smooth: vertices with no occupied voxel within the search radius
};

struct MeshResult {
  ColoredMesh mesh;
  MeshStats stats;
};

/// Exposed voxel faces as quads (two triangles each, four own vertices so colors stay flat).
/// Deterministic; parallel over slices (TBB). An empty set gives an empty mesh.
MeshResult mesh_blocks(const VoxelSet& voxels, const BlockMeshConfig& config = {});

/// OpenVDB surface around the voxels. Deterministic for a given voxel set. Throws only on
/// programmer errors (resolution <= 0). An empty set gives an empty mesh.
MeshResult mesh_smooth(const VoxelSet& voxels, const SmoothMeshConfig& config = {});

enum class MeshStyle { kBlocks, kSmooth };
Result<MeshStyle> parse_mesh_style(const std::string& name);  ///< "blocks" | "smooth", else kUsage

struct MeshConfig {
  MeshStyle style = MeshStyle::kBlocks;
  BlockMeshConfig blocks;
  SmoothMeshConfig smooth;
  formats::Rgb uncolored{128, 128, 128};  ///< color of occupied voxels no colored point fell into
};

/// The occupied voxels of a grid (either backend's) as a VoxelSet.
VoxelSet voxel_set_of(const FrozenGrid& grid, formats::Rgb uncolored = {128, 128, 128});

/// mesh_blocks or mesh_smooth of the grid's occupied voxels, as `config.style` says.
MeshResult mesh_grid(const FrozenGrid& grid, const MeshConfig& config = {});

}  // namespace texgrid::pipeline
