#pragma once
// The pipeline file's stage blocks read into the subcommands' own option and config types, and the
// helpers every block reader shares. Each reader takes the keys it knows; known_fields refuses the
// others, naming the file, the line and the field.
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <vector>
#include <optional>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "cli/floor_options.hpp"
#include "cli/register_options.hpp"
#include "formats/status.hpp"
#include "localize/core/localization_run.hpp"
#include "localize/sensors/sensor_factory.hpp"

namespace texgrid::pipeline {

namespace spec_detail {

inline Error field_error(const std::filesystem::path& file, const YAML::Node& node, const std::string& what) {
  const auto mark = node.Mark();
  return BadInput(fmt::format("{}: line {}: {}", file.string(), mark.line + 1, what));
}

/// `parent[key]` as a T, or `fallback` when absent; a value of the wrong type names the key's line.
template <class T>
Result<T> get(const std::filesystem::path& file, const YAML::Node& parent, const std::string& key, T fallback) {
  const YAML::Node node = parent[key];
  if (!node) return fallback;
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    return field_error(file, node, fmt::format("field '{}' has the wrong type", key));
  }
}

/// Sets `value` from `parent[key]` when present (the library's default otherwise).
template <class T>
Status read_field(const std::filesystem::path& file, const YAML::Node& parent, const std::string& key, T& value) {
  auto read = get<T>(file, parent, key, value);
  if (!read) return read.status();
  value = *read;
  return {};
}

template <class T>
Status read_field(const std::filesystem::path& file, const YAML::Node& parent, const std::string& key,
                  std::optional<T>& value) {
  if (!parent[key]) return {};
  auto read = get<T>(file, parent, key, T{});
  if (!read) return read.status();
  value = *read;
  return {};
}

/// Every key of the map `node` must be one of `known`; else an error naming the key and its line.
Status known_fields(const std::filesystem::path& file, const YAML::Node& node, std::string_view block,
                    const std::vector<std::string_view>& known);

}  // namespace spec_detail

/// The keys of each block (a block's own plus the options read below).
std::vector<std::string_view> register_fields();
std::vector<std::string_view> floor_fields();
std::vector<std::string_view> localize_run_fields();
std::vector<std::string_view> sweep_fields();

/// `register:` method, level (auto | off), voxel, graph_partners, source_points, allow_partial,
/// ignore_poses, upright, strict into `texgrid register`'s options.
Status read_register_options(const std::filesystem::path& file, const YAML::Node& node, cli::RegisterOptions& o);

/// `floor:` z_min, z_max, floor_z (auto | metres), resolution, slice_z, local_floor_rise,
/// spill_sigmas, close_gap, fill_gap, storey into `texgrid floor MAPDIR`'s options.
Status read_floor_options(const std::filesystem::path& file, const YAML::Node& node, cli::FloorOptions& o);

/// A localize run's or the sweep's filter and sensor model options: min_particles, max_particles,
/// kld, recovery, global_candidates, update_min_d, update_min_a, max_scans, threads, model, beams,
/// max_range, camera_ess, floorline_scale, floorline_z_rand.
Status read_localize_options(const std::filesystem::path& file, const YAML::Node& node, localize::LocalizerConfig& config,
                             localize::SensorConfig& models);

}  // namespace texgrid::pipeline
