// texgrid build SCANS.yaml -o MAPDIR [--backend openvdb|octomap] [--resolution M] [--max-range M]:
// integrates every scan into a textured occupancy grid and writes MAPDIR (design.md).
// With --shard I/N [--tile-size M --tile J/K]: one shard's contribution, a part file for
// `texgrid merge` (docs/formats.md).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <memory>
#include <string>

#include "cli/command.hpp"
#include "cli/command_table.hpp"
#include "cli/output_guard.hpp"
#include "cli/progress.hpp"
#include "formats/cloud_io.hpp"
#include "formats/scan_set.hpp"
#include "pipeline/grid/grid_part.hpp"
#include "pipeline/grid/grid_part_file.hpp"
#include "pipeline/grid/map_dir.hpp"
#include "pipeline/grid/textured_grid.hpp"

namespace texgrid::cli {
namespace {

struct BuildOptions {
  std::string scans, mapdir, backend = "openvdb";
  pipeline::GridConfig grid;
  std::string shard, tile;  ///< "I/N" (1-based), empty: the whole build
  double tile_size = 0.0;   ///< [m]
};

/// "I/N" with 1 <= I <= N as (I - 1, N); kUsage naming the option otherwise.
Result<std::pair<std::uint32_t, std::uint32_t>> parse_fraction(const std::string& text, const char* option) {
  const auto slash = text.find('/');
  const auto bad = [&] {
    return Error{ErrorCode::kUsage, fmt::format("{} {}: expected I/N with 1 <= I <= N (e.g. 2/4)", option, text)};
  };
  if (slash == std::string::npos) return bad();
  try {
    std::size_t used_i = 0, used_n = 0;
    const unsigned long i = std::stoul(text.substr(0, slash), &used_i), n = std::stoul(text.substr(slash + 1), &used_n);
    if (used_i != slash || used_n != text.size() - slash - 1 || i < 1 || i > n || n > (1u << 20)) return bad();
    return std::pair{static_cast<std::uint32_t>(i - 1), static_cast<std::uint32_t>(n)};
  } catch (const std::exception&) {
    return bad();
  }
}

/// Peak resident memory of this process [MiB] (VmHWM), 0 when /proc is not there.
double peak_memory_mib() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmHWM:") {
      double kib = 0.0;
      status >> kib;
      return kib / 1024.0;
    }
    status.ignore(1 << 12, '\n');
  }
  return 0.0;
}

/// One shard: scans [begin, end) of the set, the voxels of the chosen tiles, into a part file.
int run_build_shard(const BuildOptions& opts, const GlobalOptions& global, const formats::ScanSet& scans,
                    std::vector<pipeline::MapInput> inputs) {
  const auto start = std::chrono::steady_clock::now();
  auto shard = parse_fraction(opts.shard, "--shard");
  if (!shard) return report(shard.error());
  pipeline::TileScope tiles;
  if (!opts.tile.empty() || opts.tile_size > 0.0) {
    if (opts.tile.empty() || !(opts.tile_size > 0.0))
      return report(Error{ErrorCode::kUsage, "--tile J/K and --tile-size M go together"});
    auto tile = parse_fraction(opts.tile, "--tile");
    if (!tile) return report(tile.error());
    const double voxels = std::round(opts.tile_size / opts.grid.resolution);
    if (voxels < 1.0 || voxels > 1e6)
      return report(Error{ErrorCode::kUsage, fmt::format("--tile-size {}: not between one voxel and 10^6 voxels",
                                                         opts.tile_size)});
    tiles = {static_cast<std::int32_t>(voxels), tile->first, tile->second};
  }
  const auto [begin, end] = pipeline::shard_scan_range(scans.scans.size(), shard->first, shard->second);
  std::vector<std::filesystem::path> reads = scan_set_files(opts.scans, scans);
  if (auto st = refuse_overwriting_inputs(opts.mapdir, reads); !st) return report(st);
  pipeline::GridPartBuilder builder(opts.grid, tiles);
  for (std::size_t i = begin; i < end; ++i) {
    const formats::ScanEntry& entry = scans.scans[i];
    const auto path = scans.resolve(entry);
    ProgressBar bar(fmt::format("scan {}/{} {}", i + 1, scans.scans.size(), entry.id), global.quiet);
    auto read = formats::read_scan_cloud(scans, entry, [&](double f) { bar.update(0.5 * f); });
    if (!read) return report(read.error());
    auto file_hash = pipeline::fnv1a64_file(path);
    if (!file_hash) return report(file_hash.error());
    inputs.push_back({path, *file_hash});
    const pipeline::InsertStats stats =
        builder.insert_scan(read->cloud, read->T_world_cloud, [&](double f) { bar.update(0.5 + 0.5 * f); });
    bar.finish();
    spdlog::info("scan {} ({}): {} points, {} rays, {} hit / {} missed voxels, {:.2f} s", entry.id, path.string(),
                 stats.points, stats.rays, stats.voxels_hit, stats.voxels_missed, stats.seconds);
  }
  pipeline::GridPart part{opts.grid, begin, end, scans.scans.size(), tiles, std::move(inputs), builder.voxels()};
  const std::size_t part_bytes = builder.memory_bytes();
  if (Status s = pipeline::write_grid_part(opts.mapdir, part); !s.ok()) return report(s);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  spdlog::info("part {}: scans {}..{} of {}{}: {} voxels; part {:.1f} MiB, peak {:.1f} MiB, {:.1f} s", opts.mapdir,
               begin + 1, end, scans.scans.size(),
               tiles.tile_voxels > 0 ? fmt::format(", tile group {}/{}", tiles.index + 1, tiles.count) : "",
               part.voxels.size(), part_bytes / 1048576.0, peak_memory_mib(), seconds);
  return 0;
}

int run_build(const BuildOptions& opts, const GlobalOptions& global) {
  const auto start = std::chrono::steady_clock::now();
  auto backend = pipeline::parse_backend(opts.backend);
  if (!backend) return report(Error{ErrorCode::kUsage, backend.error().message});
  auto scans = formats::read_scan_set(opts.scans);
  if (!scans) return report(scans.error());
  if (scans->scans.empty()) return report(BadInput(opts.scans + ": no scans"));
  if (auto st = formats::require_known_poses(*scans, opts.scans); !st) return report(st);
  std::vector<pipeline::MapInput> inputs;
  auto hash = pipeline::fnv1a64_file(opts.scans);
  if (!hash) return report(hash.error());
  inputs.push_back({opts.scans, *hash});
  if (!opts.shard.empty()) return run_build_shard(opts, global, *scans, std::move(inputs));
  if (!opts.tile.empty() || opts.tile_size > 0.0)
    return report(Error{ErrorCode::kUsage, "--tile and --tile-size need --shard"});

  auto grid = pipeline::make_textured_grid(*backend, opts.grid);
  std::vector<std::string> written = grid->file_names();
  written.insert(written.end(), {pipeline::kMapYaml, pipeline::kVoxelsPly});
  if (auto st = refuse_overwriting_inputs_in(opts.mapdir, written, scan_set_files(opts.scans, *scans)); !st)
    return report(st);
  std::size_t total_points = 0, total_rays = 0;
  for (std::size_t i = 0; i < scans->scans.size(); ++i) {
    const formats::ScanEntry& entry = scans->scans[i];
    const auto path = scans->resolve(entry);
    ProgressBar bar(fmt::format("scan {}/{} {}", i + 1, scans->scans.size(), entry.id), global.quiet);
    auto read = formats::read_scan_cloud(*scans, entry, [&](double f) { bar.update(0.5 * f); });
    if (!read) return report(read.error());
    auto file_hash = pipeline::fnv1a64_file(path);
    if (!file_hash) return report(file_hash.error());
    inputs.push_back({path, *file_hash});
    // Reading is the first half of the bar, ray casting (reported per million rays) the second.
    const pipeline::InsertStats stats =
        grid->insert_scan(read->cloud, read->T_world_cloud, [&](double f) { bar.update(0.5 + 0.5 * f); });
    bar.finish();
    total_points += stats.points;
    total_rays += stats.rays;
    spdlog::info("scan {} ({}): {} points, {} rays, {} hit / {} missed voxels, {} beyond max range, {:.2f} s",
                 entry.id, path.string(), stats.points, stats.rays, stats.voxels_hit, stats.voxels_missed,
                 stats.beyond_max_range, stats.seconds);
  }
  const pipeline::FrozenGrid frozen = grid->freeze();
  if (Status s = pipeline::write_map(opts.mapdir, *grid, frozen, inputs); !s.ok()) return report(s);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  spdlog::info("map {} ({}, {} m): {} occupied ({} colored), {} free voxels from {} points / {} rays; "
               "grid {:.1f} MiB, peak {:.1f} MiB, {:.1f} s",
               opts.mapdir, opts.backend, opts.grid.resolution, frozen.occupied().size(), frozen.colored_count(),
               frozen.free().size(), total_points, total_rays, grid->memory_bytes() / 1048576.0, peak_memory_mib(),
               seconds);
  return 0;
}

}  // namespace

Command add_build_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub = app.add_subcommand("build", describe_command("build"));
  auto opts = std::make_shared<BuildOptions>();
  sub->add_option("SCANS", opts->scans, "scans.yaml (scan files and scanner -> world poses)")->required();
  sub->add_option("-o,--output", opts->mapdir,
                  "Map folder to write (map.yaml, grid files, voxels.ply); with --shard the part file")
      ->required();
  sub->add_option("--backend", opts->backend, "Grid backend")->check(CLI::IsMember({"openvdb", "octomap"}));
  sub->add_option("--resolution", opts->grid.resolution, "Voxel edge [m]")->check(CLI::PositiveNumber);
  sub->add_option("--max-range", opts->grid.max_range, "Rays longer than this clear space only [m]; 0 = no limit")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--threads", opts->grid.threads, "Worker threads, 0 = all cores")->check(CLI::NonNegativeNumber);
  sub->add_option("--shard", opts->shard,
                  "I/N: build only the I-th of N contiguous runs of the scans, as a part file for `texgrid merge`");
  sub->add_option("--tile-size", opts->tile_size, "With --shard: edge of the spatial tiles [m]")
      ->check(CLI::PositiveNumber);
  sub->add_option("--tile", opts->tile, "With --shard and --tile-size: J/K, keep only the voxels of the J-th of K tile groups");
  return {sub, [opts, &global] { return run_build(*opts, global); }};
}

}  // namespace texgrid::cli
