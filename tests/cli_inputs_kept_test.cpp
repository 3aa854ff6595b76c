// Every `texgrid` subcommand that writes refuses an output that would replace one of its inputs:
// exit 2, a message naming both paths, and the input byte-for-byte unchanged.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <opencv2/imgcodecs.hpp>
#include <regex>

#include "testing/poses_fixtures.hpp"

namespace texgrid {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

struct RunResult {
  int exit_code = -1;
  std::string err;
};

/// Runs `texgrid` the way a user does. Shared inputs (a simulated lab: scans, robot log, 3D map,
/// floor map) are made on first use, once per test process.
class InputsKeptTest : public ::testing::Test {
 protected:
  static std::string q(const fs::path& p) { return "'" + p.string() + "'"; }
  static const testing::TempDir& shared() {
    static const testing::TempDir dir;
    return dir;
  }
  static RunResult run(const std::string& args) {
    const fs::path err = shared() / "stderr.txt";
    const std::string cmd = std::string("'") + TEXGRID_BINARY + "' " + args + " > /dev/null 2> " + q(err);
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, testing::read_text(err)};
  }
  static fs::path made(const fs::path& dir, const std::string& args) {
    const RunResult r = run("-q " + args + " -o " + q(dir));
    EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.err;
    return dir;
  }
  static fs::path lab_world() { return fs::path(TEXGRID_SAMPLE_DATA) / "worlds" / "lab.yaml"; }
  static fs::path sim(const std::string& name) {
    static const fs::path dir = made(shared() / "sim", "simulate " + q(lab_world()));
    return dir / name;
  }
  static fs::path map() {
    static const fs::path dir = made(shared() / "map", "build " + q(sim("scans.yaml")) + " --resolution 0.2");
    return dir;
  }
  static fs::path floor() {
    static const fs::path dir = made(shared() / "floor", "floor --from-log " + q(sim("robot")));
    return dir;
  }

  /// A small PNG of a floor and a wall, for the commands that read images.
  void write_image(const fs::path& path) const {
    cv::Mat image(120, 160, CV_8UC3, cv::Scalar(40, 120, 200));
    image.rowRange(0, 60).setTo(cv::Scalar(220, 220, 220));
    ASSERT_TRUE(cv::imwrite(path.string(), image));
  }
  /// Ten colored points as ASCII PLY.
  void write_ply(const fs::path& path) const {
    std::string s = "ply\nformat ascii 1.0\nelement vertex 10\nproperty float x\nproperty float y\nproperty float z\n"
                    "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
    for (int i = 0; i < 10; ++i) s += std::to_string(0.1 * i) + " 0.5 1 200 100 " + std::to_string(i) + "\n";
    testing::write_text(path, s);
  }
  void write_scan_set(const fs::path& yaml, const std::string& scan_file) const {
    testing::write_text(yaml, "frame: world\nscans:\n  - id: s\n    file: " + scan_file +
                                  "\n    pose: {translation: [0, 0, 0], rotation: [1, 0, 0, 0]}\n");
  }

  /// `texgrid ARGS` must exit 2 naming `input`, which keeps its bytes.
  void expect_refused(const std::string& args, const fs::path& input) {
    const std::string before = testing::read_text(input);
    ASSERT_FALSE(before.empty()) << input;
    const RunResult r = run(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_THAT(r.err, HasSubstr("would overwrite the input"));
    EXPECT_THAT(r.err, HasSubstr(input.filename().string()));
    EXPECT_EQ(testing::read_text(input), before) << input << " changed";
  }

  testing::TempDir dir_;
};

TEST_F(InputsKeptTest, Convert) {
  write_ply(dir_ / "a.ply");
  fs::create_directories(dir_ / "sub");
  expect_refused("convert " + q(dir_ / "a.ply") + " " + q(dir_ / "sub" / ".." / "." / "a.ply"), dir_ / "a.ply");
}

TEST_F(InputsKeptTest, RegisterOntoTheScanSetOrAScan) {
  write_ply(dir_ / "scans" / "a.ply");
  write_scan_set(dir_ / "scans.yaml", "scans/a.ply");
  expect_refused("register " + q(dir_ / "scans.yaml") + " -o " + q(dir_ / "scans.yaml"), dir_ / "scans.yaml");
  expect_refused("register " + q(dir_ / "scans.yaml") + " -o " + q(dir_ / "scans" / "a.ply"), dir_ / "scans" / "a.ply");
}

TEST_F(InputsKeptTest, IngestOntoAFrameFile) {
  testing::write_text(dir_ / "rgbd" / "camera-intrinsics.txt", "500 0 320\n0 500 240\n0 0 1\n");
  testing::write_text(dir_ / "rgbd" / "frame-000000.depth.png", "not read before the check");
  expect_refused("ingest rgbd " + q(dir_ / "rgbd") + " -o " + q(dir_ / "rgbd" / "camera-intrinsics.txt"),
                 dir_ / "rgbd" / "camera-intrinsics.txt");
}

TEST_F(InputsKeptTest, BuildIntoAFolderHoldingAScanNamedLikeAMapFile) {
  write_ply(dir_ / "voxels.ply");
  write_scan_set(dir_ / "scans.yaml", "voxels.ply");
  expect_refused("build " + q(dir_ / "scans.yaml") + " -o " + q(dir_.path()), dir_ / "voxels.ply");
  expect_refused("build " + q(dir_ / "scans.yaml") + " -o " + q(dir_ / "scans.yaml"), dir_ / "scans.yaml");
}

TEST_F(InputsKeptTest, FloorFromLogOntoTheLog) {
  const fs::path log = sim("robot/log.clf");
  expect_refused("floor --from-log " + q(log) + " -o " + q(log), log);
}

TEST_F(InputsKeptTest, MeshOntoAMapFile) {
  expect_refused("mesh " + q(map()) + " --points -o " + q(map() / "voxels.ply"), map() / "voxels.ply");
  expect_refused("mesh " + q(map()) + " -o " + q(map() / "map.yaml"), map() / "map.yaml");
}

TEST_F(InputsKeptTest, RenderOntoTheComparedImageOrTheMap) {
  const fs::path image = dir_ / "camera.png";
  write_image(image);
  expect_refused("render " + q(map()) + " --pose 1,1,0 --compare " + q(image) + " -o " + q(image), image);
  expect_refused("render " + q(map()) + " --pose 1,1,0 -o " + q(map() / "grid.vdb"), map() / "grid.vdb");
}

TEST_F(InputsKeptTest, LocalizeOntoTheMapOrALogFile) {
  expect_refused("localize " + q(floor()) + " " + q(sim("robot")) + " -o " + q(floor() / "floor.yaml"),
                 floor() / "floor.yaml");
  // A log whose camera frames live in plots/, one named like the trajectory plot localize writes.
  const fs::path log = dir_ / "log";
  fs::copy(sim("robot"), log, fs::copy_options::recursive);
  fs::rename(log / "images", log / "plots");
  fs::rename(log / "plots" / "frame_0000.png", log / "plots" / "trajectories.png");
  const std::string csv = testing::read_text(log / "images.csv");
  const std::string moved = std::regex_replace(csv, std::regex("images/frame_0000"), "plots/trajectories");
  testing::write_text(log / "images.csv", std::regex_replace(moved, std::regex("images/"), "plots/"));
  expect_refused("localize " + q(floor()) + " " + q(log) + " -o " + q(log), log / "plots" / "trajectories.png");
}

TEST_F(InputsKeptTest, LocalizeMayWriteBesideTheLog) {
  const fs::path log = dir_ / "log";
  fs::copy(sim("robot"), log, fs::copy_options::recursive);
  const std::string before = testing::read_text(log / "log.clf");
  const RunResult r = run("-q localize " + q(floor()) + " " + q(log) + " -o " + q(log) +
                          " --max-scans 5 --particles 50 --no-plots");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(log / "trajectory_best.tum"));
  EXPECT_EQ(testing::read_text(log / "log.clf"), before);
}

TEST_F(InputsKeptTest, CalibrateMotionOntoTheReferenceOrTheLog) {
  expect_refused("calibrate-motion " + q(sim("robot")) + " -o " + q(sim("robot") / "groundtruth.tum"),
                 sim("robot") / "groundtruth.tum");
  expect_refused("calibrate-motion " + q(sim("robot")) + " --plot " + q(sim("robot") / "log.clf") + " -o " +
                     q(dir_ / "motion.yaml"),
                 sim("robot") / "log.clf");
}

TEST_F(InputsKeptTest, PlotOntoATrajectoryOrTheFloorImage) {
  const fs::path truth = sim("robot/groundtruth.tum");
  const std::string path = " --path laser=" + q(truth);
  expect_refused("plot" + path + " --truth " + q(truth) + " --errors " + q(truth), truth);
  expect_refused("plot" + path + " --map " + q(floor()) + " -o " + q(floor() / "floor.pgm"), floor() / "floor.pgm");
}

TEST_F(InputsKeptTest, DisagreementOntoARunsTrajectory) {
  testing::write_text(dir_ / "run" / "trajectory_best.tum", "0 0 0 0 0 0 0 1\n");
  expect_refused("disagreement " + q(dir_ / "run") + " -o " + q(dir_ / "run" / "trajectory_best.tum"),
                 dir_ / "run" / "trajectory_best.tum");
}

TEST_F(InputsKeptTest, SimulateIntoTheWorldsFolder) {
  fs::copy_file(lab_world(), dir_ / "scans.yaml");
  fs::copy(lab_world().parent_path() / "textures", dir_ / "textures", fs::copy_options::recursive);
  expect_refused("simulate " + q(dir_ / "scans.yaml") + " -o " + q(dir_.path()), dir_ / "scans.yaml");
}

TEST_F(InputsKeptTest, RunWhoseStageFolderHoldsThePipeline) {
  testing::write_text(dir_ / "simulate" / "p.yaml", "name: p\nsimulate: {world: " + lab_world().string() + "}\n");
  expect_refused("run " + q(dir_ / "simulate" / "p.yaml") + " -o " + q(dir_.path()), dir_ / "simulate" / "p.yaml");
  EXPECT_FALSE(fs::exists(dir_ / ".simulate.partial"));
}

TEST_F(InputsKeptTest, DemoWhoseWorkFolderHoldsAWorld) {
  const fs::path samples = dir_ / "samples";
  fs::create_directories(samples / "pipelines" / "x");
  fs::copy_file(lab_world(), samples / "pipelines" / "x" / "world.yaml");
  testing::write_text(samples / "pipelines" / "x.yaml", "name: x\nsimulate: {world: x/world.yaml}\n");
  expect_refused("demo --sample-data " + q(samples) + " --pipelines x -o " + q(samples / "pipelines"),
                 samples / "pipelines" / "x" / "world.yaml");
  EXPECT_FALSE(fs::exists(samples / "pipelines" / "report.html"));
}

TEST_F(InputsKeptTest, FloorlineIntoTheFolderOfAnImageNamedLikeAStage) {
  write_image(dir_ / "hue.png");
  expect_refused("floorline " + q(dir_ / "hue.png") + " -o " + q(dir_.path()), dir_ / "hue.png");
}

}  // namespace
}  // namespace texgrid
