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

#include "formats/camera_config.hpp"
#include "formats/pose.hpp"
#include "formats/robot_log.hpp"
#include "pipeline/grid/map_dir.hpp"
#include "pipeline/grid/textured_grid.hpp"
#include "testing/temp_dir.hpp"
#include "testing/texgrid_cli.hpp"

namespace texgrid {
namespace {

namespace fs = std::filesystem;

/// Exit code of `texgrid ARGS` (quiet).
int texgrid(const std::string& args) { return testing::run_texgrid("-q " + args); }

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

/// stdout of `texgrid -q ARGS`, and its exit code.
std::pair<std::string, int> texgrid_stdout(const std::string& args) {
  std::string out;
  FILE* pipe = popen((std::string(TEXGRID_BINARY) + " -q " + args + " 2>/dev/null").c_str(), "r");
  if (pipe == nullptr) return {"", -1};
  char buffer[4096];
  for (std::size_t n; (n = fread(buffer, 1, sizeof buffer, pipe)) > 0;) out.append(buffer, n);
  const int status = pclose(pipe);
  return {out, WIFEXITED(status) ? WEXITSTATUS(status) : -1};
}

/// --camera-pose (camera to map, OpenCV axes) renders what --pose renders for the same camera;
/// --compare --json scores an image against a pose, better at the pose it was taken from.
TEST(RenderCli, CameraPoseIntrinsicsAndJsonScore) {
  const testing::TempDir dir("render_cli_camera_pose_test");
  const fs::path map = build_room_map(dir);
  const std::string view = (dir / "view.png").string(), by_camera = (dir / "by_camera.png").string();
  ASSERT_EQ(texgrid("render " + map.string() + " --pose 1.5,1.5,0.3 --size 160x120 -o " + view), 0);
  const formats::CameraConfig camera = formats::CameraConfig{}.resized(160, 120);
  const formats::Pose3 T = formats::to_pose3(formats::Pose2{1.5, 1.5, 0.3}) * camera.T_base_camera();
  const Eigen::Quaterniond q(T.linear());
  const auto camera_pose = [&](double dx) {
    return fmt::format("{},{},{},{},{},{},{}", T.translation().x() + dx, T.translation().y(), T.translation().z(), q.w(),
                       q.x(), q.y(), q.z());
  };
  ASSERT_EQ(texgrid("render " + map.string() + " --camera-pose " + camera_pose(0.0) + " --size 160x120 -o " + by_camera), 0);
  const cv::Mat a = cv::imread(view, cv::IMREAD_COLOR), b = cv::imread(by_camera, cv::IMREAD_COLOR);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_LE(cv::norm(a, b, cv::NORM_L1) / double(a.total()), 1.0);  // equal up to rounding at edges

  // The same camera as pinhole intrinsics (OpenCV's centre (w - 1) / 2): the same render.
  const fs::path yaml = dir / "pinhole.yaml";
  {
    std::ofstream out(yaml);
    out << fmt::format("width: 160\nheight: 120\nfx: {}\nfy: {}\ncx: 79.5\ncy: 59.5\nheight_m: 0.19\n", camera.fx(),
                       camera.fx());
  }
  const std::string by_intrinsics = (dir / "by_intrinsics.png").string();
  ASSERT_EQ(texgrid("render " + map.string() + " --camera-pose " + camera_pose(0.0) + " --camera " + yaml.string() +
                    " -o " + by_intrinsics),
            0);
  EXPECT_LE(cv::norm(a, cv::imread(by_intrinsics, cv::IMREAD_COLOR), cv::NORM_L1) / double(a.total()), 1.0);

  // The render as the "camera image", scored at its own pose and 0.3 m away; -o left out.
  const auto [at_truth, rc0] = texgrid_stdout("render " + map.string() + " --camera-pose " + camera_pose(0.0) +
                                              " --size 160x120 --compare " + view + " --json");
  ASSERT_EQ(rc0, 0);
  const auto j0 = nlohmann::json::parse(at_truth);
  for (const char* key : {"l2", "log_weight", "missing_texture", "missing_occupancy"}) EXPECT_TRUE(j0.contains(key)) << key;
  const auto [moved, rc1] = texgrid_stdout("render " + map.string() + " --camera-pose " + camera_pose(0.3) +
                                           " --size 160x120 --compare " + view + " --json -o /dev/null");
  ASSERT_EQ(rc1, 0);
  const auto j1 = nlohmann::json::parse(moved);
  EXPECT_LT(j0["l2"].get<double>(), j1["l2"].get<double>());
  EXPECT_GT(j0["log_weight"].get<double>(), j1["log_weight"].get<double>());
  EXPECT_LT(j0["missing_occupancy"].get<double>(), 0.5);

  // Usage errors (1) and bad input (2), nothing written.
  const std::string m = "render " + map.string() + " ";
  const std::string none = (dir / "none.png").string();
  EXPECT_EQ(texgrid(m + "--camera-pose 1,2,3,1,0,0 -o " + none), 1);        // six numbers
  EXPECT_EQ(texgrid(m + "--camera-pose 1,2,3,1,0,0,0, -o " + none), 1);     // trailing comma
  EXPECT_EQ(texgrid(m + "--camera-pose 1,2,3,2,0,0,0 -o " + none), 1);      // not a unit quaternion
  EXPECT_EQ(texgrid(m + "--camera-pose 1,2,x,1,0,0,0 -o " + none), 1);      // not a number
  EXPECT_EQ(texgrid(m + "--camera-pose 1,2,nan,1,0,0,0 -o " + none), 1);
  EXPECT_EQ(texgrid(m + "--pose 1,1,0 --camera-pose 1,2,3,1,0,0,0 -o " + none), 1);  // both
  EXPECT_EQ(texgrid(m + "-o " + none), 1);                                   // neither
  EXPECT_EQ(texgrid(m + "--pose 1,1,0 --json -o " + none), 1);               // --json without --compare
  EXPECT_EQ(texgrid(m + "--pose 1,1,0 --compare " + view), 1);               // no -o and no --json
  EXPECT_FALSE(fs::exists(none));
}

TEST(RenderCli, IntrinsicsForAnotherImageSizeAreBadInput) {
  const testing::TempDir dir("render_cli_intrinsics_test");
  const fs::path map = build_room_map(dir);
  const std::string view = (dir / "view.png").string();
  ASSERT_EQ(texgrid("render " + map.string() + " --pose 1.5,1.5,0.3 --size 160x120 -o " + view), 0);
  const fs::path yaml = dir / "k.yaml";
  std::ofstream(yaml) << "width: 640\nheight: 480\nfx: 585\nfy: 585\ncx: 319.5\ncy: 239.5\nheight_m: 0.19\n";
  const auto [out, rc] = texgrid_stdout("render " + map.string() + " --pose 1.5,1.5,0.3 --camera " + yaml.string() +
                                        " --compare " + view + " --json");
  EXPECT_EQ(rc, 2);
  EXPECT_TRUE(out.empty());
  std::ofstream(dir / "bad.yaml") << "width: 640\nheight: 480\nfx: 585\nheight_m: 0.19\n";
  EXPECT_EQ(texgrid("render " + map.string() + " --pose 1.5,1.5,0.3 --camera " + (dir / "bad.yaml").string() +
                    " -o " + (dir / "x.png").string()),
            2);
  EXPECT_FALSE(fs::exists(dir / "x.png"));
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
    EXPECT_EQ(summary["camera"]["start_candidates"], 1) << gaps;  // the default spreads: no start weighing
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
    if (sensor == "camera") {
      EXPECT_EQ(summary["camera"]["start_candidates"], 10);  // spreads from a calibration
    }
  }
  // --motion-file (the pipeline's: the laser run's calibration) is read after the log's; --start-candidates
  // overrides the rule
  const fs::path calibrated = dir / "calibrated.yaml";
  std::ofstream(calibrated) << "model: eliazar-parr\nsigma_dd: 0.02\n";
  const fs::path out = dir / "out_motion_file";
  const std::string run = "localize " + map.string() + " " + log_dir.string() +
                          " --sensor camera --particles 20 --odom-noise none --update-min-d 0.05 --no-plots --seed 3";
  ASSERT_EQ(texgrid(run + " --motion-file " + calibrated.string() + " --start-candidates 3 -o " + out.string()), 0);
  std::ifstream in(out / "summary.json");
  const auto summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["motion"], "eliazar-parr");
  EXPECT_EQ(summary["motion_noise"]["parameters"]["sigma_dd"].get<double>(), 0.02);
  EXPECT_EQ(summary["motion_noise"]["files"].size(), 2u);
  EXPECT_EQ(summary["motion_noise"]["files"].back(), calibrated.string());
  EXPECT_EQ(summary["camera"]["start_candidates"], 3);
  const fs::path missing = dir / "out_missing";
  EXPECT_EQ(texgrid(run + " --motion-file " + (dir / "none.yaml").string() + " -o " + missing.string()), 2);
  EXPECT_NE(texgrid(run + " --start-candidates 0 -o " + missing.string()), 0);
  EXPECT_FALSE(fs::exists(missing / "summary.json"));
}

}  // namespace
}  // namespace texgrid
