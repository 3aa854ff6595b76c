#pragma once
// Runs the `texgrid` front program as a child process (the pipeline runner's stages).
#include <filesystem>
#include <string>
#include <vector>

namespace texgrid::cli {

/// Runs `texgrid args...`; stdout goes to `stdout_file` when not empty (written to a temp name and
/// renamed on success). The child dies with this process (PR_SET_PDEATHSIG), so killing a run
/// never leaves a stage writing behind its back. Returns the exit code (128 + signal if killed).
int run_self(const std::vector<std::string>& args, const std::filesystem::path& stdout_file);

}  // namespace texgrid::cli
