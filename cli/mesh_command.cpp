// texgrid mesh MAPDIR -o FILE [--style blocks|smooth] [--points]: a mesh (or a colored cloud of the
// voxel centres) of the occupied voxels of a built map, either backend.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <memory>

#include "cli/command.hpp"
#include "cli/command_table.hpp"
#include "cli/output_guard.hpp"
#include "formats/cloud_io.hpp"
#include "pipeline/grid/map_dir.hpp"
#include "pipeline/mesh/mesh_io.hpp"
#include "pipeline/mesh/voxel_mesher.hpp"

namespace texgrid::cli {
namespace fs = std::filesystem;

Command add_mesh_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub = app.add_subcommand("mesh", describe_command("mesh"));
  struct Options {
    std::string mapdir, output, style = "blocks";
    bool points = false, no_merge = false;
    double adaptivity = pipeline::SmoothMeshConfig{}.adaptivity;
    int smoothing = pipeline::SmoothMeshConfig{}.smoothing_steps;
    int color_tolerance = pipeline::BlockMeshConfig{}.color_tolerance;
  };
  auto opts = std::make_shared<Options>();
  sub->add_option("MAPDIR", opts->mapdir, "Map folder written by `texgrid build`")->required();
  sub->add_option("-o,--output", opts->output, "Mesh file: .ply (binary, vertex colors), .obj (+ .mtl), .glb, .stl; "
                                               "with --points a cloud file (.ply .pcd .xyz)")->required();
  sub->add_option("--style", opts->style, "blocks: voxel faces, greedy-merged; smooth: OpenVDB level-set surface")
      ->check(CLI::IsMember({"blocks", "smooth"}))
      ->capture_default_str();
  sub->add_flag("--points", opts->points, "Write the occupied voxel centres as a colored point cloud instead");
  sub->add_flag("--no-merge", opts->no_merge, "blocks: one quad per exposed voxel face (no greedy merging)");
  sub->add_option("--color-tolerance", opts->color_tolerance,
                  "blocks: merge faces whose r, g, b differ by at most this (0..255) from the merged rectangle's first; 0: exact")
      ->check(CLI::Range(0, 255))
      ->capture_default_str();
  sub->add_option("--adaptivity", opts->adaptivity, "smooth: OpenVDB adaptivity in [0, 1]")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  sub->add_option("--smoothing", opts->smoothing, "smooth: level-set smoothing passes")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  return {sub, [opts, &global] {
            (void)global;
            const auto start = std::chrono::steady_clock::now();
            auto grid = pipeline::load_map(opts->mapdir);
            if (!grid) return report(grid.error());
            const auto inputs = map_dir_files(opts->mapdir);
            std::vector<fs::path> outputs = {opts->output};
            if (outputs[0].extension() == ".obj") outputs.push_back(fs::path(opts->output).replace_extension(".mtl"));
            for (const auto& file : outputs)
              if (auto st = refuse_overwriting_inputs(file, inputs); !st) return report(st);
            if (opts->points) {
              const formats::ColorCloud cloud = pipeline::voxel_centres(*grid);
              if (auto st = formats::write_cloud(opts->output, cloud); !st) return report(st);
              spdlog::info("wrote {} voxel centres to {}", cloud.size(), opts->output);
              return 0;
            }
            auto style = pipeline::parse_mesh_style(opts->style);
            if (!style) return report(style.error());
            pipeline::MeshConfig config;
            config.style = *style;
            config.blocks.greedy = !opts->no_merge;
            config.blocks.color_tolerance = opts->color_tolerance;
            config.smooth.adaptivity = opts->adaptivity;
            config.smooth.smoothing_steps = opts->smoothing;
            const pipeline::MeshResult result = pipeline::mesh_grid(*grid, config);
            if (result.mesh.triangles.empty()) return report(StageFailed(fmt::format("{}: the map has no occupied voxels to mesh", opts->mapdir)));
            if (auto st = pipeline::write_mesh(opts->output, result.mesh); !st) return report(st);
            const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            spdlog::info("{} mesh: {} voxels -> {} triangles, {} vertices -> {} ({:.2f} s)", opts->style,
                         result.stats.voxels, result.stats.triangles, result.mesh.vertices.size(), opts->output, seconds);
            if (result.stats.uncolored_vertices > 0)
              spdlog::warn("{} vertices had no occupied voxel nearby and are gray", result.stats.uncolored_vertices);
            return 0;
          }};
}

}  // namespace texgrid::cli
