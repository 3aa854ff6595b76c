#include "sim/simulate.hpp"

#include <fmt/format.h>

#include <opencv2/imgcodecs.hpp>
#include <map>
#include <random>

#include "formats/atomic_file.hpp"
#include "formats/cloud_io.hpp"
#include "formats/robot_log.hpp"
#include "formats/scan_set.hpp"
#include "render/triangle_scene.hpp"
#include "sim/mesh_export.hpp"
#include "sim/world_mesh.hpp"

namespace texgrid::sim {
namespace {

namespace fs = std::filesystem;
using ProgressFn = std::function<void(double)>;

formats::Pose3 station_pose(const ScannerStation& s) {
  formats::Pose3 T = formats::Pose3::Identity();
  T.translation() = Eigen::Vector3d(s.position.x(), s.position.y(), s.floor_z_m + s.height_m);
  T.linear() = Eigen::AngleAxisd(s.yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

/// A hand placement's error: uniform in the configured ranges.
formats::Pose3 perturb(const formats::Pose3& T, const SimConfig& c, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double deg = M_PI / 180.0;
  const double dx = c.pose_noise_xy_m * u(rng), dy = c.pose_noise_xy_m * u(rng), dz = c.pose_noise_z_m * u(rng);
  const double yaw = c.pose_noise_yaw_deg * deg * u(rng), roll = c.pose_noise_tilt_deg * deg * u(rng),
               pitch = c.pose_noise_tilt_deg * deg * u(rng);
  formats::Pose3 out = T;
  out.translation() += Eigen::Vector3d(dx, dy, dz);
  out.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                     .toRotationMatrix() *
                 T.linear();
  return out;
}

/// Indices of the stations to scan: the first `max_per_floor` of each storey (0 = all).
std::vector<std::size_t> scanned_stations(const World& world, int max_per_floor) {
  std::vector<std::size_t> chosen;
  std::map<std::size_t, int> taken;
  for (std::size_t i = 0; i < world.stations.size(); ++i) {
    if (max_per_floor > 0 && taken[world.stations[i].storey]++ >= max_per_floor) continue;
    chosen.push_back(i);
  }
  return chosen;
}

Status write_scans(const render::TriangleScene& scene, const World& world, const SimConfig& config,
                   const fs::path& out, SimSummary& summary, const ProgressFn& progress) {
  std::error_code ec;
  fs::create_directories(out / "scans", ec);
  if (ec) return BadInput(fmt::format("{}: cannot create the folder: {}", (out / "scans").string(), ec.message()));
  const std::vector<std::size_t> chosen = scanned_stations(world, config.max_stations);
  const std::size_t n = chosen.size();
  formats::ScanSet truth, initial;
  truth.base_dir = initial.base_dir = out;
  std::mt19937_64 rng(config.seed ^ 0x5CA115ull);
  for (std::size_t i = 0; i < n; ++i) {
    const formats::Pose3 T = station_pose(world.stations[chosen[i]]);
    const formats::ColorCloud cloud = simulate_scan(scene, world.lighting, T, config.scanner, config.seed, i);
    const std::string id = fmt::format("scan_{:02d}", i);
    const fs::path file = fs::path("scans") / (id + ".ply");
    if (Status s = formats::write_cloud(out / file, cloud); !s.ok()) return s;
    summary.scan_points.push_back(cloud.size());
    summary.files.push_back(out / file);
    truth.scans.push_back({id, file, T});
    // The first station is the survey's reference: it defines the map frame, as a surveyed
    // station or the first scan of a real project does, so maps and ground truth share one frame.
    const formats::Pose3 rough = perturb(T, config, rng);
    initial.scans.push_back({id, file, i == 0 ? T : rough});
    if (progress) progress(double(i + 1) / std::max<std::size_t>(n, 1));
  }
  if (Status s = formats::write_scan_set(out / "scans.yaml", initial); !s.ok()) return s;
  if (Status s = formats::write_scan_set(out / "scans_groundtruth.yaml", truth); !s.ok()) return s;
  summary.files.push_back(out / "scans.yaml");
  summary.files.push_back(out / "scans_groundtruth.yaml");
  return {};
}

/// One robot run on the floor at `floor_z` into `dir` (the robot log folder format).
Status write_robot_run(const render::TriangleScene& scene, const World& world, const std::vector<Eigen::Vector2d>& waypoints,
                       double floor_z, const SimConfig& config, std::uint64_t seed, const fs::path& dir,
                       SimSummary& summary, const ProgressFn& progress) {
  std::error_code ec;
  fs::create_directories(dir / "images", ec);
  if (ec) return BadInput(fmt::format("{}: cannot create the folder: {}", (dir / "images").string(), ec.message()));
  const RobotRun run = simulate_robot(scene, world.lighting, waypoints, config.robot, seed, progress, floor_z);
  for (std::size_t i = 0; i < run.images.size(); ++i) {
    const fs::path file = dir / run.log.images[i].file;
    Status s = formats::write_path_atomic(file, [&](const fs::path& temp) -> Status {
      if (!cv::imwrite(temp.string(), run.images[i])) return BadInput(fmt::format("{}: cannot write", file.string()));
      return {};
    });
    if (!s.ok()) return s;
  }
  if (Status s = formats::write_robot_log(dir, run.log); !s.ok()) return s;
  summary.robot_frames += run.log.scans.size();
  for (std::size_t i = 1; i < run.path.size(); ++i)
    summary.robot_distance_m += std::hypot(run.path[i].x - run.path[i - 1].x, run.path[i].y - run.path[i - 1].y);
  summary.files.push_back(dir / "log.clf");
  return {};
}

/// DIR/robot, or with storeys one run per storey in DIR/robot/storey_K (K from 0, bottom up).
Status write_robot(const render::TriangleScene& scene, const World& world, const SimConfig& config,
                   const fs::path& out, SimSummary& summary, const ProgressFn& progress) {
  if (world.storeys.empty())
    return write_robot_run(scene, world, world.waypoints, 0.0, config, config.seed, out / "robot", summary, progress);
  const std::size_t n = world.storeys.size();
  for (std::size_t k = 0; k < n; ++k) {
    const auto part = [&progress, k, n](double f) {
      if (progress) progress((k + f) / n);
    };
    if (Status s = write_robot_run(scene, world, world.storeys[k].waypoints, world.storeys[k].elevation_m, config,
                                   config.seed + k, out / "robot" / fmt::format("storey_{}", k), summary, part);
        !s.ok())
      return s;
  }
  return {};
}

}  // namespace

Result<SimConfig> preset_config(const std::string& preset) {
  SimConfig c;
  if (preset == "small") {
    c.scanner.angular_step_deg = 0.6;
    c.max_stations = 3;
    c.robot.max_frames = 12;
  } else if (preset == "demo") {
    // The README's first run: every station at a coarse step and the whole robot loop, in minutes.
    c.scanner.angular_step_deg = 0.3;
  } else if (preset == "building") {
    // Every station of a building at a coarse step and each storey's whole robot loop, in minutes.
    c.scanner.angular_step_deg = 0.5;
  } else if (preset == "full") {
    c.scanner.angular_step_deg = 0.06;
  } else {
    return Error{ErrorCode::kUsage, fmt::format("--preset: expected small, demo, building or full, got '{}'", preset)};
  }
  return c;
}

Result<SimSummary> simulate_world(const World& world, const SimConfig& config, const fs::path& out,
                                  const ProgressFn& progress) {
  auto scene = render::TriangleScene::build(build_world_mesh(world), world.materials);
  if (!scene) return scene.error();
  SimSummary summary;
  auto part = [&](double begin, double size) {
    return [&progress, begin, size](double f) {
      if (progress) progress(begin + size * f);
    };
  };
  if (Status s = write_scans(*scene, world, config, out, summary, part(0.0, 0.6)); !s.ok()) return s.error();
  if (Status s = write_robot(*scene, world, config, out, summary, part(0.6, 0.35)); !s.ok()) return s.error();
  if (Status s = write_world_glb(out / "world.glb", scene->mesh(), scene->materials(), world.lighting); !s.ok())
    return s.error();
  summary.files.push_back(out / "world.glb");
  if (progress) progress(1.0);
  return summary;
}

}  // namespace texgrid::sim
