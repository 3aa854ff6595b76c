// Storeys of a building: storeys.yaml read and written, and end to end on the simulated
// three-storey building (small preset: three stations and 12 robot frames per storey) through the
// texgrid binary: simulate -> build -> floor finds the three floors, each storey's map is scored
// against that storey's true floor plan (floor_mesh_lab_truth.hpp) and shows no other storey's
// walls, against the trivial baseline of one band through the whole building; localize picks the
// storey of the robot log's start.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "formats/grid2d.hpp"
#include "formats/map_server_reader.hpp"
#include "pipeline/floor/floor_io.hpp"
#include "testing/floor_mesh_lab_truth.hpp"
#include "testing/floor_score.hpp"
#include "testing/temp_dir.hpp"
#include "testing/texgrid_cli.hpp"
#include "testing/truth_scene.hpp"

namespace texgrid {
namespace {
namespace fs = std::filesystem;

int texgrid(const std::string& args, const fs::path& log) { return testing::run_texgrid_logged(args, log); }

std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(FloorStoreys, YamlRoundTrip) {
  const texgrid::testing::TempDir temp("storeys_yaml");
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<pipeline::StoreyEntry> in = {{0.02, 0.07, 0.52, -inf, 2.97, 120.5, "storey_0/floor.yaml"},
                                                 {3.22, 3.27, 3.72, 2.97, inf, 98.25, "storey_1/floor.yaml"}};
  ASSERT_TRUE(pipeline::write_storeys_yaml(temp.path() / "storeys.yaml", in).ok());
  const auto out = pipeline::read_storeys_yaml(temp.path() / "storeys.yaml");
  ASSERT_TRUE(out) << out.error().message;
  ASSERT_EQ(out->size(), 2u);
  EXPECT_NEAR((*out)[1].elevation, 3.22, 1e-9);
  EXPECT_NEAR((*out)[1].band_max_z, 3.72, 1e-9);
  EXPECT_TRUE(std::isinf((*out)[0].from_z) && (*out)[0].from_z < 0);
  EXPECT_TRUE(std::isinf((*out)[1].to_z) && (*out)[1].to_z > 0);
  EXPECT_EQ((*out)[1].map, "storey_1/floor.yaml");
}

TEST(FloorStoreys, BadYamlNamesFileLineAndField) {
  const texgrid::testing::TempDir temp("storeys_bad");
  const fs::path file = temp.path() / "storeys.yaml";
  std::ofstream(file) << "storeys:\n  - index: 0\n    elevation: 0.0\n    band: [0.05]\n    from: 0\n    to: 3\n    map: a.yaml\n";
  const auto bad = pipeline::read_storeys_yaml(file);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find(file.string()), std::string::npos) << bad.error().message;
  EXPECT_NE(bad.error().message.find("storeys[0].band"), std::string::npos) << bad.error().message;
  EXPECT_NE(bad.error().message.find("line 2"), std::string::npos) << bad.error().message;
  std::ofstream(file) << "storeys: [";
  EXPECT_FALSE(pipeline::read_storeys_yaml(file));
  std::ofstream(file) << "storeys: []\n";
  EXPECT_FALSE(pipeline::read_storeys_yaml(file));
  EXPECT_FALSE(pipeline::read_storeys_yaml(temp.path() / "missing.yaml"));
}

TEST(FloorStoreys, LocalizeRefusesAMalformedStoreysYaml) {
  const texgrid::testing::TempDir temp("storeys_localize_bad");
  const fs::path log = temp.path() / "log.txt";
  std::ofstream(temp.path() / "storeys.yaml") << "storeys:\n  - index: 0\n    band: [0.05, 0.5]\n";
  EXPECT_EQ(texgrid("localize " + temp.path().string() + " " + temp.path().string() + " -o " + (temp.path() / "out").string(), log), 2);
  EXPECT_NE(slurp(log).find("storeys.yaml: line 2: storeys[0].elevation"), std::string::npos) << slurp(log);
  EXPECT_FALSE(fs::exists(temp.path() / "out"));
}

TEST(FloorStoreys, SimulatedBuildingEndToEnd) {
  const texgrid::testing::TempDir temp("storeys_building");
  const fs::path& dir = temp.path();
  const fs::path log = dir / "log.txt";
  const std::string world_yaml = std::string(TEXGRID_SAMPLE_DATA) + "/worlds/building.yaml";
  const fs::path map = dir / "map";
  // TEXGRID_BUILDING_PRESET=building runs the whole preset (docs/experiments.md); small by default.
  const char* env_preset = std::getenv("TEXGRID_BUILDING_PRESET");
  const std::string preset = env_preset && *env_preset ? env_preset : "small";
  ASSERT_EQ(texgrid("simulate " + world_yaml + " -o " + (dir / "sim").string() + " --preset " + preset + " --seed 1", log), 0)
      << slurp(log);
  ASSERT_EQ(texgrid("build " + (dir / "sim" / "scans_groundtruth.yaml").string() + " -o " + map.string(), log), 0) << slurp(log);
  // The trivial baseline first: one band through the whole building (by hand: no storeys).
  ASSERT_EQ(texgrid("floor " + map.string() + " --z-min 0.05 --z-max 9.5", log), 0) << slurp(log);
  EXPECT_FALSE(fs::exists(map / "storeys.yaml"));
  const auto baseline = formats::read_map_server(map / "floor.yaml");
  ASSERT_TRUE(baseline) << baseline.error().message;
  ASSERT_EQ(texgrid("floor " + map.string(), log), 0) << slurp(log);
  const auto storeys = pipeline::read_storeys_yaml(map / "storeys.yaml");
  ASSERT_TRUE(storeys) << storeys.error().message << "\n" << slurp(log);
  ASSERT_EQ(storeys->size(), 3u) << slurp(map / "storeys.yaml");

  const auto truth_scene = testing::load_truth_scene(world_yaml, dir / "sim", preset);
  ASSERT_TRUE(truth_scene) << truth_scene.error().message;
  const sim::World& world = truth_scene->world;
  const formats::ScanSet& scans = truth_scene->scans;
  const sim::SimConfig& config = truth_scene->preset;
  std::vector<std::size_t> storey_of_scan;  // the stations simulate scanned: the first N of each storey
  std::vector<int> taken(world.storeys.size(), 0);
  for (const auto& station : world.stations)
    if (config.max_stations == 0 || taken[station.storey]++ < config.max_stations) storey_of_scan.push_back(station.storey);
  ASSERT_EQ(scans.scans.size(), storey_of_scan.size());

  std::vector<formats::Grid2D> maps;
  std::vector<test::FloorTruth> truths;
  for (std::size_t k = 0; k < 3; ++k) {
    const double elevation = world.storeys[k].elevation_m;
    EXPECT_NEAR((*storeys)[k].elevation, elevation, 0.06) << "storey " << k;
    auto m = formats::read_map_server(map / (*storeys)[k].map);
    ASSERT_TRUE(m) << m.error().message;
    ASSERT_EQ(m->cells.size(), baseline->cells.size());
    std::vector<formats::Pose3> stations;  // this storey's: the others see it only down the shaft
    for (std::size_t i = 0; i < scans.scans.size(); ++i)
      if (storey_of_scan[i] == k) stations.push_back(scans.scans[i].T_world_scanner);
    truths.push_back(test::true_floor_plan(truth_scene->scene, stations, *m, elevation + 0.05, elevation + 0.5, config.scanner));
    maps.push_back(std::move(m).value());
  }
  for (std::size_t k = 0; k < 3; ++k) {
    std::vector<std::uint8_t> diff;
    const test::FloorScore s = test::score_floor(maps[k], truths[k], diff);
    const test::FloorScore b = test::score_floor(*baseline, truths[k], diff);
    // Other storeys' walls: cells occupied on another storey's plan that are free on this one's.
    std::size_t foreign = 0, shown = 0, shown_by_baseline = 0;
    for (std::size_t c = 0; c < maps[k].cells.size(); ++c) {
      bool elsewhere = false;
      for (std::size_t j = 0; j < 3; ++j) elsewhere = elsewhere || (j != k && truths[j].occupied[c]);
      if (!elsewhere || !truths[k].free[c] || truths[k].solid[c]) continue;
      ++foreign;
      shown += maps[k].cells[c] == formats::Cell::kOccupied;
      shown_by_baseline += baseline->cells[c] == formats::Cell::kOccupied;
    }
    std::cout << "storey " << k << " (floor z " << (*storeys)[k].elevation << " m): IoU occupied " << s.occupied_iou
              << ", free " << s.free_iou << "; one band for the building: occupied " << b.occupied_iou << ", free "
              << b.free_iou << "; other storeys' wall cells " << foreign << ": shown " << shown << ", by the band "
              << shown_by_baseline << "\n";
    EXPECT_GE(s.occupied_iou, 0.8) << "storey " << k;
    EXPECT_GE(s.free_iou, 0.9) << "storey " << k;
    EXPECT_GT(s.occupied_iou, b.occupied_iou + 0.1) << "storey " << k;
    EXPECT_GT(s.free_iou, b.free_iou) << "storey " << k;
    ASSERT_GT(foreign, 100u) << "storey " << k;
    EXPECT_LT(double(shown), 0.02 * foreign) << "storey " << k;
    EXPECT_GT(double(shown_by_baseline), 0.5 * foreign) << "storey " << k;
  }

  // localize: the storey of the log's first ground-truth pose, or the one asked for.
  const fs::path run_log = dir / "localize.txt";
  ASSERT_EQ(texgrid("localize " + map.string() + " " + (dir / "sim" / "robot" / "storey_1").string() + " -o " +
                        (dir / "loc1").string() + " --particles 300 --no-plots",
                    run_log),
            0)
      << slurp(run_log);
  EXPECT_NE(slurp(run_log).find("storey 1 (floor z"), std::string::npos) << slurp(run_log);
  ASSERT_EQ(texgrid("localize " + map.string() + " " + (dir / "sim" / "robot" / "storey_1").string() + " -o " +
                        (dir / "loc2").string() + " --particles 300 --no-plots --storey 2",
                    run_log),
            0)
      << slurp(run_log);
  EXPECT_NE(slurp(run_log).find("storey 2 (floor z"), std::string::npos) << slurp(run_log);
  EXPECT_EQ(texgrid("localize " + map.string() + " " + (dir / "sim" / "robot" / "storey_1").string() + " -o " +
                        (dir / "loc3").string() + " --storey 3",
                    run_log),
            1);  // bad usage: the map has storeys 0..2
  EXPECT_EQ(texgrid("floor " + map.string() + " --storey 3", log), 1);
}

}  // namespace
}  // namespace texgrid
