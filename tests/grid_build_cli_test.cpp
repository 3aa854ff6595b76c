// `texgrid build` end to end on scans made in the test: MAPDIR contents, both backends loading
// to the same map, exit codes for bad input.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

#include "formats/cloud_io.hpp"
#include "formats/scan_set.hpp"
#include "pipeline/grid/map_dir.hpp"
#include "testing/temp_dir.hpp"
#include "testing/grid_scenes.hpp"

namespace texgrid::pipeline {
namespace {

class BuildCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    std::filesystem::create_directories(dir_ / "scans");
    formats::ScanSet set;
    set.base_dir = dir_;
    const Eigen::Vector3d stations[] = {{-1.0, 0.5, 1.2}, {1.2, -0.4, 1.4}};
    for (int i = 0; i < 2; ++i) {
      const std::string id = "scan_0" + std::to_string(i);
      const auto cloud = testing::scan_room(testing::AnalyticBoxRoom{}, stations[i], 15000, 0.006, 40 + i);
      ASSERT_TRUE(formats::write_cloud(dir_ / "scans" / (id + ".ply"), cloud).ok());
      set.scans.push_back({id, "scans/" + id + ".ply", testing::at(stations[i])});
    }
    ASSERT_TRUE(formats::write_scan_set(dir_ / "scans.yaml", set).ok());
  }

  int build(const std::string& args, bool quiet = true) const {
    const std::string cmd = std::string(TEXGRID_BINARY) + (quiet ? " -q" : "") + " build " + args + " > " +
                            (dir_ / "log.txt").string() + " 2>&1";
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  testing::TempDir dir_{"build_cli"};
};

TEST_F(BuildCommand, BothBackendsWriteMapsThatLoadToTheSameGrid) {
  const auto scans = (dir_ / "scans.yaml").string();
  ASSERT_EQ(build(scans + " -o " + (dir_ / "map_vdb").string()), 0);
  ASSERT_EQ(build(scans + " -o " + (dir_ / "map_oct").string() + " --backend octomap --max-range 20"), 0);
  for (const char* f : {"map.yaml", "grid.vdb", "voxels.ply"}) EXPECT_TRUE(std::filesystem::exists(dir_ / "map_vdb" / f)) << f;
  for (const char* f : {"map.yaml", "grid_textured.ot", "grid.ot", "grid.bt", "voxels.ply"}) {
    EXPECT_TRUE(std::filesystem::exists(dir_ / "map_oct" / f)) << f;
  }
  const YAML::Node yaml = YAML::LoadFile((dir_ / "map_vdb" / "map.yaml").string());
  EXPECT_EQ(yaml["backend"].as<std::string>(), "openvdb");
  EXPECT_DOUBLE_EQ(yaml["resolution"].as<double>(), 0.05);
  EXPECT_DOUBLE_EQ(yaml["occupancy"]["prob_hit"].as<double>(), 0.7);
  ASSERT_EQ(yaml["inputs"].size(), 3u);  // scans.yaml + 2 scans
  EXPECT_EQ(yaml["inputs"][0]["fnv1a64"].as<std::string>(), *fnv1a64_file(dir_ / "scans.yaml"));

  auto vdb = load_map(dir_ / "map_vdb");
  auto oct = load_map(dir_ / "map_oct");
  ASSERT_TRUE(vdb.ok()) << vdb.error().message;
  ASSERT_TRUE(oct.ok()) << oct.error().message;
  EXPECT_GT(vdb->occupied().size(), 10000u);
  EXPECT_TRUE(*vdb == *oct);  // rays are < 20 m here, so --max-range 20 changes nothing
  EXPECT_EQ(yaml["voxels"]["occupied"].as<std::size_t>(), vdb->occupied().size());
  auto ply = formats::read_cloud(dir_ / "map_vdb" / "voxels.ply");
  ASSERT_TRUE(ply.ok()) << ply.error().message;
  EXPECT_EQ(ply->cloud.size(), vdb->occupied().size());
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Each scan's bar runs to 100 % (stderr is a file here: a line per 10 %), nothing at all with -q.
TEST_F(BuildCommand, ProgressPerScanUnlessQuiet) {
  const auto scans = (dir_ / "scans.yaml").string();
  ASSERT_EQ(build(scans + " -o " + (dir_ / "m1").string(), false), 0);
  const std::string log = read_text(dir_ / "log.txt");
  for (const char* line : {"scan 1/2 scan_00 100%", "scan 2/2 scan_01 100%", "scan 2/2 scan_01 50%"}) {
    EXPECT_NE(log.find(line), std::string::npos) << line << " not in:\n" << log;
  }
  ASSERT_EQ(build(scans + " -o " + (dir_ / "m2").string(), true), 0);
  EXPECT_EQ(read_text(dir_ / "log.txt").find("scan 1/2"), std::string::npos);
  // Quiet means silent on both streams, on both backends (OctoMap's binary writer prints " done.").
  EXPECT_EQ(read_text(dir_ / "log.txt"), "");
  ASSERT_EQ(build(scans + " -o " + (dir_ / "m3").string() + " --backend octomap", true), 0);
  EXPECT_EQ(read_text(dir_ / "log.txt"), "");
}

TEST_F(BuildCommand, BadInputsGiveTheDesignExitCodes) {
  EXPECT_EQ(build((dir_ / "missing.yaml").string() + " -o " + (dir_ / "m").string()), 2);
  EXPECT_EQ(build((dir_ / "scans.yaml").string() + " -o " + (dir_ / "m").string() + " --backend leveldb"), 1);
  EXPECT_EQ(build((dir_ / "scans.yaml").string() + " -o " + (dir_ / "m").string() + " --resolution -1"), 1);
  std::filesystem::remove(dir_ / "scans" / "scan_01.ply");
  EXPECT_EQ(build((dir_ / "scans.yaml").string() + " -o " + (dir_ / "m").string()), 2);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "m" / "map.yaml"));
}

// End to end on the simulated lab (sim issue): both backends agree on >= 99% of the occupied
// voxels and on their colors within 1/255 on average; the map spans the lab. At 10 cm to keep the
// suite fast (the 5 cm agreement is checked on the synthetic room in grid_backends_test).
TEST_F(BuildCommand, SimulatedLabBuildsTheSameMapWithBothBackends) {
  const auto world = std::filesystem::path(TEXGRID_SAMPLE_DATA) / "worlds" / "lab.yaml";
  if (!std::filesystem::exists(world)) GTEST_SKIP() << world << " missing";
  const std::string sim = std::string(TEXGRID_BINARY) + " -q simulate " + world.string() + " -o " +
                          (dir_ / "lab").string() + " --preset small --seed 3 > /dev/null 2>&1";
  ASSERT_EQ(std::system(sim.c_str()), 0);
  const auto scans = (dir_ / "lab" / "scans_groundtruth.yaml").string();
  ASSERT_EQ(build(scans + " -o " + (dir_ / "lab_vdb").string() + " --resolution 0.1"), 0);
  ASSERT_EQ(build(scans + " -o " + (dir_ / "lab_oct").string() + " --resolution 0.1 --backend octomap"), 0);
  auto vdb = load_map(dir_ / "lab_vdb");
  auto oct = load_map(dir_ / "lab_oct");
  ASSERT_TRUE(vdb.ok() && oct.ok());
  std::size_t agree = 0;
  double color_error = 0.0;
  for (const OccupiedVoxel& v : vdb->occupied()) {
    const auto i = oct->find(v.key);
    if (!i) continue;
    ++agree;
    const auto a = v.mean_color(), b = oct->occupied()[*i].mean_color();
    ASSERT_EQ(a.has_value(), b.has_value());
    if (a) color_error += std::abs(a->r - b->r) + std::abs(a->g - b->g) + std::abs(a->b - b->b);
  }
  ASSERT_GT(vdb->occupied().size(), 10000u);
  EXPECT_DOUBLE_EQ(vdb->resolution(), 0.1);
  EXPECT_GE(static_cast<double>(agree) / vdb->occupied().size(), 0.99);
  EXPECT_LE(color_error / (3.0 * agree), 1.0);
  EXPECT_GE(static_cast<double>(vdb->colored_count()) / vdb->occupied().size(), 0.99);
  const Eigen::Vector3d size = vdb->bounds().max - vdb->bounds().min;
  EXPECT_GT(size.x(), 5.0);
  EXPECT_GT(size.y(), 5.0);
  EXPECT_GT(size.z(), 2.0);
  EXPECT_LT(size.z(), 4.0);
}

}  // namespace
}  // namespace texgrid::pipeline
