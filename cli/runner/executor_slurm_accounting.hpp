#pragma once
// Reading what Slurm says about submitted jobs: `sacct --parsable2` lines (final states and exit
// codes of each array task) and `squeue` lines (which jobs are still queued or running).
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace texgrid::pipeline {

struct SlurmTaskState {
  std::string job_id;                      ///< the array's (or the single job's) id
  std::optional<std::size_t> array_task;   ///< the task index; none for a single job or a pending range
  std::string state;                       ///< COMPLETED, FAILED, TIMEOUT, OUT_OF_MEMORY, CANCELLED, ...
  int exit_code = 0;
  int signal = 0;
};

/// `sacct --noheader --parsable2 --format=JobID,State,ExitCode` output; job steps ("123_4.batch")
/// are left out, "CANCELLED by 1000" reads as CANCELLED. Lines that do not parse are skipped.
std::vector<SlurmTaskState> parse_sacct(const std::string& output);

/// `squeue --format=%F|%T` output: the ids of array jobs (or single jobs) with a task still queued or running.
std::set<std::string> parse_squeue_active(const std::string& output);

/// A final state in which the task did its work.
inline bool slurm_state_succeeded(const std::string& state) { return state == "COMPLETED"; }

}  // namespace texgrid::pipeline
