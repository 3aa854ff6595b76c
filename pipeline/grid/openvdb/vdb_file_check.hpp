#pragma once
// Checks a grid.vdb file's header and grid table (what OpenVdbGrid::save writes) before OpenVDB
// parses it. OpenVDB trusts lengths, counts and offsets it reads: a truncated or corrupted file can
// make it allocate gigabytes, loop for billions of records or seek outside the file.
#include <filesystem>

#include "formats/status.hpp"

namespace texgrid::pipeline {

/// kBadInput naming the file and the byte offset unless `file` has a well-formed OpenVDB header
/// (magic, a file version this OpenVDB writes, grid offsets, UUID), a file metadata table whose
/// strings and values fit in the file, and 1..64 grid descriptors of texgrid's grid types whose
/// data ranges lie inside the file, in order, without overlap.
Status check_openvdb_file(const std::filesystem::path& file);

}  // namespace texgrid::pipeline
