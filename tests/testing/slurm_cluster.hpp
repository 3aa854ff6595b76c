#pragma once
// A single-node Slurm for the executor tests (scripts/slurm_single_node.sh): started in a folder,
// SLURM_CONF pointed at it while the object lives, stopped when it goes. Tests skip without the tools.
#include <cstdlib>
#include <filesystem>
#include <string>

#include "testing/texgrid_cli.hpp"

namespace texgrid::testing {

/// The first Slurm or munge program not installed, or "" when all are.
inline std::string missing_slurm_tool() {
  for (const char* tool : {"munged", "slurmctld", "slurmd", "sbatch", "squeue"})
    if (run_shell(std::string("command -v ") + tool + " >/dev/null 2>&1 || test -x /usr/sbin/" + tool) != 0) return tool;
  return "";
}

class SingleNodeSlurm {
 public:
  /// `script` is scripts/slurm_single_node.sh; the daemons' log goes to `log`.
  SingleNodeSlurm(const std::string& script, const std::filesystem::path& folder, const std::filesystem::path& log)
      : stop_("bash " + script + " stop " + folder.string()) {
    started_ = run_shell("bash " + script + " start " + folder.string() + " 2>" + log.string()) == 0;
    if (started_) ::setenv("SLURM_CONF", (folder / "slurm.conf").c_str(), 1);
  }
  ~SingleNodeSlurm() {
    ::unsetenv("SLURM_CONF");
    run_shell(stop_);
  }
  SingleNodeSlurm(const SingleNodeSlurm&) = delete;
  SingleNodeSlurm& operator=(const SingleNodeSlurm&) = delete;
  bool started() const { return started_; }

 private:
  std::string stop_;
  bool started_ = false;
};

}  // namespace texgrid::testing
