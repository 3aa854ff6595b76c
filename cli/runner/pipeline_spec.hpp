#pragma once
// A pipeline file: the inputs (or a world to simulate them from) and the parameters of each stage,
// ingest -> register -> build (one map per backend) -> floor -> mesh -> localize -> eval.
// Stage parameters are read into the stages' own config types, so their defaults are the library's.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "formats/status.hpp"
#include "localize/core/localization_run.hpp"
#include "localize/core/sensor_kind.hpp"
#include "pipeline/grid/textured_grid.hpp"

namespace texgrid::pipeline {

struct SimulateSpec {
  std::filesystem::path world;  ///< world YAML (absolute after reading)
  std::string preset = "small";
  std::uint64_t seed = 1;
};

struct LocalizeSpec {
  std::string name;             ///< stage suffix; defaults to the sensor (+ "-global")
  localize::SensorKind sensor = localize::SensorKind::laser;
  /// The file sets `particles` and `global` (kidnapped robot: start from a uniform belief).
  localize::LocalizerConfig config;
  std::uint64_t seed = 1;
  std::vector<std::string> args;  ///< extra `texgrid localize` arguments, passed through
};

/// The seed paper's Fig. 3: each sensor at several particle counts, each with seeds 1..N, against
/// the reference sensor run the same way; every sensor run is compared with every reference run.
struct SweepSpec {
  std::vector<localize::SensorKind> sensors = {localize::SensorKind::camera};
  localize::SensorKind reference = localize::SensorKind::laser;
  std::vector<int> particles = {12, 25, 50, 100};
  int seeds = 6;
  std::vector<std::string> args;  ///< extra `texgrid localize` arguments for every run
};

struct PipelineSpec {
  std::string name = "pipeline";
  std::filesystem::path source;             ///< the pipeline file itself
  std::optional<SimulateSpec> simulate;     ///< makes scans + robot log when present
  std::filesystem::path scans;              ///< scans.yaml (when not simulated)
  std::filesystem::path robot;              ///< robot log dir (optional when not simulated)
  std::filesystem::path rgbd;               ///< RGB-D frame folder to ingest (optional)

  bool register_scans = true;
  std::string register_method = "gicp";
  std::vector<std::string> register_args;
  bool register_level = false;              ///< `level: auto`: register --level (floor to z = 0)

  std::vector<std::string> backends = {"openvdb"};
  GridConfig grid;                          ///< the file sets `resolution` and `max_range`

  std::vector<std::string> floor_args;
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
