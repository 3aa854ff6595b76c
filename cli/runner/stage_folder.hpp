#pragma once
// One stage's folders, shared by the executors: its key (version, commands, input hashes), the
// `.<stage>.partial` folder it is built in, one task (command) at a time, and the rename into place.
// A stage whose tasks did not all succeed is kept as `.<stage>.resume`: the next run with the same
// key reuses its finished tasks and re-runs only the others.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "formats/status.hpp"
#include "cli/runner/stage_executor.hpp"
#include "cli/runner/stage_plan.hpp"

namespace texgrid::pipeline {

/// What both executors start a run from: the work folder (created when missing), the first stage
/// that --force / --from forces (stages.size() when none) and, per stage, the stages it reads.
struct RunStart {
  std::size_t forced_from = 0;
  std::vector<std::vector<std::size_t>> dependencies;
};

/// kBadInput when the work folder cannot be created, kUsage when --from names no stage.
Result<RunStart> start_run(const std::vector<StagePlan>& stages, const std::filesystem::path& workdir,
                           const RunOptions& options);

/// The stage's identity: texgrid version, commands and the content hash of every input.
Result<nlohmann::json> stage_key(const StagePlan& stage, const std::string& version);

/// True when `folder` holds a stage record with this key; the record is read into `record`.
bool record_matches(const std::filesystem::path& folder, const nlohmann::json& key, nlohmann::json& record);

std::filesystem::path partial_folder(const std::filesystem::path& workdir, const StagePlan& stage);
std::filesystem::path resume_folder(const std::filesystem::path& workdir, const StagePlan& stage);

/// Makes a fresh partial folder (a stale one, left by a killed run, is removed) with the stage's
/// linked files, or takes over `.<stage>.resume` when its key equals `key`. Returns, per task,
/// whether it already finished.
Result<std::vector<bool>> open_partial(const StagePlan& stage, const std::filesystem::path& workdir,
                                       const nlohmann::json& key);

/// Which tasks of a stage have finished in `folder` (its partial or its resume folder).
std::vector<bool> finished_tasks(const StagePlan& stage, const std::filesystem::path& folder);

/// The key a partial or resume folder was made for (null when it has none).
nlohmann::json folder_key(const std::filesystem::path& folder);

/// Replaces the key a partial folder was made for (a stage that was started before its inputs
/// could be hashed gets its key once they exist, so that a later run can resume it).
Status set_folder_key(const std::filesystem::path& folder, const nlohmann::json& key);

/// Runs task `index` (the stage's command of that index) into the partial folder and marks it
/// finished. A failed task's outputs are removed; the error names the stage and the command.
Status run_task(const StagePlan& stage, std::size_t index, const std::filesystem::path& workdir,
                const CommandRunner& run_command);

/// Writes the stage record (key, time, summary, every task's time and usage) and renames the
/// partial folder into place.
Status finish_stage(const StagePlan& stage, const std::filesystem::path& workdir, const nlohmann::json& key,
                    double seconds, StageOutcome& outcome);

/// The tasks a stage record lists (empty for records written before tasks were recorded).
std::vector<TaskRecord> recorded_tasks(const nlohmann::json& record);

/// Moves the partial folder of a stage with failed tasks to `.<stage>.resume`.
void keep_for_resume(const StagePlan& stage, const std::filesystem::path& workdir);

/// The executors' result: the outcomes when nothing failed, else kStageFailed naming every failure
/// and the stages left out because they need a failed one.
Result<std::vector<StageOutcome>> run_result(std::vector<StageOutcome> outcomes, const std::vector<std::string>& failures,
                                             const std::vector<std::string>& not_run);

/// `texgrid ARGS` of a task as it runs (the stage folder in place of {OUT}), for messages.
std::string task_command_line(const StagePlan& stage, std::size_t index, const std::filesystem::path& folder);

}  // namespace texgrid::pipeline
