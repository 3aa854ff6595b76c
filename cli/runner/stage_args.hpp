#pragma once
// Each stage kind's typed config back into its `texgrid` subcommand's arguments (without the
// program name): one function per kind. An option at the library's default is left out, so a stage
// runs exactly as the command a user would type with only what the pipeline file set.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cli/floor_options.hpp"
#include "cli/register_options.hpp"
#include "cli/runner/pipeline_spec.hpp"
#include "localize/core/localization_run.hpp"
#include "localize/sensors/sensor_factory.hpp"
#include "pipeline/grid/textured_grid.hpp"

namespace texgrid::pipeline {

std::vector<std::string> simulate_args(const SimulateSpec& sim, const std::string& out);

/// `register SCANS -o OUT --method M [options]`; --level last.
std::vector<std::string> register_args(const cli::RegisterOptions& o);

std::vector<std::string> build_args(const GridConfig& grid, const std::string& backend, const std::filesystem::path& scans,
                                    const std::string& out);

/// `floor MAPDIR [options]`: the band (--z-min, --z-max) whenever it was set by hand.
std::vector<std::string> floor_args(const cli::FloorOptions& o);

std::vector<std::string> mesh_args(const std::filesystem::path& map, const std::string& out, const std::string& style);

/// What one `texgrid localize` run is: where, with which sensor and seed, and its configs.
struct LocalizeRunArgs {
  std::filesystem::path map, robot;
  std::string out;
  localize::SensorKind sensor = localize::SensorKind::laser;
  std::uint64_t seed = 1;
  bool plots = true;
  const localize::LocalizerConfig* config = nullptr;  ///< --particles when its initial count is set, --global, ...
  const localize::SensorConfig* models = nullptr;
  std::optional<std::size_t> storey{};  ///< --storey K: a building's storey K map for the storey's log
};

/// `localize MAP ROBOT --sensor S [--particles N] --seed K [--no-plots] -o OUT [--storey K] [--global] [options]`.
std::vector<std::string> localize_args(const LocalizeRunArgs& run);

}  // namespace texgrid::pipeline
