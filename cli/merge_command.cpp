// texgrid merge PART... -o MAPDIR [--backend openvdb|octomap]: the parts `texgrid build --shard`
// wrote, combined into the map one `texgrid build` of all the scans writes, byte for byte.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <memory>
#include <string>
#include <vector>

#include "cli/command.hpp"
#include "cli/command_table.hpp"
#include "cli/output_guard.hpp"
#include "pipeline/grid/grid_part.hpp"
#include "pipeline/grid/grid_part_file.hpp"
#include "pipeline/grid/map_dir.hpp"
#include "pipeline/grid/textured_grid.hpp"

namespace texgrid::cli {
namespace {

struct MergeOptions {
  std::vector<std::string> parts;
  std::string mapdir, backend = "openvdb";
};

int run_merge(const MergeOptions& opts) {
  auto backend = pipeline::parse_backend(opts.backend);
  if (!backend) return report(Error{ErrorCode::kUsage, backend.error().message});
  std::vector<pipeline::GridPart> parts;
  std::vector<std::filesystem::path> reads;
  for (const std::string& file : opts.parts) {
    auto part = pipeline::read_grid_part(file);
    if (!part) return report(part.error());
    parts.push_back(std::move(*part));
    reads.emplace_back(file);
  }
  auto merged = pipeline::merge_grid_parts(parts, opts.parts);
  if (!merged) return report(merged.error());
  parts.clear();
  if (merged->capped > 0)
    spdlog::warn("{} voxels reached a colour or surface point cap: their sums may differ from a single build's",
                 merged->capped);
  std::vector<std::string> written = pipeline::make_textured_grid(*backend, merged->config)->file_names();
  written.insert(written.end(), {pipeline::kMapYaml, pipeline::kVoxelsPly});
  if (auto st = refuse_overwriting_inputs_in(opts.mapdir, written, reads); !st) return report(st);
  const auto grid = pipeline::make_textured_grid_from(*backend, merged->config, merged->voxels);
  const pipeline::FrozenGrid frozen = grid->freeze();
  if (Status s = pipeline::write_map(opts.mapdir, *grid, frozen, merged->inputs); !s.ok()) return report(s);
  spdlog::info("map {} ({}) from {} parts: {} occupied ({} colored), {} free voxels", opts.mapdir, opts.backend,
               opts.parts.size(), frozen.occupied().size(), frozen.colored_count(), frozen.free().size());
  return 0;
}

}  // namespace

Command add_merge_command(CLI::App& app, const GlobalOptions& /*global*/) {
  auto* sub = app.add_subcommand("merge", describe_command("merge"));
  auto opts = std::make_shared<MergeOptions>();
  sub->add_option("PART", opts->parts, "Part files from `texgrid build --shard` (every shard of one scan set)")
      ->required();
  sub->add_option("-o,--output", opts->mapdir, "Map folder to write (map.yaml, grid files, voxels.ply)")->required();
  sub->add_option("--backend", opts->backend, "Grid backend")->check(CLI::IsMember({"openvdb", "octomap"}));
  return {sub, [opts] { return run_merge(*opts); }};
}

}  // namespace texgrid::cli
