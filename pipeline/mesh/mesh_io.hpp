#pragma once
// Writes a ColoredMesh as .ply, .obj (+ .mtl), .glb or .stl, chosen by the path's extension.
#include <filesystem>
#include <string>
#include <vector>

#include "formats/status.hpp"
#include "pipeline/mesh/colored_mesh.hpp"

namespace texgrid::pipeline {

/// Extensions write_mesh accepts (lower case, with the dot).
const std::vector<std::string>& mesh_extensions();

/// By extension (case-insensitive):
///  - .ply: binary little endian, float xyz + uchar red/green/blue per vertex. Written by texgrid
///    itself: assimp 5.2's "plyb" exporter declares uchar colors but writes floats (assimp#3827).
///  - .obj: assimp "obj", vertex colors as `v x y z r g b`, plus FILE.mtl beside it.
///  - .glb: assimp "glb2" (glTF 2.0 binary), vertex colors as COLOR_0.
///  - .stl: assimp "stlb" (binary STL, no color).
/// Every file is written atomically (temp file + rename). An unknown extension or a failed export
/// is kBadInput naming the path.
Status write_mesh(const std::filesystem::path& path, const ColoredMesh& mesh);

}  // namespace texgrid::pipeline
