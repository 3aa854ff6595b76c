#pragma once
// Checks a grid.vdb file's header and grid table (what OpenVdbGrid::save writes) before OpenVDB
// parses it. OpenVDB trusts lengths, counts and offsets it reads: a truncated or corrupted file can
// make it allocate gigabytes, loop for billions of records or seek outside the file. The grid trees
// themselves are covered by a digest in the file metadata (FNV-1a 64 of every byte after it).
#include <filesystem>

#include "formats/status.hpp"

namespace texgrid::pipeline {

/// The file metadata entry (a 16-hex-digit string) holding the digest of the grid data.
inline constexpr const char* kOpenVdbDigestName = "texgrid_grids_digest";

/// kBadInput naming the file and the byte offset unless `file` has a well-formed OpenVDB header
/// (magic, a file version this OpenVDB writes, grid offsets, UUID), a file metadata table whose
/// strings and values fit in the file, a digest entry that matches the bytes after the metadata,
/// and 1..64 grid descriptors of texgrid's grid types whose data ranges lie inside the file, in
/// order, without overlap.
Status check_openvdb_file(const std::filesystem::path& file);

/// Writes the digest of `file`'s grid data into its digest entry, in place. OpenVDB writes the
/// metadata before the grids, so the writer stores 16 placeholder digits and stamps them after.
/// The header's UUID becomes one made from the same digest, so equal grids give equal files.
Status stamp_openvdb_digest(const std::filesystem::path& file);

}  // namespace texgrid::pipeline
