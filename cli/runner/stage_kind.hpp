#pragma once
// The stage kinds of a pipeline, one entry each: what fills the stage (command and config type), what
// it reads, what it leaves in its folder, and how its key figures and report parts are read back.
// The planner, the executor, the closing table and the report all look a stage up here by its kind.
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace texgrid::pipeline {


struct StageKind {
  std::string_view name;     ///< the kind recorded in stage.json, e.g. "build"
  std::string_view command;  ///< the `texgrid` subcommand(s) that fill the stage folder
  std::string_view config;   ///< the pipeline file's block and the config type it is read into
  std::string_view inputs;   ///< what the stage reads (hashed to decide whether it can be skipped)
  std::string_view outputs;  ///< what it leaves in its folder
  /// Key figures read back from the folder (so a skipped stage reports what its run reported).
  /// Never fails: a figure that cannot be read is left out.
  nlohmann::json (*summarize)(const std::filesystem::path& folder);
  /// One line for the closing table from those figures.
  std::string (*summary_line)(const nlohmann::json& summary);
};

/// Every kind, in run order.
std::span<const StageKind> stage_kinds();

/// The kind named `name`; an unknown name (a stage.json of another version) gets a generic entry
/// that shows the first figures of the summary and adds nothing to the report.
const StageKind& stage_kind(std::string_view name);

}  // namespace texgrid::pipeline
