#pragma once
// World -> triangles with materials, ready for render::TriangleScene.
#include "render/triangle_mesh.hpp"
#include "sim/world.hpp"

namespace texgrid::sim {

/// Walls (pieces around openings, panels in them), floor, ceiling, furniture and posters.
/// Material ids index `world.materials`.
render::TriangleMesh build_world_mesh(const World& world);

/// Axis-aligned floor-plan bounds of the walls (min x, min y, max x, max y) [m].
Eigen::Vector4d floor_bounds(const World& world);

}  // namespace texgrid::sim
