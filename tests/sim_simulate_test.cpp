// `simulate_world` and `texgrid simulate`: the artefacts of the design, the same files for the
// same seed, clear errors for bad world files.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "formats/cloud_io.hpp"
#include "formats/robot_log.hpp"
#include "formats/scan_set.hpp"
#include "sim/simulate.hpp"
#include "testing/sim_fixtures.hpp"
#include "testing/temp_dir.hpp"
#include "testing/texgrid_cli.hpp"

namespace texgrid::sim {
namespace {

namespace fs = std::filesystem;
using texgrid::testing::slurp;
using texgrid::testing::TempDir;
using texgrid::testing::run_shell;


/// Relative path -> contents of every file under dir.
std::map<std::string, std::string> tree(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = slurp(e.path());
  return out;
}

SimConfig tiny_config(std::uint64_t seed) {
  SimConfig c = preset_config("small").value();
  c.scanner.angular_step_deg = 2.0;
  c.robot.max_frames = 4;
  c.robot.camera = c.robot.camera.resized(64, 48);
  c.seed = seed;
  return c;
}

TEST(Simulate, WritesTheDesignArtefactsAndTheyReadBack) {
  World world = testing::box_room();
  world.stations.push_back({Eigen::Vector2d(3.5, 2.0), 1.5, -30.0});
  const TempDir dir("sim_test_artefacts");
  SimConfig config = tiny_config(1);
  config.max_stations = 2;
  auto summary = simulate_world(world, config, dir);
  ASSERT_TRUE(summary.ok()) << summary.error().message;
  ASSERT_EQ(summary->scan_points.size(), 2u);
  auto truth = formats::read_scan_set(dir / "scans_groundtruth.yaml");
  auto initial = formats::read_scan_set(dir / "scans.yaml");
  ASSERT_TRUE(truth.ok()) << truth.error().message;
  ASSERT_TRUE(initial.ok()) << initial.error().message;
  const auto& T = truth->scans[0].T_world_scanner;
  EXPECT_NEAR(T.translation().z(), 1.5, 1e-9);
  EXPECT_NEAR(formats::to_pose2(T).yaw, 20.0 * M_PI / 180.0, 1e-9);
  EXPECT_TRUE(initial->scans[0].T_world_scanner.isApprox(T, 1e-12)) << "the first station defines the frame";
  const auto& T1 = truth->scans[1].T_world_scanner;
  const auto& T1_rough = initial->scans[1].T_world_scanner;
  const Eigen::Vector3d dt = T1_rough.translation() - T1.translation();
  EXPECT_LE(std::abs(dt.x()), 0.3);
  EXPECT_LE(std::abs(dt.y()), 0.3);
  EXPECT_GT(dt.norm(), 1e-4) << "the other initial poses are perturbed";
  const double angle = Eigen::AngleAxisd(T1_rough.linear() * T1.linear().transpose()).angle();
  EXPECT_LE(angle, (5.0 + 2.0) * M_PI / 180.0);
  auto cloud = formats::read_cloud(truth->resolve(truth->scans[0]));
  ASSERT_TRUE(cloud.ok()) << cloud.error().message;
  EXPECT_EQ(cloud->cloud.size(), summary->scan_points[0]);
  EXPECT_TRUE(cloud->cloud.has_colors());
  auto log = formats::read_robot_log(dir / "robot");
  ASSERT_TRUE(log.ok()) << log.error().message;
  EXPECT_EQ(log->scans.size(), 4u);
  EXPECT_EQ(log->images.size(), 4u);
  EXPECT_EQ(log->groundtruth.size(), 4u);
  ASSERT_TRUE(log->camera.has_value());
  EXPECT_EQ(log->camera->width, 64);
  EXPECT_EQ(log->scans[0].ranges.size(), 682u);
  EXPECT_TRUE(fs::exists(dir / "robot" / log->images[3].file) || fs::exists(log->images[3].file));
  EXPECT_GT(fs::file_size(dir / "world.glb"), 1000u);
  EXPECT_EQ(slurp(dir / "world.glb").substr(0, 4), "glTF");
}

TEST(Simulate, SameSeedGivesIdenticalFiles) {
  const World world = testing::box_room();
  const TempDir a("sim_test_seed_a"), b("sim_test_seed_b"), c("sim_test_seed_c");
  ASSERT_TRUE(simulate_world(world, tiny_config(11), a).ok());
  ASSERT_TRUE(simulate_world(world, tiny_config(11), b).ok());
  ASSERT_TRUE(simulate_world(world, tiny_config(12), c).ok());
  const auto ta = tree(a), tb = tree(b), tc = tree(c);
  ASSERT_GE(ta.size(), 12u);
  ASSERT_EQ(ta.size(), tb.size());
  for (const auto& [name, bytes] : ta) EXPECT_TRUE(tb.at(name) == bytes) << name << " differs for the same seed";
  EXPECT_NE(ta.at("scans/scan_00.ply"), tc.at("scans/scan_00.ply"));
  EXPECT_NE(ta.at("robot/log.clf"), tc.at("robot/log.clf"));
  EXPECT_EQ(ta.at("scans.yaml"), tc.at("scans.yaml")) << "one station: the reference pose is exact";
}

TEST(Simulate, UnknownPresetIsAUsageError) {
  auto c = preset_config("huge");
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().code, ErrorCode::kUsage);
}


TEST(SimulateCli, SmallPresetOnTheLab) {
  const TempDir dir("sim_test_cli_lab");
  const std::string cmd = std::string(TEXGRID_BINARY) + " simulate " + TEXGRID_SAMPLE_DATA +
                          "/worlds/lab.yaml -o " + dir.string() + " --seed 3 -q";
  ASSERT_EQ(run_shell(cmd), 0) << cmd;
  auto scans = formats::read_scan_set(dir / "scans.yaml");
  ASSERT_TRUE(scans.ok()) << scans.error().message;
  EXPECT_EQ(scans->scans.size(), 3u);
  auto log = formats::read_robot_log(dir / "robot");
  ASSERT_TRUE(log.ok()) << log.error().message;
  EXPECT_EQ(log->images.size(), 12u);
  EXPECT_TRUE(fs::exists(dir / "world.glb"));
}

TEST(SimulateCli, BadWorldFileNamesFileLineAndField) {
  const TempDir dir("sim_test_cli_bad");
  std::string yaml = testing::kBoxRoomYaml;
  yaml.replace(yaml.find("height: 2.5\n    thickness"), 11, "height: tall");
  { std::ofstream(dir / "bad_world.yaml") << yaml; }
  const std::string cmd = std::string(TEXGRID_BINARY) + " simulate " + (dir / "bad_world.yaml").string() + " -o " +
                          (dir / "out").string() + " 2> " + (dir / "stderr.txt").string();
  EXPECT_EQ(run_shell(cmd), 2);
  const std::string err = slurp(dir / "stderr.txt");
  EXPECT_NE(err.find("bad_world.yaml: line 11: walls[1].height: expected a number"), std::string::npos) << err;
  EXPECT_EQ(run_shell(std::string(TEXGRID_BINARY) + " simulate " + (dir / "bad_world.yaml").string() +
                " -o x --preset huge 2>/dev/null"),
            1);
}

}  // namespace
}  // namespace texgrid::sim
