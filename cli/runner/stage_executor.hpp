#pragma once
// Runs planned stages into WORKDIR/<stage>/ with a stage record, skipping stages whose commands and
// input hashes are unchanged. A stage is built in WORKDIR/.<stage>.partial/ and renamed into place
// only when all its commands succeeded, so a crash or a kill never leaves a half-written stage.
// The local executor: independent stages and tasks (executor_dag.hpp) run on a pool of processes.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "formats/status.hpp"
#include "cli/runner/stage_plan.hpp"

namespace texgrid::pipeline {

/// Runs one `texgrid` command (args without the program name); stdout goes to `stdout_file` when
/// not empty. Returns the exit code. Injected so that tests run the executor with a fake.
using CommandRunner = std::function<int(const std::vector<std::string>& args, const std::filesystem::path& stdout_file)>;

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
