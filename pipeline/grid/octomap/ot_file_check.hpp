#pragma once
// Checks a TexturedOcTree .ot file (what OctomapGrid::save writes) before OctoMap parses it.
// OctoMap's reader trusts the file: it recurses once per child bit with no depth limit and keeps
// reading past the end of the data, so a truncated or corrupted file can overflow the stack or build
// a tree deeper than OctoMap's 16 levels. The check walks the node stream without building anything.
#include <cstdint>
#include <filesystem>

#include "formats/status.hpp"

namespace texgrid::pipeline {

struct OtFileLayout {
  double resolution = 0.0;       ///< [m] the header's `res`
  std::uint64_t nodes = 0;       ///< nodes in the data (equals the header's `size`)
  std::uint64_t data_offset = 0; ///< byte offset of the node data, just after the `data` line
  std::uint64_t surfaces = 0;        ///< records in the surface section after the tree (ot_surface_section.hpp)
  std::uint64_t surfaces_offset = 0; ///< byte offset of its first record
};

/// kBadInput naming the file and the line or byte offset unless `file` is a well-formed
/// TexturedOcTree file: OctoMap header, `id TexturedOcTree`, finite positive `res`, and a node
/// stream of exactly `size` nodes, none below depth 16, ending at the end of the file, whose leaves
/// stand for at most `max_voxels` voxels (a leaf at depth d stands for 8^(16-d)), then either the
/// end of the file or a surface section: its line "texgrid_surfaces N" (N <= max_voxels) and
/// exactly N records up to the end of the file.
Result<OtFileLayout> check_textured_ot_file(const std::filesystem::path& file, std::uint64_t max_voxels);

}  // namespace texgrid::pipeline
