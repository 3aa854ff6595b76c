// texgrid floor: 2D floor maps (ROS map_server floor.yaml + floor.pgm, and floor_color.png).
//   texgrid floor --from-log LOG [--resolution M] -o MAPDIR   rasterize a laser log with known poses
//   texgrid floor MAPDIR [...]                               from a 3D map (added by the floor stage)
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <limits>
#include <optional>

#include "cli/command.hpp"
#include "cli/command_table.hpp"
#include "cli/floor_options.hpp"
#include "cli/output_guard.hpp"
#include "formats/grid2d.hpp"
#include "formats/robot_log.hpp"
#include "localize/eval/plots.hpp"
#include "localize/laser/log_map.hpp"
#include "pipeline/floor/floor_io.hpp"
#include "pipeline/floor/floor_map.hpp"
#include "pipeline/floor/storeys.hpp"
#include "pipeline/grid/map_dir.hpp"

namespace texgrid::cli {
namespace {

/// [deg] A floor tilted more than this makes the floor map's height band cut through it.
constexpr double kLevelToleranceDeg = 1.0;

namespace fs = std::filesystem;

Status write_floor(const fs::path& dir, const formats::Grid2D& grid) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return BadInput(fmt::format("{}: cannot create the map folder: {}", dir.string(), ec.message()));
  if (auto st = formats::write_map_server(dir / formats::kFloorYaml, dir / "floor.pgm", grid); !st) return st;
  return localize::write_png(dir / "floor_color.png", localize::render_map(grid));
}

int run_from_log(const FloorOptions& o) {
  if (o.out_dir.empty()) return report(Error{ErrorCode::kUsage, "floor --from-log: -o MAPDIR is required"});
  if (!(o.log_map.resolution > 0.0)) return report(Error{ErrorCode::kUsage, "floor: --resolution must be > 0"});
  auto log = formats::read_robot_log(o.from_log);
  if (!log) return report(log.error());
  const std::string written[] = {formats::kFloorYaml, "floor.pgm", "floor_color.png"};
  if (auto st = refuse_overwriting_inputs_in(o.out_dir, written, log->files); !st) return report(st);
  auto grid = localize::map_from_log(*log, o.log_map);
  if (!grid) return report(grid.error());
  if (auto st = write_floor(o.out_dir, *grid); !st) return report(st);
  std::size_t occupied = 0, free = 0;
  for (const auto c : grid->cells) occupied += c == formats::Cell::kOccupied, free += c == formats::Cell::kFree;
  spdlog::info("floor: {} x {} cells at {} m from {} scans: {} occupied, {} free -> {}", grid->width, grid->height,
               grid->resolution, o.log_map.max_scans > 0 ? std::min(o.log_map.max_scans, log->scans.size()) : log->scans.size(), occupied, free, (fs::path(o.out_dir) / formats::kFloorYaml).string());
  return 0;
}

/// [m] A pose this far below a storey's floor (a robot's base on it, a floor estimate off by a
/// voxel) still counts as on that storey.
constexpr double kStoreyTolerance = 0.25;

/// With two or more storeys: every storey's maps into MAPDIR/storey_K/ and MAPDIR/storeys.yaml.
Status write_storey_maps(const fs::path& mapdir, const pipeline::FrozenGrid& grid, const pipeline::FloorConfig& base,
                         const std::vector<pipeline::StoreyFloor>& storeys) {
  std::vector<pipeline::StoreyEntry> entries;
  for (std::size_t k = 0; k < storeys.size(); ++k) {
    pipeline::FloorConfig config = base;
    config.floor_z = storeys[k].floor_z;
    auto maps = pipeline::make_floor_maps(grid, config);
    if (!maps) return maps.error();
    const std::string folder = fmt::format("storey_{}", k);
    std::error_code ec;
    fs::create_directories(mapdir / folder, ec);
    if (ec) return BadInput(fmt::format("{}: cannot create the folder: {}", (mapdir / folder).string(), ec.message()));
    auto written = pipeline::write_floor_maps(mapdir / folder, *maps);
    if (!written) return written.error();
    pipeline::StoreyEntry e;
    e.elevation = storeys[k].floor_z;
    e.band_min_z = maps->band_min_z, e.band_max_z = maps->band_max_z;
    e.from_z = k == 0 ? -std::numeric_limits<double>::infinity() : storeys[k].floor_z - kStoreyTolerance;
    e.to_z = k + 1 < storeys.size() ? storeys[k + 1].floor_z - kStoreyTolerance : std::numeric_limits<double>::infinity();
    e.area_m2 = storeys[k].area_m2;
    e.map = folder + "/" + formats::kFloorYaml;
    entries.push_back(e);
    spdlog::info("floor: storey {}: floor z = {:.3f} m ({:.1f} m^2), band z {:.3f}..{:.3f} m: {} occupied, {} free -> {}", k,
                 e.elevation, e.area_m2, e.band_min_z, e.band_max_z, maps->stats.occupied_cells, maps->stats.free_cells,
                 (mapdir / e.map).string());
  }
  return pipeline::write_storeys_yaml(mapdir / pipeline::kStoreysYaml, entries);
}

/// 3D mode: MAPDIR -> floor.yaml/.pgm, floor_prob, slice, floor_color.png, floor_height into MAPDIR
/// (of the lowest floor, or of --storey N), plus storey_K/ and storeys.yaml for a building.
int run_from_map(const FloorOptions& o) {
  pipeline::FloorConfig config = o.floor;
  auto grid = pipeline::load_map(o.map_dir);
  if (!grid) return report(grid.error());
  std::vector<pipeline::StoreyFloor> storeys;
  if (o.storey || !o.band_by_hand) storeys = pipeline::find_storeys(*grid, o.storeys);
  if (o.storey) {
    if (*o.storey < 0 || *o.storey >= static_cast<int>(storeys.size()))
      return report(Error{ErrorCode::kUsage, fmt::format("floor: --storey {}: the map has {} storey(s), 0..{}", *o.storey,
                                                         storeys.size(), static_cast<int>(storeys.size()) - 1)});
    config.floor_z = storeys[static_cast<std::size_t>(*o.storey)].floor_z;
  }
  // The floor stage adds its maps beside the 3D map's files (design.md), never over them.
  const std::string floor_files[] = {formats::kFloorYaml, "floor.pgm", "floor_prob.yaml", "floor_prob.pgm",
                                     "slice.yaml", "slice.pgm", "floor_color.png", "floor_height.png",
                                     "floor_height.yaml", "floor_height_view.png", "floor_prob_view.png",
                                     pipeline::kStoreysYaml};
  if (auto st = refuse_overwriting_inputs_in(o.map_dir, floor_files, map_dir_files(o.map_dir), "MAPDIR"); !st)
    return report(st);
  auto maps = pipeline::make_floor_maps(*grid, config);
  if (!maps) {
    if (maps.error().message.find("no plane within") != std::string::npos)
      spdlog::warn("floor: the map may not be level (RGB-D and handheld poses are not gravity-aligned): "
                   "`texgrid register --level` rotates the registered map so that its floor is z = 0");
    return report(maps.error());
  }
  if (maps->plane) {
    spdlog::info("floor: z = {:.3f} m (RANSAC: {} of {} voxels, tilt {:.2f} deg)", maps->floor_z, maps->plane->inliers,
                 maps->plane->candidates, maps->plane->tilt_deg);
    if (maps->plane->tilt_deg > kLevelToleranceDeg)
      spdlog::warn("floor: the map is not level: its floor is tilted {:.2f} deg (`texgrid register --level` rotates the "
                   "registered map so that the floor is z = 0)", maps->plane->tilt_deg);
  }
  auto written = pipeline::write_floor_maps(o.map_dir, *maps);
  if (!written) return report(written.error());
  const auto& st = maps->stats;
  spdlog::info("floor: clean-up: {} spill cells freed, {} wall-hole cells closed, {} streak cells filled; {} tiles with a raised local floor",
               st.spill_cells, st.closed_cells, st.filled_free_cells, st.raised_floor_tiles);
  if (!o.storey && storeys.size() >= 2) {
    if (auto st2 = write_storey_maps(o.map_dir, *grid, config, storeys); !st2) return report(st2);
    written->push_back(pipeline::kStoreysYaml);
  }
  const auto& g = maps->occupancy;
  spdlog::info("floor: {} x {} cells at {} m, band z {:.3f}..{:.3f} m: {} occupied, {} free, {} unknown -> {} in {}",
               g.width, g.height, g.resolution, maps->band_min_z, maps->band_max_z, maps->stats.occupied_cells,
               maps->stats.free_cells, maps->stats.unknown_cells, fmt::join(*written, " "), o.map_dir);
  return 0;
}

}  // namespace

Command add_floor_command(CLI::App& app, const GlobalOptions& /*global*/) {
  auto* sub = app.add_subcommand("floor", describe_command("floor"));
  auto opts = std::make_shared<FloorOptions>();
  add_floor_options(*sub, *opts);
  return {sub, [opts, sub] {
            if (!opts->from_log.empty()) return run_from_log(*opts);
            if (opts->map_dir.empty()) return report(Error{ErrorCode::kUsage, "floor: give MAPDIR or --from-log LOG"});
            if (auto st = finish_floor_options(*sub, *opts); !st) return report(st);
            return run_from_map(*opts);
          }};
}

}  // namespace texgrid::cli
