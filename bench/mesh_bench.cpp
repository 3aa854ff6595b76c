// Mesh (and floor map) time and size for both styles on a large map, side by side with the naive
// baselines: blocks without greedy merging (one quad per exposed face, what a plain voxel exporter
// writes) and smooth without adaptivity. Prints a table with the ratios.
//   mesh_bench [MAPDIR]   a built map (e.g. from `texgrid simulate --preset full` + `texgrid build`);
//                         without it, a 12 m x 10 m furnished room scanned through the OpenVDB backend.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <functional>
#include <vector>

#include "testing/floor_mesh_scanned_room.hpp"
#include "pipeline/floor/floor_map.hpp"
#include "pipeline/grid/map_dir.hpp"
#include "pipeline/grid/textured_grid.hpp"
#include "pipeline/mesh/mesh_io.hpp"
#include "pipeline/mesh/voxel_mesher.hpp"

namespace {
using namespace texgrid;

double median_seconds(int runs, const std::function<void()>& fn) {
  std::vector<double> t;
  for (int i = 0; i < runs; ++i) {
    const auto start = std::chrono::steady_clock::now();
    fn();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

pipeline::FrozenGrid synthetic_map() {
  const test::ScannedRoom room(4, 4);
  pipeline::GridConfig config;
  auto grid = pipeline::make_textured_grid(pipeline::Backend::kOpenVdb, config);
  std::uint64_t seed = 1;
  for (const auto& station : room.stations()) {
    formats::Pose3 T = formats::Pose3::Identity();
    T.translation() = station;
    grid->insert_scan(room.scan(station, 150000, 0.002, seed++), T);
  }
  return grid->freeze();
}

struct Row {
  std::string name;
  std::size_t triangles = 0;
  double seconds = 0, ply_mb = 0;
};

Row run(const std::string& name, const std::function<pipeline::MeshResult()>& mesher) {
  Row row{name};
  pipeline::MeshResult result;
  row.seconds = median_seconds(3, [&] { result = mesher(); });
  row.triangles = result.mesh.num_triangles();
  const auto path = std::filesystem::temp_directory_path() / "texgrid_mesh_bench.ply";
  if (pipeline::write_mesh(path, result.mesh)) row.ply_mb = std::filesystem::file_size(path) / 1e6;
  std::filesystem::remove(path);
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  pipeline::FrozenGrid grid;
  if (argc > 1) {
    auto loaded = pipeline::load_map(argv[1]);
    if (!loaded) {
      fmt::print(stderr, "{}\n", loaded.error().message);
      return 2;
    }
    grid = std::move(*loaded);
  } else {
    grid = synthetic_map();
  }
  const pipeline::VoxelSet set = pipeline::voxel_set_of(grid);
  fmt::print("map: {} occupied voxels ({} colored), {} free, resolution {} m\n", grid.occupied().size(),
             grid.colored_count(), grid.free().size(), grid.resolution());

  const std::vector<Row> rows = {
      run("blocks, one quad per face (baseline)", [&] { return pipeline::mesh_blocks(set, {.greedy = false}); }),
      run("blocks, greedy, exact colors", [&] { return pipeline::mesh_blocks(set, {.color_tolerance = 0}); }),
      run("blocks, greedy, colors within 4/255", [&] { return pipeline::mesh_blocks(set, {.color_tolerance = 4}); }),
      run(fmt::format("blocks, greedy, within {}/255 (default)", pipeline::BlockMeshConfig{}.color_tolerance),
          [&] { return pipeline::mesh_blocks(set); }),
      run("blocks, greedy, colors within 16/255", [&] { return pipeline::mesh_blocks(set, {.color_tolerance = 16}); }),
      run("smooth, adaptivity 0 (baseline)", [&] {
        pipeline::SmoothMeshConfig c;
        c.adaptivity = 0.0;
        return pipeline::mesh_smooth(set, c);
      }),
      run("smooth, adaptivity 0.2 (texgrid default)", [&] { return pipeline::mesh_smooth(set); }),
  };
  fmt::print("{:<44} {:>12} {:>10} {:>10}\n", "style", "triangles", "seconds", "PLY MB");
  for (const auto& r : rows) fmt::print("{:<44} {:>12} {:>10.3f} {:>10.1f}\n", r.name, r.triangles, r.seconds, r.ply_mb);
  fmt::print("greedy merging, exact colors: {:.1f}x fewer triangles, {:.2f}x the time of the baseline\n",
             static_cast<double>(rows[0].triangles) / rows[1].triangles, rows[1].seconds / rows[0].seconds);
  fmt::print("greedy merging, default tolerance: {:.1f}x fewer triangles than the baseline, {:.1f}x fewer than exact colors\n",
             static_cast<double>(rows[0].triangles) / rows[3].triangles,
             static_cast<double>(rows[1].triangles) / rows[3].triangles);
  fmt::print("adaptivity 0.2: {:.1f}x fewer triangles, {:.2f}x the time of the baseline\n",
             static_cast<double>(rows[5].triangles) / rows[6].triangles, rows[6].seconds / rows[5].seconds);

  Result<pipeline::FloorMaps> maps = Error{};
  const double floor_s = median_seconds(3, [&] { maps = pipeline::make_floor_maps(grid); });
  if (maps) {
    fmt::print("floor maps: {} x {} cells in {:.3f} s (floor z {:.3f} m)\n", maps->occupancy.width,
               maps->occupancy.height, floor_s, maps->floor_z);
  }
  return 0;
}
