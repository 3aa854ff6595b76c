#pragma once
// The part file `texgrid build --shard` writes and `texgrid merge` reads (docs/formats.md): a
// versioned little-endian header, the inputs, one fixed-size record per voxel sorted by key, and an
// FNV-1a 64 checksum of everything before it.
#include <filesystem>

#include "formats/status.hpp"
#include "pipeline/grid/grid_part.hpp"

namespace texgrid::pipeline {

inline constexpr std::uint32_t kGridPartVersion = 1;
inline constexpr std::size_t kGridPartRecordBytes = 94;

/// Writes `part` to `path` atomically (temp file + rename).
Status write_grid_part(const std::filesystem::path& path, const GridPart& part);

/// Reads and checks a part file: kBadInput naming the file and the byte offset of the first thing
/// wrong (magic, version, sizes, checksum, keys out of order, beliefs outside the clamps, sums no
/// points give, a voxel outside the part's tiles).
Result<GridPart> read_grid_part(const std::filesystem::path& path);

}  // namespace texgrid::pipeline
