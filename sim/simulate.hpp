#pragma once
// `texgrid simulate`: a world -> colored terrestrial scans with perturbed and true poses, a robot
// run (laser, camera, odometry, ground truth) and a mesh of the world, all in one output folder.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "formats/status.hpp"
#include "sim/robot_sim.hpp"
#include "sim/scanner_sim.hpp"
#include "sim/world.hpp"

namespace texgrid::sim {

struct SimConfig {
  ScannerConfig scanner;
  RobotConfig robot;
  int max_stations = 0;               ///< scan only the first N stations of each storey (0 = all)
  // Initial poses of every station but the first (the reference that defines the frame):
  double pose_noise_xy_m = 0.3;       ///< uniform +- this in x and y [m]
  double pose_noise_z_m = 0.05;       ///< ... in z [m]
  double pose_noise_yaw_deg = 5.0;    ///< ... in yaw [deg]
  double pose_noise_tilt_deg = 1.0;   ///< ... in roll and pitch [deg]
  std::uint64_t seed = 1;
};

/// "small" (tests: 3 scans per storey at 0.6 deg, 12 robot frames per run; seconds), "demo" (every
/// station at 0.3 deg, whole loops), "building" (every station at 0.5 deg, whole loops: a building's
/// scores of stations in minutes) or "full" (paper scale: every station at 0.06 deg, millions of
/// points per scan, the whole loop). kUsage otherwise.
Result<SimConfig> preset_config(const std::string& preset);

struct SimSummary {
  std::vector<std::size_t> scan_points;  ///< points per scan written
  std::size_t robot_frames = 0;
  double robot_distance_m = 0.0;          ///< true path length driven
  std::vector<std::filesystem::path> files;  ///< the main artefacts written
};

/// Writes DIR/scans/scan_NN.ply, DIR/scans.yaml (perturbed poses), DIR/scans_groundtruth.yaml,
/// DIR/robot/{log.clf, camera.yaml, images.csv, images/*.png, groundtruth.tum}, DIR/world.glb; a
/// world with storeys gets one robot log folder per storey, DIR/robot/storey_K/ (K = 0 bottom up).
/// Deterministic in config.seed. Fails (kBadInput) when a file cannot be written.
Result<SimSummary> simulate_world(const World& world, const SimConfig& config, const std::filesystem::path& out_dir,
                                  const std::function<void(double)>& progress = {});

}  // namespace texgrid::sim
