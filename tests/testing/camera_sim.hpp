#pragma once
// The seed paper's experiments on a simulated world, in memory (used by camera_sim_test
// and experiments/camera_paper_bench): stations scanned with ground-truth poses into one textured grid,
// its 2D floor map for the laser, a robot run with camera images, and camera / laser filters.
#include <optional>
#include <string>

#include "localize/camera/camera_sensor_model.hpp"
#include "localize/core/localization_run.hpp"
#include "localize/core/motion_fit.hpp"
#include "localize/core/motion_model.hpp"
#include "localize/eval/eval.hpp"
#include "localize/laser/laser_models.hpp"
#include "pipeline/floor/floor_map.hpp"
#include "pipeline/grid/textured_grid.hpp"
#include "sim/robot_sim.hpp"
#include "sim/scanner_sim.hpp"
#include "sim/world_mesh.hpp"
#include "sim/world_yaml.hpp"

namespace texgrid::test {

struct CameraSimConfig {
  double angular_step_deg = 0.6;  ///< scanner step (sim presets: small 0.6, demo 0.3, full 0.06)
  std::size_t max_stations = 0;   ///< 0: every station of the world
  int max_frames = 0;             ///< robot frames; 0: the whole loop
  std::uint64_t seed = 1;
};

struct CameraSimWorld {
  pipeline::FrozenGrid grid;
  formats::Grid2D floor;  ///< the grid's 2D floor map (the laser's map)
  sim::RobotRun run;      ///< odometry with motion noise, scans, images, ground truth
};

/// The map from `world_file`'s stations; the robot drives `run_world_file` (default: the same world;
/// the paper's "new hallway" is the changed world driven in the old map).
inline Result<CameraSimWorld> simulate_camera_world(const std::string& world_file, const CameraSimConfig& c,
                                                    const std::string& run_world_file = {}) {
  auto world = sim::load_world(world_file);
  if (!world) return world.error();
  auto scene = render::TriangleScene::build(sim::build_world_mesh(*world), world->materials);
  if (!scene) return scene.error();
  auto grid = pipeline::make_textured_grid(pipeline::Backend::kOpenVdb, pipeline::GridConfig{});
  sim::ScannerConfig scanner;
  scanner.angular_step_deg = c.angular_step_deg;
  const std::size_t n = c.max_stations > 0 ? std::min(c.max_stations, world->stations.size()) : world->stations.size();
  for (std::size_t i = 0; i < n; ++i) {
    const auto& s = world->stations[i];
    formats::Pose3 T = formats::Pose3::Identity();
    T.translation() = Eigen::Vector3d(s.position.x(), s.position.y(), s.height_m);
    T.linear() = Eigen::AngleAxisd(s.yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    grid->insert_scan(sim::simulate_scan(*scene, world->lighting, T, scanner, c.seed, i), T);
  }
  CameraSimWorld out;
  out.grid = grid->freeze();
  auto floor = pipeline::make_floor_maps(out.grid);
  if (!floor) return floor.error();
  out.floor = std::move(floor->occupancy);
  sim::RobotConfig robot;
  robot.max_frames = c.max_frames;
  if (run_world_file.empty()) {
    out.run = sim::simulate_robot(*scene, world->lighting, world->waypoints, robot, c.seed);
    return out;
  }
  auto changed = sim::load_world(run_world_file);
  if (!changed) return changed.error();
  auto changed_scene = render::TriangleScene::build(sim::build_world_mesh(*changed), changed->materials);
  if (!changed_scene) return changed_scene.error();
  out.run = sim::simulate_robot(*changed_scene, changed->lighting, changed->waypoints, robot, c.seed);
  return out;
}

/// The camera model over the world's grid, reading the run's images from memory.
inline localize::CameraModelConfig in_memory_images(const sim::RobotRun& run, localize::CameraModelConfig config = {}) {
  config.images = [&run](const formats::CameraFrame& frame, const formats::RobotLog* log) {
    if (log == nullptr || log->images.empty()) return cv::Mat();
    const std::ptrdiff_t i = &frame - log->images.data();
    return i >= 0 && std::size_t(i) < run.images.size() ? run.images[std::size_t(i)] : cv::Mat();
  };
  return config;
}

/// A fixed-size filter (KLD off) as the paper's experiments ran it; global: uniform start.
inline localize::LocalizerConfig fixed_filter(std::size_t particles, bool global = false) {
  localize::LocalizerConfig config;
  config.filter.particles = {.initial = particles, .min = particles, .max = particles};
  config.filter.kld.enabled = false;
  config.filter.recovery.enabled = false;
  config.global = global;
  return config;
}

/// The filter from the run's first true pose; `motion`: the Eliazar-Parr spreads (default: the
/// model's own defaults).
inline localize::LocalizationResult run_filter(const CameraSimWorld& w, const localize::SensorModel& sensor,
                                               const localize::LocalizerConfig& config, std::uint64_t seed,
                                               const localize::EliazarParrConfig& motion = {}) {
  const auto& log = w.run.log;
  const auto initial = localize::pose_at(log.groundtruth, log.scans.front().t, 0.5).value_or(log.scans.front().robot_pose);
  return localize::run_localization(log, w.floor, localize::EliazarParrMotionModel(motion), sensor, config, initial,
                                    seed);
}

/// One motion sample per laser scan of a run: the odometry's increment against the ground
/// truth's over the same interval (the step the filter updates at: a frame every 0.5 m or 25 deg).
inline std::vector<localize::MotionSample> frame_motion_samples(const sim::RobotRun& run) {
  std::vector<formats::Pose2> odometry, truth;
  for (const auto& scan : run.log.scans) {
    const auto t = localize::pose_at(run.log.groundtruth, scan.t, 0.05);
    if (!t) continue;
    odometry.push_back(scan.robot_pose), truth.push_back(*t);
  }
  return localize::motion_samples(odometry, truth);
}

/// The Eliazar-Parr spreads fitted by maximum likelihood (localize/core/motion_fit.hpp, what
/// `texgrid calibrate-motion` fits against a reference) to the robot runs of `world_files` with
/// simulator seeds `seeds`, frame to frame against their ground truth: calibrated on the tuning
/// seeds, used on the test seeds (docs/experiments.md, "Where the camera's tracking error comes from").
inline Result<localize::EliazarParrConfig> fitted_motion(const std::vector<std::string>& world_files,
                                                         const std::vector<std::uint64_t>& seeds) {
  std::vector<localize::MotionSample> samples;
  for (const auto& file : world_files) {
    auto world = sim::load_world(file);
    if (!world) return world.error();
    auto scene = render::TriangleScene::build(sim::build_world_mesh(*world), world->materials);
    if (!scene) return scene.error();
    for (const auto seed : seeds) {
      const auto run = sim::simulate_robot(*scene, world->lighting, world->waypoints, sim::RobotConfig{}, seed);
      const auto s = frame_motion_samples(run);
      samples.insert(samples.end(), s.begin(), s.end());
    }
  }
  auto fit = localize::fit_motion_model("eliazar-parr", samples);
  if (!fit) return fit.error();
  return fit->config.eliazar_parr;
}

/// Mean / max XY error of the best-lineage trajectory against a reference (truth or the laser's).
inline std::optional<localize::TrajectoryErrors> errors(const formats::Trajectory& estimate,
                                                        const formats::Trajectory& reference) {
  auto e = localize::compare_trajectories(estimate, reference);
  if (!e) return std::nullopt;
  return *e;
}

}  // namespace texgrid::test
