#pragma once
// Runs the `texgrid` front program as a child process (the pipeline runner's stages).
#include <filesystem>
#include <string>
#include <vector>

namespace texgrid::cli {

/// What a finished child used (wait4's rusage): user + system CPU, and its peak resident set.
struct ChildUsage {
  double cpu_seconds = 0.0;
  double max_rss_mib = 0.0;
};

/// Runs `texgrid args...`; stdout goes to `stdout_file` when not empty (written to a temp name and
/// renamed on success). The child dies with this process (PR_SET_PDEATHSIG), so killing a run
/// never leaves a stage writing behind its back. Returns the exit code (128 + signal if killed);
/// `usage`, when given, receives what the child used.
int run_self(const std::vector<std::string>& args, const std::filesystem::path& stdout_file, ChildUsage* usage = nullptr);

}  // namespace texgrid::cli
