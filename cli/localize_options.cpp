#include "cli/localize_options.hpp"

#include "cli/bag_input.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <sstream>

#include "formats/trajectory.hpp"
#include "pipeline/floor/floor_io.hpp"

namespace texgrid::cli {

Result<std::optional<localize::OdometryNoiseConfig>> parse_odometry_noise(const std::string& text) {
  if (text == "none") return std::optional<localize::OdometryNoiseConfig>();
  localize::OdometryNoiseConfig n;
  if (text == "default") return std::optional(n);
  double t = 0, r = 0, d = 0;
  char c1 = 0, c2 = 0;
  std::istringstream in(text);
  if (!(in >> t >> c1 >> r >> c2 >> d) || c1 != ',' || c2 != ',' || t < 0 || r < 0 || d < 0 || !(in >> std::ws).eof()) {
    return Error{ErrorCode::kUsage, fmt::format("--odom-noise: expected none, default or T,R,D, got '{}'", text)};
  }
  n.translation_sigma = t, n.rotation_sigma = r, n.drift_sigma = d;
  return std::optional(n);
}

void add_localize_options(CLI::App& sub, LocalizeOptions& o) {
  sub.add_option("MAPDIR", o.map_dir, "Map folder with floor.yaml, or any ROS map_server YAML (PGM or PNG image)")->required();
  sub.add_option("LOGDIR", o.log, "Robot log folder, a CARMEN .clf/.log(.gz) file, or a ROS bag (rosbag2 folder, .db3, .mcap, .bag)")->required();
  sub.add_option("-o,--output", o.out_dir, "Output folder")->required();
  sub.add_option("--sensor", o.sensor_name, localize::sensor_kind_names(" | "))->capture_default_str();
  sub.add_option("--model", o.laser_model, "Laser model: " + localize::laser_model_names(" | "))->capture_default_str();
  sub.add_option("--motion", o.motion, "Motion model: eliazar-parr | odometry")
      ->check(CLI::IsMember(localize::motion_model_names()))
      ->capture_default_str();
  sub.add_option("--motion-noise", o.motion_noise,
                 "Motion-model parameters NAME=VALUE,... (sigma_dd, ..., alpha1, ...), over motion.yaml beside the log or map");
  sub.add_option("--motion-file", o.motion_file,
                 "A motion.yaml (calibrate-motion's output) read after the one beside the map and the log");
  sub.add_option("--start-candidates", o.config.initial_candidates,
                 "Tracking: draws per particle that the first scan weighs around the start (default: the camera 10 "
                 "when the motion spreads come from a motion.yaml or --motion-noise, else 1)")
      ->check(CLI::PositiveNumber);
  auto& count = o.config.filter.particles;
  sub.add_option("--particles", count.initial, "Initial particles (KLD adapts within min..max)")
      ->default_str(std::to_string(count.initial_count()));
  sub.add_option("--min-particles", count.min, "KLD minimum")->capture_default_str();
  sub.add_option("--max-particles", count.max, "KLD maximum")->default_str(std::to_string(count.max_count()));
  sub.add_flag("--no-kld", o.no_kld, "Keep the particle count fixed");
  sub.add_flag("--no-recovery", o.no_recovery, "No augmented-MCL random particles");
  sub.add_flag("--no-plots", o.no_plots, "Write trajectories and summary.json only, no PNGs");
  sub.add_flag("--global", o.config.global, "Unknown start: particles uniform over the free space");
  sub.add_option("--global-candidates", o.global_candidates,
                 "Global: uniform draws per particle weighed by the first update (default: 40 for the laser and the camera)");
  sub.add_option("--seed", o.seed, "Random seed")->capture_default_str();
  auto* reference = sub.add_option("--reference", o.reference,
                                   "Reference poses (TUM) to report errors against; default: the log folder's groundtruth.tum");
  sub.add_flag("--reference-from-log", o.reference_from_log,
               "The log's own poses are the reference (SLAM-corrected logs such as CARMEN's)")
      ->excludes(reference);
  sub.add_option("--odom-noise", o.odom_noise,
                 "none | default | T,R,D: degrade the log's odometry (an experiment; recorded in summary.json)")
      ->capture_default_str();
  sub.add_option("--beams", o.sensor.laser.beams, "Beams used per scan")->capture_default_str();
  sub.add_option("--max-range", o.sensor.laser.max_range, "Readings at or beyond are no return [m]; 0: the log's");
  sub.add_option("--update-min-d", o.config.update_min_translation, "Update after this travel [m]")->capture_default_str();
  sub.add_option("--update-min-a", o.config.update_min_rotation, "... or this turn [rad]")->capture_default_str();
  sub.add_option("--max-scans", o.config.max_scans, "Use only the first N scans; 0: all");
  sub.add_option("--sigma2", o.sensor.camera.score.sigma2,
                 "Camera: a constant sigma^2 of exp(-l^2 / 2 sigma^2) (default: set each update from the particles' l^2 spread)");
  sub.add_option("--camera-ess", o.sensor.camera.score.target_ess_fraction,
                 "Camera: effective sample size / particles that each update's sigma^2 gives the weights")
      ->check(CLI::Range(0.01, 1.0))
      ->capture_default_str();
  sub.add_option("--camera-gaps", o.camera_gaps,
                 "Camera: pixels the map cannot color are inpainted (the paper; default) or masked out of the score")
      ->check(CLI::IsMember({"inpaint", "mask"}));
  sub.add_option("--floorline-scale", o.sensor.floorline.likelihood_scale,
                 "Floorline: factor on the summed log-likelihood (beams are not independent)")->capture_default_str();
  sub.add_option("--floorline-z-rand", o.sensor.floorline.z_rand, "Floorline: weight of a random reading")->capture_default_str();
  sub.add_option("--threads", o.config.filter.threads, "Weighting threads; 0: all");
  add_bag_options(&sub, o.bag, /*with_image=*/false);
  sub.add_option("--storey", o.storey,
                 "MAPDIR with storeys.yaml: localize on storey N's map (default: the storey holding the start pose)");
  sub.add_option("--bag-out", o.bag_out,
                 "Also write the estimate as a rosbag2 folder: /amcl_pose (PoseWithCovarianceStamped) per update, "
                 "/particlecloud (PoseArray) at the plotted steps");
}

Status finish_localize_options(const CLI::App& sub, LocalizeOptions& o) {
  const auto kind = localize::parse_sensor_kind(o.sensor_name);
  if (!kind) {
    return Error{ErrorCode::kUsage,
                 fmt::format("localize: unknown --sensor '{}' ({})", o.sensor_name, localize::sensor_kind_names())};
  }
  o.sensor.kind = *kind;
  const auto model = localize::parse_laser_model(o.laser_model);
  if (!model) {
    return Error{ErrorCode::kUsage,
                 fmt::format("localize: unknown --model '{}' ({})", o.laser_model, localize::laser_model_names())};
  }
  o.sensor.laser_model = *model;
  o.motion_given = sub.count("--motion") > 0;
  if (o.camera_gaps == localize::gap_scoring_name(localize::GapScoring::kMask)) o.sensor.camera.score.gaps = localize::GapScoring::kMask;
  if (sub.count("--sigma2") > 0) o.sensor.camera.score.temperature = localize::Temperature::kConstant;
  if (o.no_kld) o.config.filter.kld.enabled = false;
  if (o.no_recovery) o.config.filter.recovery.enabled = false;
  if (o.global_candidates > 0) o.config.global_candidates = o.global_candidates;
  return {};
}

namespace {

/// z of the first pose of the reference trajectory, or of LOGDIR/groundtruth.tum, when there is one.
std::optional<double> start_height(const LocalizeOptions& o) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path tum = o.reference;
  if (tum.empty() && fs::is_directory(o.log, ec)) tum = fs::path(o.log) / "groundtruth.tum";
  if (tum.empty() || !fs::exists(tum, ec)) return std::nullopt;
  auto trajectory = formats::read_tum(tum);
  if (!trajectory || trajectory->empty()) return std::nullopt;
  return trajectory->front().pose.translation().z();
}

}  // namespace

Status select_storey_map(LocalizeOptions& o) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path yaml = fs::path(o.map_dir) / pipeline::kStoreysYaml;
  const bool has_storeys = fs::is_directory(o.map_dir, ec) && fs::exists(yaml, ec);
  if (!has_storeys) {
    if (o.storey) return Error{ErrorCode::kUsage, fmt::format("localize: --storey: {} has no {}", o.map_dir, pipeline::kStoreysYaml)};
    return {};
  }
  if (o.sensor.kind == localize::SensorKind::camera) return {};  // the camera renders the whole 3D map
  auto storeys = pipeline::read_storeys_yaml(yaml);
  if (!storeys) return storeys.error();
  std::size_t pick = 0;
  if (o.storey) {
    if (*o.storey < 0 || *o.storey >= static_cast<int>(storeys->size()))
      return Error{ErrorCode::kUsage, fmt::format("localize: --storey {}: {} lists {} storey(s), 0..{}", *o.storey, yaml.string(),
                                                  storeys->size(), static_cast<int>(storeys->size()) - 1)};
    pick = static_cast<std::size_t>(*o.storey);
  } else if (const auto z = start_height(o)) {
    for (std::size_t k = 0; k < storeys->size(); ++k)
      if (*z >= (*storeys)[k].from_z && *z < (*storeys)[k].to_z) pick = k;
  } else {
    spdlog::info("localize: the start height is unknown: storey 0 of {} (--storey N picks another)", yaml.string());
  }
  o.map_dir = (fs::path(o.map_dir) / (*storeys)[pick].map).string();
  spdlog::info("localize: storey {} (floor z {:.2f} m): {}", pick, (*storeys)[pick].elevation, o.map_dir);
  return {};
}

}  // namespace texgrid::cli
