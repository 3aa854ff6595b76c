// texgrid calibrate-motion --map (no reference poses: EM): the simulated lab loop's log and floor
// map written out, the ground truth withheld; the learned spreads are narrower than the wide
// defaults it starts from and the filter tracks with them; a map folder without a floor map is refused.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include "formats/grid2d.hpp"
#include "formats/robot_log.hpp"
#include "localize/core/motion_model.hpp"
#include "testing/localize_sim_fixtures.hpp"
#include "testing/temp_dir.hpp"
#include "testing/texgrid_cli.hpp"

namespace texgrid::localize {
namespace {

namespace fs = std::filesystem;

/// Exit code of `texgrid -q ARGS`, its stdout in `stdout_file`.
int texgrid(const std::string& args, const fs::path& stdout_file = "/dev/null") {
  return texgrid::testing::run_texgrid("-q " + args, stdout_file);
}

TEST(CalibrateMotionEmCli, LearnsWithoutReferenceFromTheMap) {
  const texgrid::testing::TempDir temp("calibrate_em_cli");
  const fs::path& dir = temp.path();
  fs::create_directories(dir / "map");
  auto run = sim_fixtures::simulate_run("lab", 0, 11);
  run.log.groundtruth.clear();  // no reference: EM is the only way
  run.log.images.clear(), run.log.camera.reset();  // laser only
  ASSERT_TRUE(formats::write_robot_log(dir / "run", run.log).ok());
  ASSERT_TRUE(formats::write_map_server(dir / "map" / formats::kFloorYaml, dir / "map" / "floor.pgm", run.map).ok());
  const auto out = dir / "motion.yaml", json_file = dir / "em.json";
  ASSERT_EQ(texgrid("calibrate-motion " + (dir / "run").string() + " --map " + (dir / "map").string() + " --json -o " +
                        out.string(),
                    json_file),
            0);
  std::ifstream in(json_file);
  const auto j = nlohmann::json::parse(in);
  EXPECT_GE(j["em_iterations"].get<int>(), 1);
  const EliazarParrConfig defaults;
  // The simulator's odometry (sim::MotionNoise per 5 cm step) is far tighter than the defaults.
  EXPECT_LT(j["parameters"]["sigma_dd"].get<double>(), defaults.sigma_dd);
  EXPECT_LT(j["parameters"]["sigma_tt"].get<double>(), defaults.sigma_tt);
  EXPECT_TRUE(fs::exists(out));
  // Bad input: a folder without floor.yaml, exit 2, nothing written.
  const auto refused = dir / "refused.yaml";
  EXPECT_EQ(texgrid("calibrate-motion " + (dir / "run").string() + " --map " + (dir / "run").string() + " -o " +
                    refused.string()),
            2);
  EXPECT_FALSE(fs::exists(refused));
}

}  // namespace
}  // namespace texgrid::localize
