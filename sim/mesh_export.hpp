#pragma once
// The world mesh as a colored glTF binary (assimp's "glb2" exporter), for people to look at.
#include <filesystem>

#include "formats/status.hpp"
#include "render/shading.hpp"
#include "render/triangle_mesh.hpp"

namespace texgrid::sim {

/// One assimp mesh per material; vertex colors are the texture at each vertex under the ambient
/// light. Written atomically.
Status write_world_glb(const std::filesystem::path& path, const render::TriangleMesh& mesh,
                       const std::vector<render::Material>& materials, const render::Lighting& lighting);

}  // namespace texgrid::sim
