#pragma once
// Artefacts are never half-written: every writer writes a temp file in the destination's folder
// and renames it into place, so a crash, a kill or a full disk leaves the old file intact.
#include <filesystem>
#include <functional>
#include <ostream>

#include "formats/status.hpp"

namespace texgrid::formats {

/// Streams into a temp file beside `path`, then renames it to `path`. The writer returns an error
/// to abort (the temp file is removed). A stream failure (disk full, ...) is an error naming `path`.
Status write_file_atomic(const std::filesystem::path& path,
                         const std::function<Status(std::ostream&)>& writer);

/// For libraries that only write to a path (OpenVDB, OctoMap, OpenCV, assimp): calls `writer` with a
/// temp path that keeps `path`'s extension, then renames it into place.
Status write_path_atomic(const std::filesystem::path& path,
                         const std::function<Status(const std::filesystem::path& temp_path)>& writer);

}  // namespace texgrid::formats
