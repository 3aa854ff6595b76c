#pragma once
// Runs planned stages into WORKDIR/<stage>/ with a stage record, skipping stages whose commands and
// input hashes are unchanged. A stage is built in WORKDIR/.<stage>.partial/ and renamed into place
// only when all its commands succeeded, so a crash or a kill never leaves a half-written stage.
// The local executor: independent stages and tasks (executor_dag.hpp) run on a pool of processes.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "formats/status.hpp"
#include "cli/runner/stage_plan.hpp"

namespace texgrid::pipeline {

/// What one task's process used: user + system CPU seconds and its peak resident set.
struct TaskUsage {
  double cpu_seconds = 0.0;
  double max_rss_mib = 0.0;
};

/// A command's exit code and, when the runner measured it, what its process used.
struct CommandResult {
  CommandResult(int exit_code = 0, std::optional<TaskUsage> used = std::nullopt) : code(exit_code), usage(used) {}
  int code;
  std::optional<TaskUsage> usage;
};

/// Runs one `texgrid` command (args without the program name); stdout goes to `stdout_file` when
/// not empty. Returns the exit code (and the usage, where measured). Injected so that tests run the
/// executor with a fake.
using CommandRunner =
    std::function<CommandResult(const std::vector<std::string>& args, const std::filesystem::path& stdout_file)>;

/// One finished task as its stage record keeps it (stage.json "tasks").
struct TaskRecord {
  std::size_t index = 0;
  double seconds = 0.0;            ///< wall time of the task's command
  std::optional<TaskUsage> usage;  ///< none when the runner did not measure it
};

struct RunOptions {
  bool force = false;        ///< re-run every stage
  std::string from_stage;    ///< re-run this stage and all after it (empty: none forced)
  std::string version;       ///< texgrid version, part of every stage's key
};

struct StageOutcome {
  std::string name;
  std::string kind;
  bool skipped = false;
  double seconds = 0.0;             ///< wall time of this run (of the recorded run when skipped)
  nlohmann::json summary;           ///< key figures read back from the stage's artefacts
  std::filesystem::path folder;
  std::vector<TaskRecord> tasks{};  ///< every task of the run that made the stage (also when skipped)
};

/// Runs up to `jobs` tasks at a time, in plan order where they are free to start (jobs = 1: one
/// after another, in plan order). A failing task stops the tasks and stages that depend on it;
/// independent ones run to the end, then kStageFailed names every failed stage and its command.
/// `run_command` is called from several threads at once when jobs > 1. `on_stage_done` is called
/// from the calling thread.
Result<std::vector<StageOutcome>> run_stages(const std::vector<StagePlan>& stages,
                                             const std::filesystem::path& workdir, const RunOptions& options,
                                             const CommandRunner& run_command,
                                             const std::function<void(const StageOutcome&)>& on_stage_done = {},
                                             int jobs = 1);

/// Index of the first stage that --force / --from forces (stages.size() when none); kUsage when
/// --from names no stage.
Result<std::size_t> first_forced_stage(const std::vector<StagePlan>& stages, const RunOptions& options);

/// The record file inside each stage folder.
inline constexpr const char* kStageRecord = "stage.json";

}  // namespace texgrid::pipeline
