#pragma once
// Chunk decompression for bag containers: zstd frames and lz4 frames (MCAP), bz2 and lz4 frames
// (ROS 1's roslz4 writes the LZ4 frame format). The uncompressed size is known from the record.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "formats/status.hpp"

namespace texgrid::formats::rosbag {

/// `compression` is "" / "none", "zstd", "lz4" or "bz2". Errors are plain descriptions ("zstd: ...")
/// for the caller to prefix with file and place; output larger or smaller than `uncompressed_size`
/// is an error.
Result<std::vector<std::uint8_t>> decompress(std::span<const std::uint8_t> in, const std::string& compression,
                                             std::uint64_t uncompressed_size);

/// The inverse, for writers and tests.
Result<std::vector<std::uint8_t>> compress(std::span<const std::uint8_t> in, const std::string& compression);

}  // namespace texgrid::formats::rosbag
