// End to end on the simulated lab (small preset): simulate -> build -> floor -> mesh through the
// texgrid binary. The floor map, read back as map_server reads it, is scored against the world's
// true floor plan in the area the three scanner stations see (floor_mesh_lab_truth.hpp); the
// issue's target is occupied and free IoU >= 0.9.
// A PGM of the disagreements is left in the temp folder.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "testing/floor_mesh_lab_truth.hpp"
#include "testing/floor_score.hpp"
#include "testing/temp_dir.hpp"
#include "testing/texgrid_cli.hpp"
#include "testing/truth_scene.hpp"
#include "formats/grid2d.hpp"
#include "formats/map_server_reader.hpp"

namespace texgrid {
namespace {
namespace fs = std::filesystem;

int texgrid(const std::string& args, const fs::path& log) { return testing::run_texgrid_logged(args, log); }

void write_pgm(const fs::path& path, const formats::Grid2D& map, const std::vector<std::uint8_t>& gray) {
  std::ofstream out(path, std::ios::binary);
  out << "P5\n" << map.width << " " << map.height << "\n255\n";
  for (int iy = map.height - 1; iy >= 0; --iy) out.write(reinterpret_cast<const char*>(&gray[std::size_t(iy) * map.width]), map.width);
}

TEST(FloorMeshLab, SimulatedLabEndToEnd) {
  const texgrid::testing::TempDir temp("floor_lab");
  const fs::path& dir = temp.path();
  const fs::path log = dir / "log.txt";
  const std::string world_yaml = std::string(TEXGRID_SAMPLE_DATA) + "/worlds/lab.yaml";
  ASSERT_EQ(texgrid("simulate " + world_yaml + " -o " + (dir / "sim").string() + " --preset small --seed 1", log), 0) << log;
  ASSERT_EQ(texgrid("build " + (dir / "sim" / "scans_groundtruth.yaml").string() + " -o " + (dir / "map").string(), log), 0) << log;
  ASSERT_EQ(texgrid("floor " + (dir / "map").string(), log), 0) << log;
  EXPECT_FALSE(fs::exists(dir / "map" / "storeys.yaml")) << "one floor: today's outputs only";
  const auto map = formats::read_map_server(dir / "map" / "floor.yaml");
  ASSERT_TRUE(map) << map.error().message;

  const auto scene = testing::load_truth_scene(world_yaml, dir / "sim", "small");
  ASSERT_TRUE(scene) << scene.error().message;
  std::vector<formats::Pose3> stations;
  for (const auto& scan : scene->scans.scans) stations.push_back(scan.T_world_scanner);
  const auto truth = test::true_floor_plan(scene->scene, stations, *map, 0.05, 0.5, scene->preset.scanner);

  std::vector<std::uint8_t> diff;
  const test::FloorScore s = test::score_floor(*map, truth, diff);
  write_pgm(dir / "iou_diff.pgm", *map, diff);
  std::size_t t_occ = 0, t_free = 0;
  for (std::size_t c = 0; c < map->cells.size(); ++c) t_occ += truth.occupied[c], t_free += truth.free[c];
  std::cout << "lab floor vs true plan in the scanned area (" << t_occ << " occupied, " << t_free
            << " free cells): IoU occupied " << s.occupied_iou << " (missed " << s.occupied_missed << ", extra "
            << s.occupied_extra << "), free " << s.free_iou << " (missed " << s.free_missed << ", extra " << s.free_extra
            << "); diff image " << (dir / "iou_diff.pgm").string() << "\n";
  ASSERT_GT(t_occ, 800u);
  ASSERT_GT(t_free, 20000u);
  EXPECT_GE(s.free_iou, 0.9);      // the target; measured 0.98
  EXPECT_GE(s.occupied_iou, 0.9);  // the target; measured 0.92 (45 face cells missed, 25 extra)

  ASSERT_EQ(texgrid("mesh " + (dir / "map").string() + " -o " + (dir / "lab.glb").string(), log), 0) << log;
  ASSERT_EQ(texgrid("mesh " + (dir / "map").string() + " -o " + (dir / "lab.ply").string() + " --style smooth", log), 0) << log;
}

}  // namespace
}  // namespace texgrid
