// Runs the built `texgrid` binary (TEXGRID_BINARY) the way a user does and checks the contract of
// design.md: exit codes 0/1/2, one JSON object for --json, logs only on stderr, --quiet.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <nlohmann/json.hpp>

#include "testing/poses_fixtures.hpp"

namespace texgrid {
namespace {

using ::testing::HasSubstr;

struct RunResult {
  int exit_code = -1;
  std::string out, err;
};

class CliTest : public ::testing::Test {
 protected:
  /// Runs `texgrid ARGS` with stdout and stderr captured in files of the temp folder.
  RunResult texgrid(const std::string& args) {
    const auto out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string cmd = std::string("'") + TEXGRID_BINARY + "' " + args + " > '" + out.string() + "' 2> '" + err.string() + "'";
    const int status = std::system(cmd.c_str());
    RunResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = testing::read_text(out);
    r.err = testing::read_text(err);
    return r;
  }
  std::string path(const std::string& name) const { return "'" + (dir_ / name).string() + "'"; }

  /// 10 x 10 x 10 colored points at 0.05 + 0.1 k (k = 0..9) on each axis, as ASCII PLY.
  void write_grid_ply(const std::string& name) {
    std::string s = "ply\nformat ascii 1.0\ncomment texgrid cli test\nelement vertex 1000\n"
                    "property float x\nproperty float y\nproperty float z\n"
                    "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
    for (int i = 0; i < 10; ++i)
      for (int j = 0; j < 10; ++j)
        for (int k = 0; k < 10; ++k)
          s += std::to_string(0.05 + 0.1 * i) + " " + std::to_string(0.05 + 0.1 * j) + " " + std::to_string(0.05 + 0.1 * k) +
               " " + std::to_string(20 * i) + " " + std::to_string(20 * j) + " 7\n";
    testing::write_text(dir_ / name, s);
  }

  nlohmann::json info_json(const std::string& name) {
    const RunResult r = texgrid("info --json " + path(name));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(r.out);
    } catch (const nlohmann::json::exception& e) {
      ADD_FAILURE() << "stdout is not one JSON object: " << e.what() << "\n" << r.out;
    }
    return j;
  }

  testing::TempDir dir_;
};

TEST_F(CliTest, HelpExitsZeroAndListsSubcommands) {
  const RunResult r = texgrid("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.out, HasSubstr("info"));
  EXPECT_THAT(r.out, HasSubstr("convert"));
  EXPECT_EQ(texgrid("convert --help").exit_code, 0);
  EXPECT_EQ(texgrid("info --help").exit_code, 0);
}

TEST_F(CliTest, UsageErrorsExitOne) {
  EXPECT_EQ(texgrid("no-such-subcommand").exit_code, 1);
  EXPECT_EQ(texgrid("").exit_code, 1);
  EXPECT_EQ(texgrid("info").exit_code, 1);  // FILE is required
  write_grid_ply("a.ply");
  EXPECT_EQ(texgrid("convert " + path("a.ply") + " " + path("b.ply") + " --voxel -1").exit_code, 1);
  EXPECT_EQ(texgrid("convert " + path("a.ply") + " " + path("b.ply") + " --crop 1,2,3").exit_code, 1);
}

TEST_F(CliTest, InfoOnMissingFileExitsTwoNamingIt) {
  const RunResult r = texgrid("info " + path("missing_cloud.ply"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("missing_cloud.ply"));
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST_F(CliTest, InfoOnBadFileExitsTwo) {
  testing::write_text(dir_ / "broken.ply", "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nend_header\n1\n2\n");
  const RunResult r = texgrid("info " + path("broken.ply"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("broken.ply"));
}

TEST_F(CliTest, InfoJsonIsOneObjectWithTheCounts) {
  write_grid_ply("grid.ply");
  const auto j = info_json("grid.ply");
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["points"], 1000);
  EXPECT_EQ(j["has_color"], true);
  EXPECT_NEAR(j["bounds"]["min"][0].get<double>(), 0.05, 1e-6);
  EXPECT_NEAR(j["bounds"]["max"][2].get<double>(), 0.95, 1e-6);
  EXPECT_NEAR(j["centroid"][1].get<double>(), 0.5, 1e-5);

  testing::write_text(dir_ / "small.xyz", "0 0 0\n1 2 3\n4 5 6\n");
  const auto x = info_json("small.xyz");
  EXPECT_EQ(x["points"], 3);
  EXPECT_EQ(x["has_color"], false);
}

TEST_F(CliTest, ConvertRoundTripPlyPcdXyzKeepsCountAndColor) {
  write_grid_ply("grid.ply");
  RunResult r = texgrid("convert " + path("grid.ply") + " " + path("grid.pcd"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = texgrid("convert " + path("grid.pcd") + " " + path("grid.xyz"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = texgrid("convert " + path("grid.xyz") + " " + path("back.ply"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"grid.pcd", "grid.xyz", "back.ply"}) {
    const auto j = info_json(f);
    EXPECT_EQ(j["points"], 1000) << f;
    EXPECT_EQ(j["has_color"], true) << f;
    EXPECT_NEAR(j["centroid"][0].get<double>(), 0.5, 1e-4) << f;
  }
}

TEST_F(CliTest, VoxelDownsamplingReducesToOccupiedVoxels) {
  write_grid_ply("grid.ply");
  const RunResult r = texgrid("convert " + path("grid.ply") + " " + path("voxel.ply") + " --voxel 0.5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = info_json("voxel.ply");
  EXPECT_EQ(j["points"], 8);  // 2 x 2 x 2 voxels of 125 points each
  EXPECT_NEAR(j["bounds"]["min"][0].get<double>(), 0.25, 1e-5);  // mean of 0.05..0.45
}

TEST_F(CliTest, CropKeepsTheBox) {
  write_grid_ply("grid.ply");
  const RunResult r = texgrid("convert " + path("grid.ply") + " " + path("crop.pcd") + " --crop 0,0,0,0.5,0.5,0.5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = info_json("crop.pcd");
  EXPECT_EQ(j["points"], 125);
  EXPECT_LE(j["bounds"]["max"][1].get<double>(), 0.5);
}

TEST_F(CliTest, ConvertOntoItsOwnInputIsRefused) {
  write_grid_ply("grid.ply");
  const std::string before = testing::read_text(dir_ / "grid.ply");
  const RunResult r = texgrid("convert " + path("grid.ply") + " " + path("grid.ply"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("would overwrite the input"));
  EXPECT_THAT(r.err, HasSubstr("grid.ply"));
  EXPECT_EQ(testing::read_text(dir_ / "grid.ply"), before);
}

TEST_F(CliTest, ConvertOfMissingInputExitsTwoAndWritesNothing) {
  const RunResult r = texgrid("convert " + path("nothing.ply") + " " + path("out.pcd"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("nothing.ply"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "out.pcd"));
}

TEST_F(CliTest, QuietPrintsNothingOnStderrOnSuccess) {
  write_grid_ply("grid.ply");
  RunResult r = texgrid("--quiet convert " + path("grid.ply") + " " + path("q.pcd"));
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  r = texgrid("convert " + path("grid.ply") + " " + path("q2.pcd") + " -q");  // global flag after the subcommand
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(r.err.empty()) << r.err;
  r = texgrid("-q info " + path("q.pcd"));
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_THAT(r.out, HasSubstr("1000"));
}

}  // namespace
}  // namespace texgrid
