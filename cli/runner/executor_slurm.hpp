#pragma once
// The Slurm executor. Each stage that has to run becomes a chain of jobs: a one-task "prepare" job
// (makes the partial folder, links its files, takes over a resumable one), one job array per level
// of independent tasks (`sbatch --array`), and a "finish" job (stage record, rename into place);
// stages wait for the finish jobs of the stages they read (`--dependency=afterok`). texgrid itself
// runs on the nodes (`texgrid run ... --stage-step`), so the nodes need the binary at the same path
// and the work folder on a shared file system. The submitting process follows the jobs with squeue
// and reads failed tasks' states with sacct where the cluster keeps accounting.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "formats/status.hpp"
#include "cli/runner/executor_slurm_commands.hpp"
#include "cli/runner/stage_executor.hpp"
#include "cli/runner/stage_plan.hpp"

namespace texgrid::pipeline {

/// Runs a program (argv[0] looked up on PATH); stdout and stderr together into `output`. Returns
/// the exit code (127 when it cannot be started). Injected so that tests can stand in for Slurm.
using ProgramRunner = std::function<int(const std::vector<std::string>& argv, std::string& output)>;

/// The default ProgramRunner: a child process.
int run_program(const std::vector<std::string>& argv, std::string& output);

struct SlurmRun {
  SlurmOptions slurm;
  /// `texgrid run PIPELINE -o WORKDIR` as the jobs run it (absolute paths); the step options follow.
  std::vector<std::string> self_command;
  /// The signal that asked this run to stop (SIGINT, SIGTERM), or 0: polled while jobs are
  /// submitted and followed. Once it is set the run cancels its jobs and keeps finished tasks.
  std::function<int()> interrupted;
};

/// Submits the stages that have to run, follows them to the end and reports like run_stages:
/// kStageFailed names each failed stage, its failed tasks, their Slurm state and log file.
/// Stages whose inputs are unchanged are skipped without a job; a stage that failed before keeps
/// its finished tasks, and only the others are submitted again. Interrupted (SlurmRun::interrupted),
/// it scancels every job it submitted, waits for them to leave the queue, keeps the stages'
/// finished tasks for the next run and returns kStageFailed saying so.
Result<std::vector<StageOutcome>> run_stages_on_slurm(const std::vector<StagePlan>& stages,
                                                      const std::filesystem::path& workdir, const RunOptions& options,
                                                      const SlurmRun& run, const ProgramRunner& run_program,
                                                      const std::function<void(const StageOutcome&)>& on_stage_done = {});

/// The steps the jobs run on the nodes.
enum class StageStep { prepare, task, finish };

/// Runs one step of stage `stage_name` (`task` for StageStep::task).
Status run_stage_step(const std::vector<StagePlan>& stages, const std::filesystem::path& workdir,
                      const RunOptions& options, const std::string& stage_name, StageStep step, std::size_t task,
                      const CommandRunner& run_command);

/// Folder of the jobs' logs for a stage: WORKDIR/.slurm/<stage>/.
std::filesystem::path slurm_log_folder(const std::filesystem::path& workdir, const std::string& stage);

}  // namespace texgrid::pipeline
