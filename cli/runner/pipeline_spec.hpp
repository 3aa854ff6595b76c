#pragma once
// A pipeline file: the inputs (or a world to simulate them from) and the parameters of each stage,
// ingest -> register -> build (one map per backend) -> floor -> mesh -> localize -> eval.
// Stage parameters are read into the stages' own config types (the subcommands' option structs,
// GridConfig, FloorConfig, LocalizerConfig, SensorConfig), so their defaults are the library's;
// stage_args.hpp types them back into each subcommand's options. A field the file does not know is
// an error naming the file, the line and the field.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cli/floor_options.hpp"
#include "cli/register_options.hpp"
#include "formats/status.hpp"
#include "localize/core/localization_run.hpp"
#include "localize/core/sensor_kind.hpp"
#include "localize/sensors/sensor_factory.hpp"
#include "pipeline/grid/textured_grid.hpp"

namespace texgrid::pipeline {

struct SimulateSpec {
  std::filesystem::path world;  ///< world YAML (absolute after reading)
  std::string preset = "small";
  std::uint64_t seed = 1;
  /// Storeys the world lists (0: one floor). The simulator writes one robot log per storey,
  /// robot/storey_K/, and the plan localizes each of them.
  std::size_t storeys = 0;
};

struct LocalizeSpec {
  std::string name;             ///< stage suffix; defaults to the sensor (+ "-global")
  localize::SensorKind sensor = localize::SensorKind::laser;
  /// The file sets `particles` and `global` (kidnapped robot: start from a uniform belief), and
  /// the filter options of read_localize_options (min_particles, kld, update_min_d, ...).
  localize::LocalizerConfig config;
  localize::SensorConfig models;  ///< `model`, `beams`, `max_range`, ...: the sensor models' parameters
  std::uint64_t seed = 1;
  std::vector<std::string> args;  ///< `args`: raw `texgrid localize` arguments after the typed ones (older files)
};

/// The seed paper's Fig. 3: each sensor at several particle counts, each with seeds 1..N, against
/// the reference sensor run the same way; every sensor run is compared with every reference run.
struct SweepSpec {
  std::vector<localize::SensorKind> sensors = {localize::SensorKind::camera};
  localize::SensorKind reference = localize::SensorKind::laser;
  std::vector<int> particles = {12, 25, 50, 100};
  int seeds = 6;
  localize::LocalizerConfig config;  ///< every run's filter options (the count and seed set per run)
  localize::SensorConfig models;     ///< every run's sensor model parameters
  std::vector<std::string> args;     ///< `args`: raw `texgrid localize` arguments for every run (older files)
};

struct PipelineSpec {
  std::string name = "pipeline";
  std::filesystem::path source;             ///< the pipeline file itself
  std::optional<SimulateSpec> simulate;     ///< makes scans + robot log when present
  std::filesystem::path scans;              ///< scans.yaml (when not simulated)
  std::filesystem::path robot;              ///< robot log dir (optional when not simulated)
  std::filesystem::path rgbd;               ///< RGB-D frame folder to ingest (optional)

  bool register_scans = true;
  /// `register: {method, level, voxel, ...}`: `texgrid register`'s options (its files set by the plan)
  cli::RegisterOptions registration;
  std::vector<std::string> register_args;   ///< `register: {args}`: raw arguments after the typed ones (older files)
  /// `register: {tasks: N}`: the pose graph's pair alignments as N independent tasks (0: one process)
  int register_tasks = 0;

  std::vector<std::string> backends = {"openvdb"};
  GridConfig grid;                          ///< the file sets `resolution` and `max_range`

  /// `floor: {z_min, z_max, floor_z, ...}`: `texgrid floor`'s options for MAPDIR (FloorConfig, storey)
  cli::FloorOptions floor;
  std::vector<std::string> floor_args;      ///< `floor: {args}`: raw arguments after the typed ones (older files)
  std::vector<std::string> mesh_styles = {"blocks"};
  std::string mesh_format = "glb";

  std::vector<LocalizeSpec> localize;
  std::optional<SweepSpec> sweep;
  bool eval = true;
};

/// Reads and validates a pipeline file; relative paths resolve against the file's folder.
/// Errors name the file, the line and the field.
Result<PipelineSpec> read_pipeline_spec(const std::filesystem::path& path);

}  // namespace texgrid::pipeline
