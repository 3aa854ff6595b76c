#pragma once
// The options of `texgrid localize` and their parsing: what to localize with, the reference poses
// (if any) and the odometry degradation experiment (off unless asked for).
#include <CLI/CLI.hpp>

#include <cstdint>
#include <optional>
#include <string>

#include "formats/rosbag/bag_log.hpp"
#include "formats/status.hpp"
#include "localize/core/localization_run.hpp"
#include "localize/core/odometry_noise.hpp"
#include "localize/sensors/sensor_factory.hpp"

namespace texgrid::cli {

struct LocalizeOptions {
  std::string map_dir, log, out_dir;
  std::string sensor_name = "laser";  ///< --sensor, read into sensor.kind by finish_localize_options
  std::string laser_model = localize::laser_model_name(localize::SensorConfig{}.laser_model);  ///< --model, into sensor.laser_model
  std::string motion = "eliazar-parr";
  bool motion_given = false;        ///< --motion on the command line (else a motion.yaml's model may choose)
  std::string motion_noise;         ///< --motion-noise NAME=VALUE,...: over motion.yaml and the defaults
  std::string motion_file;          ///< --motion-file: a motion.yaml read after the map's and the log's
  std::string odom_noise = "none";  ///< none | default | T,R,D (translation, rotation, drift sigmas)
  std::string reference;            ///< --reference REF.tum; empty: the log folder's groundtruth.tum, if any
  bool reference_from_log = false;  ///< the log's own poses are the reference (SLAM-corrected logs)
  std::uint64_t seed = 1;
  bool no_kld = false, no_recovery = false;
  bool no_plots = false;  ///< trajectories and summary only (sweeps of many runs)
  std::size_t global_candidates = 0;  ///< --global-candidates; 0: the sensor model's
  std::string camera_gaps;  ///< --camera-gaps inpaint | mask, applied to camera.score.gaps after parsing
  localize::LocalizerConfig config;
  localize::SensorConfig sensor;  ///< the sensor model: its kind, the laser model, every model's parameters
  formats::rosbag::BagLogConfig bag;  ///< how a ROS bag given as LOGDIR is read
  std::string bag_out;                ///< --bag-out: the estimate as a rosbag2 folder; "" none
  std::optional<int> storey;          ///< --storey N of a MAPDIR with storeys.yaml; default: the start pose's
};

/// --odom-noise: nullopt for "none"; "default" is OdometryNoiseConfig{}; "T,R,D" sets its sigmas.
Result<std::optional<localize::OdometryNoiseConfig>> parse_odometry_noise(const std::string& text);

/// Adds the options and positionals to the subcommand, bound to `o`.
void add_localize_options(CLI::App& sub, LocalizeOptions& o);

/// Applies what parsing leaves to be combined (e.g. --sigma2 also makes the camera's temperature constant).
/// A usage error for an unknown --sensor or --model.
Status finish_localize_options(const CLI::App& sub, LocalizeOptions& o);

/// A MAPDIR with storeys.yaml (texgrid floor on a building): points the laser and floorline sensors
/// at the map of --storey N, or of the storey whose heights hold the start pose (the reference's
/// or the log's ground truth's first z; storey 0 when neither is known). kUsage for an N it lacks,
/// kBadInput for a malformed storeys.yaml. Nothing to do for other maps.
Status select_storey_map(LocalizeOptions& o);

}  // namespace texgrid::cli
