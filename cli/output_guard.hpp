#pragma once
// Inputs are never modified or overwritten: before it writes anything, every subcommand
// checks what it will write against the files it reads. A refusal is kBadInput (exit 2, as the
// first checks of convert and register had it) and names both paths: "-o X would overwrite the input Y".
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "formats/status.hpp"

namespace texgrid::formats {
struct ScanSet;
}  // namespace texgrid::formats
namespace texgrid::pipeline {
struct PipelineSpec;
struct StagePlan;
}  // namespace texgrid::pipeline

namespace texgrid::cli {

/// kBadInput when the output file `out` is one of `inputs` (std::filesystem::equivalent: the same file
/// also through symlinks, hard links, "./x" for "x" or "../d/x"). A path that does not exist yet is
/// never a conflict. `flag` names the option in the message ("-o", "--errors", "OUT").
Status refuse_overwriting_inputs(const std::filesystem::path& out, std::span<const std::filesystem::path> inputs,
                                 std::string_view flag = "-o");

/// The same for a command that writes into the folder `out_dir`: kBadInput when `out_dir` is an input
/// file, or when one of `written` would replace an input. Each `written` entry is relative to
/// `out_dir`: a file ("summary.json", "plots/trajectories.png"), a file pattern whose last component
/// has fnmatch wildcards ("plots/particles_step_*.png"), or a folder ending in '/' that the command
/// fills or replaces whole ("simulate/": any input inside it, file or folder, is refused). Writing
/// new files beside the inputs of an input folder is allowed.
Status refuse_overwriting_inputs_in(const std::filesystem::path& out_dir, std::span<const std::string> written,
                                    std::span<const std::filesystem::path> inputs, std::string_view flag = "-o");

// The files the readers of each artefact read, as inputs for the checks above. Files that do not
// exist may be listed: they never conflict. A robot log lists its own: formats::RobotLog::files.

/// MAPDIR/map.yaml and every file it names (grid files, voxels.ply).
std::vector<std::filesystem::path> map_dir_files(const std::filesystem::path& mapdir);
/// A map_server YAML (or a folder's floor.yaml) and the image it names.
std::vector<std::filesystem::path> floor_map_files(const std::filesystem::path& yaml_or_dir);
/// scans.yaml and every scan file it lists.
std::vector<std::filesystem::path> scan_set_files(const std::filesystem::path& yaml, const formats::ScanSet& set);
/// A pipeline file and what its stages read from outside WORKDIR: the world, scans.yaml and its
/// scans, the robot log and RGB-D folders (as folders).
std::vector<std::filesystem::path> pipeline_input_files(const pipeline::PipelineSpec& spec);
/// What the runner writes under WORKDIR: each stage's folder and its ".NAME.partial" folder, whole.
std::vector<std::string> pipeline_written(const std::vector<pipeline::StagePlan>& stages);

}  // namespace texgrid::cli
