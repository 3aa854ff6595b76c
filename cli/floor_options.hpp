#pragma once
// The options of `texgrid floor` and their parsing. The runner's floor stage is read into the
// same FloorConfig and typed back into these options.
#include <CLI/CLI.hpp>

#include <optional>
#include <string>

#include "formats/status.hpp"
#include "localize/laser/log_map.hpp"
#include "pipeline/floor/floor_map.hpp"
#include "pipeline/floor/storeys.hpp"

namespace texgrid::cli {

struct FloorOptions {
  std::string map_dir;   ///< positional: a 3D map folder (3D mode)
  std::string from_log;  ///< --from-log: a laser log with known poses (2D mode)
  std::string out_dir;
  localize::LogMapConfig log_map;
  // 3D mode (MAPDIR)
  pipeline::FloorConfig floor;  ///< finish_floor_options sets floor_z, resolution and slice_z
  std::string floor_z = "auto";
  bool band_by_hand = false;  ///< --z-min, --z-max or a --floor-z number: one map, no storeys
  std::optional<int> storey;  ///< --storey N: one map, of that storey
  std::optional<double> slice_z;
  pipeline::StoreyConfig storeys;
};

/// "auto" (nullopt) or a height in metres; a usage error naming --floor-z otherwise.
Result<std::optional<double>> parse_floor_z(const std::string& text);

/// Adds the options and the MAPDIR positional to the subcommand, bound to `o`.
void add_floor_options(CLI::App& sub, FloorOptions& o);

/// What parsing leaves to be combined: --floor-z, --resolution (MAPDIR: only when given) and
/// --slice-z into `o.floor`, and whether the band was set by hand.
Status finish_floor_options(const CLI::App& sub, FloorOptions& o);

}  // namespace texgrid::cli
