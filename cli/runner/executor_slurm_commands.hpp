#pragma once
// The Slurm adapter's command lines: `sbatch` for one job (a job array of a stage's tasks, or one
// step), `squeue` and `sacct` to follow them, `scancel`. Pure functions from options to argument
// lists, so that they are unit-tested without a cluster.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace texgrid::pipeline {

/// What each job asks the cluster for; from the pipeline file's `slurm:` block, then flags.
struct SlurmOptions {
  std::string partition;       ///< --partition (empty: the cluster's default)
  std::string time_limit;      ///< --time per task, e.g. "30:00" (empty: the partition's default)
  std::string memory;          ///< --mem per task, e.g. "4G" (empty: the partition's default)
  int cpus_per_task = 0;       ///< --cpus-per-task (0: the partition's default)
  std::vector<std::string> sbatch_args;  ///< passed through to every sbatch, e.g. --account=X
  double poll_seconds = 2.0;   ///< how often squeue is asked while jobs are queued or running
};

/// One submission: a job array over `array_tasks` (a single job when empty) running `command`.
struct SlurmJob {
  std::string name;                       ///< --job-name
  std::vector<std::size_t> array_tasks;   ///< task indices, $SLURM_ARRAY_TASK_ID in the command
  std::vector<std::string> after_ok;      ///< job ids that must all succeed first
  std::filesystem::path log;              ///< --output; "%a" stands for the array task index
  std::vector<std::string> command;       ///< program and arguments; "$SLURM_ARRAY_TASK_ID" is expanded by the job's shell
};

/// `sbatch --parsable ... --wrap=...`. Jobs whose dependencies fail are cancelled
/// (--kill-on-invalid-dep=yes) rather than left pending forever.
std::vector<std::string> sbatch_command(const SlurmOptions& options, const SlurmJob& job);

/// "0,2,5" or "0-4" style --array value (ranges merged).
std::string array_spec(const std::vector<std::size_t>& tasks);

/// The job id from `sbatch --parsable` output ("123" or "123;cluster", after any warning lines);
/// nullopt when there is none.
std::optional<std::string> parse_sbatch_job_id(const std::string& output);

/// `squeue` listing this user's jobs as "ARRAY_JOB_ID|STATE" lines.
std::vector<std::string> squeue_command();

/// `sacct` for the given jobs as "JobID|State|ExitCode" lines.
std::vector<std::string> sacct_command(const std::vector<std::string>& job_ids);

std::vector<std::string> scancel_command(const std::vector<std::string>& job_ids);

/// A word quoted for /bin/sh (single quotes), unless it is a "$SLURM_ARRAY_TASK_ID" reference.
std::string shell_word(const std::string& word);

}  // namespace texgrid::pipeline
