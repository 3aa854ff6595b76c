#pragma once
// Content hashes of stage inputs, so that a re-run can skip stages whose inputs did not change
// (formats::fnv1a64 chained over names and contents).
#include <filesystem>
#include <string>
#include <set>

#include "formats/status.hpp"

namespace texgrid::pipeline {

/// Hash of a file's content, or of a folder: its files' relative paths and contents in sorted
/// order (hidden entries, names starting with '.', are skipped: they are temp and partial outputs).
/// Files whose name is in `exclude` are skipped too (a stage's own record, which holds times).
/// Returned as 16 hex digits. A missing path is an error naming it.
Result<std::string> hash_path(const std::filesystem::path& path, const std::set<std::string>& exclude = {});

}  // namespace texgrid::pipeline
