// `texgrid render` end to end: a map built from a synthetic colored scan of a box room, rendered
// from a pose, with --compare (three panels), and its usage / input errors (exit codes 1 and 2);
// `texgrid localize --sensor camera` on renders of that room.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "formats/robot_log.hpp"
#include "pipeline/grid/map_dir.hpp"
#include "pipeline/grid/textured_grid.hpp"
#include "temp_dir.hpp"

namespace texgrid {
namespace {

namespace fs = std::filesystem;

/// Exit code of `texgrid ARGS` (quiet).
int texgrid(const std::string& args) {
  const int status = std::system((std::string(TEXGRID_BINARY) + " -q " + args + " > /dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// A 3 x 3 x 1.5 m room scanned from its centre at 0.5 m, walls colored by position.
fs::path build_room_map(const fs::path& dir) {
  formats::ColorCloud cloud;
  const Eigen::Vector3f origin(1.5f, 1.5f, 0.5f);
  for (float a = 0.01f; a < 3.0f; a += 0.02f) {
    for (float b = 0.01f; b < 1.5f; b += 0.02f) {
      for (const Eigen::Vector3f& p : {Eigen::Vector3f(0.0f, a, b), Eigen::Vector3f(3.0f, a, b), Eigen::Vector3f(a, 0.0f, b),
                                      Eigen::Vector3f(a, 3.0f, b)}) {
        cloud.points.push_back(p - origin);
        cloud.colors.push_back({std::uint8_t(60 + 60 * p.x()), std::uint8_t(60 + 60 * p.y()), std::uint8_t(80 + 100 * p.z())});
      }
    }
    for (float b = 0.01f; b < 3.0f; b += 0.02f) {
      cloud.points.push_back(Eigen::Vector3f(a, b, 0.0f) - origin);
      cloud.colors.push_back({90, 70, 50});
    }
  }
  pipeline::GridConfig config;
  auto grid = pipeline::make_textured_grid(pipeline::Backend::kOpenVdb, config);
  formats::Pose3 T = formats::Pose3::Identity();
  T.translation() = origin.cast<double>();
  grid->insert_scan(cloud, T);
  const fs::path mapdir = dir / "map";
  EXPECT_TRUE(pipeline::write_map(mapdir, *grid, grid->freeze(), {}).ok());
  return mapdir;
}

TEST(RenderCli, RendersAViewAndAComparison) {
  const testing::TempDir dir("render_cli_test");
  const fs::path map = build_room_map(dir);
  const std::string view = (dir / "view.png").string();
  ASSERT_EQ(texgrid("render " + map.string() + " --pose 1.5,1.5,0.3 --size 160x120 -o " + view), 0);
  const cv::Mat image = cv::imread(view, cv::IMREAD_COLOR);
  ASSERT_EQ(image.cols, 160);
  ASSERT_EQ(image.rows, 120);
  // Looking at a scanned wall from the scan position: the centre is textured (not yellow or green).
  const cv::Vec3b centre = image.at<cv::Vec3b>(60, 80);
  EXPECT_NE(centre, cv::Vec3b(0, 255, 255));
  EXPECT_NE(centre, cv::Vec3b(0, 200, 0));
  const std::string compare = (dir / "compare.png").string();
  ASSERT_EQ(texgrid("render " + map.string() + " --pose 1.5,1.5,0.3 --size 160x120 --compare " + view + " -o " + compare), 0);
  EXPECT_EQ(cv::imread(compare, cv::IMREAD_COLOR).cols, 3 * 160);
  EXPECT_EQ(texgrid("render " + map.string() + " --pose 1.5,1.5 -o " + view), 1);
  EXPECT_EQ(texgrid("render " + map.string() + " --pose 1,1,0 --size 0x5 -o " + view), 1);
  EXPECT_EQ(texgrid("render " + (dir / "missing").string() + " --pose 1,1,0 -o " + view), 2);
  EXPECT_EQ(texgrid("render " + map.string() + " --pose 1,1,0 --compare " + (dir / "none.png").string() + " -o " + view), 2);
}

/// `texgrid localize --sensor camera` end to end on the room: camera images rendered by
/// `texgrid render` along a short drive, both gap scorings, the sensor model's parameters in
/// summary.json.
TEST(CameraLocalizeCli, TracksARenderedDriveWithEitherGapScoring) {
  const testing::TempDir dir("camera_localize_cli_test");
  const fs::path map = build_room_map(dir);
  ASSERT_EQ(texgrid("floor " + map.string()), 0);
  const fs::path log_dir = dir / "log";
  fs::create_directories(log_dir);
  formats::RobotLog log;
  log.camera = formats::CameraConfig{};
  for (int k = 0; k < 6; ++k) {
    const formats::Pose2 pose{1.0 + 0.1 * k, 1.4, 0.3};
    const double t = double(k);
    const std::string image = "frame" + std::to_string(k) + ".png";
    ASSERT_EQ(texgrid(fmt::format("render {} --pose {},{},{} --size 320x240 -o {}", map.string(), pose.x, pose.y, pose.yaw,
                                  (log_dir / image).string())),
              0);
    log.odometry.push_back({t, pose, 0.1, 0.0});
    formats::LaserScan scan;
    scan.t = t, scan.start_angle = -1.0, scan.angular_resolution = 0.5, scan.max_range = 5.0;
    scan.ranges.assign(5, 1.0f);
    scan.robot_pose = scan.laser_pose = pose;
    log.scans.push_back(scan);
    log.images.push_back({t, image, pose});
    log.groundtruth.push_back({t, formats::to_pose3(pose)});
  }
  ASSERT_TRUE(formats::write_robot_log(log_dir, log).ok());
  for (const std::string gaps : {"inpaint", "mask"}) {
    const fs::path out = dir / ("out_" + gaps);
    ASSERT_EQ(texgrid("localize " + map.string() + " " + log_dir.string() + " --sensor camera --camera-gaps " + gaps +
                      " --particles 50 --odom-noise none --update-min-d 0.05 --no-plots --seed 3 -o " + out.string()),
              0)
        << gaps;
    std::ifstream in(out / "summary.json");
    const auto summary = nlohmann::json::parse(in);
    EXPECT_EQ(summary["camera"]["gaps"], gaps);
    EXPECT_EQ(summary["camera"]["t1"], 0.025);
    // Every frame scored (an update each 0.1 m of the 0.5 m drive), nothing zeroed or delayed, and the
    // weights told the particles apart; the estimate stays near the drive (measured 0.16 m max
    // inpainted, 0.10 m masked: the box room's plain walls say little about 0.2 m of initial spread).
    EXPECT_EQ(summary["updates"], 5) << gaps;
    EXPECT_EQ(summary["delayed_resamplings"], 0) << gaps;
    for (const auto& z : summary["zero_weight_particles"]) EXPECT_EQ(z, 0) << gaps;
    for (const auto& n : summary["n_eff"]) EXPECT_LT(n.get<double>(), 49.95) << gaps;
    EXPECT_LE(summary["errors"]["mean"]["max_xy_m"].get<double>(), 0.25) << gaps;
  }
  // The camera and floor-boundary filters take the motion model from motion.yaml as the laser's
  // does (the file calibrate-motion writes): model and values recorded in summary.json.
  std::ofstream(log_dir / "motion.yaml") << "model: odometry\nalpha1: 0.03\nalpha3: 0.04\n";
  for (const std::string sensor : {"camera", "floorline"}) {
    const fs::path out = dir / ("out_motion_" + sensor);
    ASSERT_EQ(texgrid("localize " + map.string() + " " + log_dir.string() + " --sensor " + sensor +
                      " --particles 50 --odom-noise none --update-min-d 0.05 --no-plots --seed 3 -o " + out.string()),
              0)
        << sensor;
    std::ifstream in(out / "summary.json");
    const auto summary = nlohmann::json::parse(in);
    EXPECT_EQ(summary["motion"], "odometry") << sensor;
    EXPECT_EQ(summary["motion_noise"]["parameters"]["alpha1"].get<double>(), 0.03) << sensor;
    EXPECT_EQ(summary["motion_noise"]["parameters"]["alpha3"].get<double>(), 0.04) << sensor;
    EXPECT_EQ(summary["motion_noise"]["files"].size(), 1u) << sensor;
  }
}

}  // namespace
}  // namespace texgrid
