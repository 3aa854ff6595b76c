// texgrid floor --from-log, localize and eval end to end, and their answers to bad inputs.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "formats/robot_log.hpp"
#include "localize_fixtures.hpp"

namespace texgrid::localize {
namespace {

namespace fs = std::filesystem;

int texgrid(const std::string& args) {
  const int status = std::system((std::string(TEXGRID_BINARY) + " -q " + args + " 2>/dev/null").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

nlohmann::json read_json(const fs::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

class LocalizeCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("texgrid_localize_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    // A simulated run whose scans carry the true poses (the map is built from them); localize
    // then degrades the odometry itself.
    const auto world = fixtures::make_world();
    auto log = fixtures::make_run(world, 31);
    for (std::size_t i = 0; i < log.scans.size(); ++i) {
      const auto p = formats::to_pose2(log.groundtruth[i].pose);
      log.scans[i].robot_pose = p;
      log.scans[i].laser_pose = formats::compose(p, {0.1, 0.0, 0.0});
    }
    ASSERT_TRUE(formats::write_robot_log(dir_ / "run", log).ok());
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static fs::path dir_;
};
fs::path LocalizeCli::dir_;

TEST_F(LocalizeCli, FloorLocalizeEval) {
  ASSERT_EQ(texgrid("floor --from-log " + (dir_ / "run").string() + " -o " + (dir_ / "map").string()), 0);
  for (const char* f : {"floor.yaml", "floor.pgm", "floor_color.png"}) EXPECT_TRUE(fs::exists(dir_ / "map" / f)) << f;
  const auto out = dir_ / "out";
  ASSERT_EQ(texgrid("localize " + (dir_ / "map").string() + " " + (dir_ / "run").string() +
                    " --sensor laser --particles 300 --odom-noise 0.05,0.05,0.02 --seed 4 -o " + out.string()),
            0);
  for (const char* f : {"trajectory_best.tum", "trajectory_mean.tum", "summary.json", "plots/trajectories.png"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  const auto summary = read_json(out / "summary.json");
  EXPECT_TRUE(summary["odometry_degraded"].get<bool>());
  EXPECT_EQ(summary["particles"].size(), summary["updates"].get<std::size_t>());
  EXPECT_GT(summary["errors"]["dead_reckoning"]["max_xy_m"].get<double>(), 0.3);
  EXPECT_LE(summary["errors"]["best"]["mean_xy_m"].get<double>(), 0.10);

  const auto json_out = dir_ / "eval.json";
  ASSERT_EQ(texgrid("eval " + (out / "trajectory_best.tum").string() + " " + (dir_ / "run/groundtruth.tum").string() +
                    " --json > " + json_out.string()),
            0);
  const auto eval = read_json(json_out);
  EXPECT_NEAR(eval["mean_xy_m"].get<double>(), summary["errors"]["best"]["mean_xy_m"].get<double>(), 1e-3);
  EXPECT_GT(eval["matched"].get<int>(), 20);
}

TEST_F(LocalizeCli, BadInputs) {
  const auto run = (dir_ / "run").string();
  // Missing map, missing log, malformed log line, unknown model / sensor / camera gap scoring, missing -o.
  EXPECT_EQ(texgrid("localize " + (dir_ / "nomap").string() + " " + run + " -o " + (dir_ / "o1").string()), 2);
  ASSERT_EQ(texgrid("floor --from-log " + run + " -o " + (dir_ / "map2").string()), 0);
  const auto map = (dir_ / "map2").string();
  EXPECT_EQ(texgrid("localize " + map + " " + (dir_ / "nolog.clf").string() + " -o " + (dir_ / "o2").string()), 2);
  {
    std::ofstream bad(dir_ / "bad.clf");
    bad << "ODOM 0 0 0 0 0 0 1.0 host 1.0\nFLASER 3 1.0 2.0\n";
  }
  EXPECT_EQ(texgrid("localize " + map + " " + (dir_ / "bad.clf").string() + " -o " + (dir_ / "o3").string()), 2);
  EXPECT_EQ(texgrid("floor --from-log " + (dir_ / "bad.clf").string() + " -o " + (dir_ / "o4").string()), 2);
  EXPECT_EQ(texgrid("localize " + map + " " + run + " --model nope -o " + (dir_ / "o5").string()), 1);
  EXPECT_EQ(texgrid("localize " + map + " " + run + " --sensor sonar -o " + (dir_ / "o6").string()), 1);
  EXPECT_EQ(texgrid("localize " + map + " " + run + " --sensor camera --camera-gaps blur -o " + (dir_ / "o6").string()), 1);
  EXPECT_EQ(texgrid("localize " + map + " " + run), 1);
  EXPECT_EQ(texgrid("localize " + map + " " + run + " --odom-noise 1,2 -o " + (dir_ / "o7").string()), 1);
  EXPECT_EQ(texgrid("floor --from-log " + run), 1);
  EXPECT_EQ(texgrid("eval " + (dir_ / "none.tum").string() + " " + (dir_ / "run/groundtruth.tum").string()), 2);
  EXPECT_FALSE(fs::exists(dir_ / "o3" / "summary.json"));
}

TEST_F(LocalizeCli, RealBuilding) {
  const fs::path log = fs::path(TEXGRID_SHARED_DATA) / "real/carmen_corrected/aces-corrected.log.gz";
  if (!fs::exists(log)) GTEST_SKIP() << log << " absent";
  ASSERT_EQ(texgrid("floor --from-log " + log.string() + " --max-scans 150 --max-range 20 -o " + (dir_ / "aces").string()), 0);
  const auto out = dir_ / "aces_out";
  ASSERT_EQ(texgrid("localize " + (dir_ / "aces").string() + " " + log.string() +
                    " --sensor laser --max-scans 150 --max-range 20 --particles 500 -o " + out.string()),
            0);
  const auto summary = read_json(out / "summary.json");
  EXPECT_TRUE(summary["odometry_degraded"].get<bool>());  // no ground truth: degraded by default
  EXPECT_LE(summary["errors"]["mean"]["mean_xy_m"].get<double>(), 0.15);
  EXPECT_GT(summary["errors"]["dead_reckoning"]["max_xy_m"].get<double>(), 0.3);
}

}  // namespace
}  // namespace texgrid::localize
