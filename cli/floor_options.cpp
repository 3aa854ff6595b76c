#include "cli/floor_options.hpp"

#include <fmt/format.h>

#include <cstdlib>

namespace texgrid::cli {

Result<std::optional<double>> parse_floor_z(const std::string& text) {
  if (text == "auto") return std::optional<double>{};
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size())
    return Error{ErrorCode::kUsage, fmt::format("floor: --floor-z expects 'auto' or metres, got '{}'", text)};
  return std::optional<double>{value};
}

void add_floor_options(CLI::App& sub, FloorOptions& o) {
  sub.add_option("MAPDIR", o.map_dir, "3D map folder (map.yaml) to cut the floor map from");
  sub.add_option("--from-log", o.from_log, "Laser log with known poses (log dir, .clf, .log, .gz)");
  sub.add_option("-o,--output", o.out_dir, "Output map folder (with --from-log)");
  sub.add_option("--resolution", o.log_map.resolution, "Cell size [m] (MAPDIR: default the grid's)")->capture_default_str();
  sub.add_option("--z-min", o.floor.z_min, "MAPDIR: bottom of the obstacle band above the floor [m]")->capture_default_str();
  sub.add_option("--z-max", o.floor.z_max, "MAPDIR: top of the band above the floor (robot height) [m]")->capture_default_str();
  sub.add_option("--floor-z", o.floor_z, "MAPDIR: floor height [m, world z] or 'auto' (RANSAC)")->capture_default_str();
  sub.add_option("--local-floor-rise", o.floor.local_floor.max_rise_m,
                 "MAPDIR: a 1 m tile's floor may lie this far above the global floor (registration offsets/tilt) [m]; 0: off")
      ->capture_default_str();
  sub.add_option("--spill-sigmas", o.floor.spill_sigmas,
                 "MAPDIR: a face's front cell whose points fit an even split at this many sigmas is range-noise spill; -1: off")
      ->capture_default_str();
  sub.add_option("--close-gap", o.floor.close_gap_m, "MAPDIR: close holes in walls up to this wide [m]; 0: off")
      ->capture_default_str();
  sub.add_option("--fill-gap", o.floor.fill_free_gap_m,
                 "MAPDIR: unknown streaks up to this wide between free cells become free [m]; 0: off")
      ->capture_default_str();
  sub.add_option("--storey", o.storey,
                 "MAPDIR: only the map of storey N (0 = lowest; default: every storey found, see storeys.yaml)");
  sub.add_option("--slice-z", o.slice_z, "MAPDIR: also write slice.yaml/.pgm, the horizontal slice this high above the floor [m]");
  sub.add_option("--max-range", o.log_map.max_range, "Readings at or beyond are no return [m]; 0: the log's");
  sub.add_option("--max-scans", o.log_map.max_scans, "Use only the first N scans; 0: all");
}

Status finish_floor_options(const CLI::App& sub, FloorOptions& o) {
  auto floor_z = parse_floor_z(o.floor_z);
  if (!floor_z) return floor_z.error();
  o.floor.floor_z = *floor_z;
  if (sub.count("--resolution") > 0) o.floor.resolution = o.log_map.resolution;
  o.floor.slice_z = o.slice_z;
  o.band_by_hand = sub.count("--z-min") > 0 || sub.count("--z-max") > 0 || o.floor.floor_z.has_value();
  return {};
}

}  // namespace texgrid::cli
