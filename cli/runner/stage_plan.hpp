#pragma once
// A pipeline spec turned into stages: each stage is a folder under WORKDIR and the `texgrid`
// subcommands that fill it. Stages run the same commands a user would type, so the pipeline and
// the CLI can never disagree.
#include <filesystem>
#include <string>
#include <vector>

#include "cli/runner/pipeline_spec.hpp"

namespace texgrid::pipeline {

/// Stands for the stage's output folder in command arguments; the executor substitutes it.
inline constexpr const char* kStageOut = "{OUT}";

struct StageCommand {
  std::vector<std::string> args;  ///< `texgrid` arguments (without the program name)
  std::string stdout_file;        ///< file under the stage folder that receives stdout; empty = inherit
};

struct StagePlan {
  std::string name;                           ///< folder under WORKDIR, e.g. "build-openvdb"
  std::string kind;                           ///< simulate|ingest|register|build|floor|mesh|localize|eval
  std::vector<StageCommand> commands;
  std::vector<std::filesystem::path> inputs;  ///< hashed to decide whether the stage can be skipped
  std::filesystem::path link_from;            ///< a folder whose files are linked into the stage first
};

/// Stages in run order. Paths in the commands are absolute.
std::vector<StagePlan> plan_pipeline(const PipelineSpec& spec, const std::filesystem::path& workdir);

}  // namespace texgrid::pipeline
