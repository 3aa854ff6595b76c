// texgrid localize MAPDIR LOGDIR --sensor laser [--model ...] -o OUTDIR: Monte Carlo localization
// of a robot log in a floor map. Writes trajectory_best.tum, trajectory_mean.tum, summary.json and
// plots/*.png. Real CARMEN "corrected" logs have the corrected pose as odometry: without ground
// truth the log's poses become the reference and the odometry is degraded (--odom-noise).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/bag_input.hpp"
#include "cli/command.hpp"
#include "cli/output_guard.hpp"
#include "cli/progress.hpp"
#include "formats/atomic_file.hpp"
#include "formats/grid2d.hpp"
#include "formats/robot_log.hpp"
#include "formats/rosbag/log_bag.hpp"
#include "formats/rosbag/rosbag2_writer.hpp"
#include "localize/core/eval.hpp"
#include "localize/core/laser_models.hpp"
#include "localize/core/localization_run.hpp"
#include "localize/core/odometry_noise.hpp"
#include "localize/core/plots.hpp"
#include "localize/camera/camera_compare.hpp"
#include "localize/camera/camera_sensor_model.hpp"
#include "localize/floorline/floorline_sensor_model.hpp"

namespace texgrid::cli {
namespace {

namespace fs = std::filesystem;

struct LocalizeOptions {
  std::string map_dir, log, out_dir;
  std::string sensor = "laser", model = "likelihood", motion = "eliazar-parr";
  std::string odom_noise = "auto";  ///< auto | none | T,R,D (translation, rotation, drift sigmas)
  std::uint64_t seed = 1;
  bool no_kld = false, no_recovery = false;
  bool no_plots = false;  ///< trajectories and summary only (sweeps of many runs)
  std::size_t global_candidates = 0;  ///< --global-candidates; 0: the sensor model's
  std::string camera_gaps;  ///< --camera-gaps inpaint | mask, applied to camera.score.gaps after parsing
  localize::LocalizerConfig config;
  localize::LaserModelConfig laser;
  localize::CameraModelConfig camera;
  localize::FloorlineModelConfig floorline;
  formats::rosbag::BagLogConfig bag;  ///< how a ROS bag given as LOGDIR is read
  std::string bag_out;                ///< --bag-out: the estimate as a rosbag2 folder; "" none
};

Result<localize::OdometryNoiseConfig> parse_noise(const std::string& text) {
  localize::OdometryNoiseConfig n;
  if (text == "auto") return n;
  if (text == "none") return localize::OdometryNoiseConfig{0, 0, 0, 0, 0};
  double t = 0, r = 0, d = 0;
  char c1 = 0, c2 = 0;
  std::istringstream in(text);
  if (!(in >> t >> c1 >> r >> c2 >> d) || c1 != ',' || c2 != ',' || t < 0 || r < 0 || d < 0) {
    return Error{ErrorCode::kUsage, fmt::format("--odom-noise: expected auto, none or T,R,D, got '{}'", text)};
  }
  n.translation_sigma = t, n.rotation_sigma = r, n.drift_sigma = d;
  return n;
}

Result<formats::Grid2D> read_map(const fs::path& map) {
  const fs::path yaml = formats::floor_yaml(map);
  if (!fs::exists(yaml)) return BadInput(fmt::format("{}: no floor map ({}) here", map.string(), formats::kFloorYaml));
  auto grid = formats::read_map_server(yaml);
  if (grid && localize::count_free_cells(*grid) == 0) return BadInput(fmt::format("{}: the map has no free cell", yaml.string()));
  return grid;
}

Result<std::unique_ptr<localize::SensorModel>> make_sensor(const LocalizeOptions& o, const formats::Grid2D& map) {
  if (o.sensor == "floorline") return std::unique_ptr<localize::SensorModel>(new localize::FloorlineSensorModel(map, o.floorline));
  if (o.sensor == "camera") {  // the 3D textured grid of MAPDIR, rendered (issue 8)
    auto scene = localize::load_voxel_scene(o.map_dir);
    if (!scene) return scene.error();
    return std::unique_ptr<localize::SensorModel>(new localize::CameraSensorModel(std::move(scene).value(), o.camera));
  }
  if (o.sensor != "laser") {
    return Error{ErrorCode::kUsage, fmt::format("localize: --sensor {} is not available in this build (laser is)", o.sensor)};
  }
  if (o.model == "likelihood") return std::unique_ptr<localize::SensorModel>(new localize::LikelihoodFieldModel(map, o.laser));
  if (o.model == "beam") return std::unique_ptr<localize::SensorModel>(new localize::BeamModel(map, o.laser));
  if (o.model == "propagation") return std::unique_ptr<localize::SensorModel>(new localize::PropagationModel(map, o.laser));
  return Error{ErrorCode::kUsage, fmt::format("localize: unknown --model '{}'", o.model)};
}

std::unique_ptr<localize::MotionModel> make_motion(const std::string& name) {
  if (name == "odometry") return std::make_unique<localize::OdometryMotionModel>();
  return std::make_unique<localize::EliazarParrMotionModel>();
}

/// The reference is the ground truth, else (a corrected log) the log's own poses before the odometry
/// is degraded. Returns whether the odometry was degraded.
bool prepare_log(formats::RobotLog& log, const LocalizeOptions& o, const localize::OdometryNoiseConfig& noise) {
  const bool degrade = noise.enabled() && (o.odom_noise != "auto" || log.groundtruth.empty());
  if (log.groundtruth.empty()) {
    for (const auto& s : log.scans) log.groundtruth.push_back({s.t, formats::to_pose3(s.robot_pose)});
  }
  if (degrade) localize::degrade_scan_odometry(log, noise, o.seed ^ 0x9E3779B97F4A7C15ull);
  return degrade;
}

nlohmann::json errors_json(const formats::Trajectory& est, const formats::Trajectory& ref) {
  const auto e = localize::compare_trajectories(est, ref);
  if (!e) return nullptr;
  return {{"matched", e->matched}, {"mean_xy_m", e->mean_xy}, {"max_xy_m", e->max_xy}, {"ate_rmse_m", e->ate_rmse},
          {"final_xy_m", e->final_xy}, {"mean_heading_deg", e->mean_heading_deg}};
}

nlohmann::json summary_json(const LocalizeOptions& o, const localize::LocalizationResult& r, const formats::RobotLog& log,
                            bool degraded) {
  nlohmann::json particles = nlohmann::json::array(), n_eff = nlohmann::json::array(), ms = nlohmann::json::array();
  nlohmann::json delayed = nlohmann::json::array(), zero_weight = nlohmann::json::array();
  std::size_t delayed_count = 0;
  double total_ms = 0.0;
  for (std::size_t i = 1; i < r.steps.size(); ++i) {
    particles.push_back(r.steps[i].stats.particles_weighted);
    n_eff.push_back(r.steps[i].stats.n_eff);
    ms.push_back(r.steps[i].update_ms);
    delayed.push_back(r.steps[i].stats.resampling_delayed);
    zero_weight.push_back(r.steps[i].stats.zero_weight);
    delayed_count += r.steps[i].stats.resampling_delayed ? 1 : 0;
    total_ms += r.steps[i].update_ms;
  }
  const std::size_t updates = r.steps.size() - 1;
  nlohmann::json j = {{"map", o.map_dir}, {"log", o.log}, {"sensor", o.sensor}, {"model", o.model},
                      {"motion", o.motion}, {"seed", o.seed}, {"global", o.config.global},
                      {"particles_requested", o.config.particles},
                      {"steps", r.steps.size()}, {"updates", updates}, {"scans_used", r.scans_used},
                      {"scans_skipped", r.scans_skipped}, {"odometry_degraded", degraded},
                      {"particles", particles}, {"n_eff", n_eff}, {"update_ms", ms},
                      {"mean_update_ms", updates > 0 ? total_ms / double(updates) : 0.0},
                      {"convergence_step", r.convergence_step ? nlohmann::json(*r.convergence_step) : nlohmann::json(nullptr)},
                      {"stays_converged", r.stays_converged}, {"resampling_delayed", delayed},
                      {"delayed_resamplings", delayed_count}, {"zero_weight_particles", zero_weight}};
  if (o.sensor == "camera") {  // the sensor model's parameters (section V-B)
    const auto& score = o.camera.score;
    j["camera"] = {{"sigma2", score.sigma2}, {"t1", score.missing_texture_t1}, {"t2", score.delayed_t2},
                   {"max_missing_occupancy", score.max_missing_occupancy},
                   {"gaps", localize::gap_scoring_name(score.gaps)}};
  }
  j["errors"] = {{"best", errors_json(r.best, log.groundtruth)}, {"mean", errors_json(r.mean, log.groundtruth)},
                 {"dead_reckoning", errors_json(r.dead_reckoning, log.groundtruth)}};
  return j;
}

Status write_plots(const fs::path& dir, const formats::Grid2D& map, const localize::LocalizationResult& r,
                   const formats::RobotLog& log) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return BadInput(fmt::format("{}: cannot create: {}", dir.string(), ec.message()));
  const std::vector<localize::PlotPath> paths = {{"ground truth / reference", &log.groundtruth, {0, 160, 0}},
                                                 {"dead reckoning", &r.dead_reckoning, {0, 140, 255}},
                                                 {"estimate (best lineage)", &r.best, {255, 60, 0}}};
  if (auto st = localize::write_png(dir / "trajectories.png", localize::plot_trajectories(map, paths)); !st) return st;
  for (const auto& s : r.snapshots) {
    const double t = r.steps[s.step].t;
    const auto truth = localize::pose_at(log.groundtruth, t, 0.05);
    const auto image = localize::plot_particles(map, s.poses, s.weights, truth ? &*truth : nullptr,
                                                fmt::format("step {} ({} particles)", s.step, s.poses.size()));
    if (auto st = localize::write_png(dir / fmt::format("particles_step_{:04d}.png", s.step), image); !st) return st;
  }
  return {};
}

/// Every name write_outputs, write_plots and the camera comparisons write under OUTDIR.
const std::string kWritten[] = {"trajectory_best.tum", "trajectory_mean.tum", "dead_reckoning.tum", "reference.tum",
                                "summary.json", "plots/trajectories.png", "plots/particles_step_*.png",
                                "plots/compare_*.png"};

Status write_outputs(const LocalizeOptions& o, const formats::Grid2D& map, const localize::LocalizationResult& r,
                     const formats::RobotLog& log, bool degraded) {
  const fs::path out(o.out_dir);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) return BadInput(fmt::format("{}: cannot create the output folder: {}", out.string(), ec.message()));
  for (const auto& [name, trajectory] : {std::pair{"trajectory_best.tum", &r.best}, std::pair{"trajectory_mean.tum", &r.mean},
                                         std::pair{"dead_reckoning.tum", &r.dead_reckoning}, std::pair{"reference.tum", &log.groundtruth}}) {
    if (auto st = formats::write_tum(out / name, *trajectory); !st) return st;
  }
  const auto summary = summary_json(o, r, log, degraded);
  if (auto st = formats::write_file_atomic(out / "summary.json", [&](std::ostream& s) {
        s << summary.dump(2) << "\n";
        return Status{};
      }); !st) {
    return st;
  }
  return o.no_plots ? Status{} : write_plots(out / "plots", map, r, log);
}

/// LOGDIR as a robot log folder or CARMEN file, or a ROS bag read with the --scan/--odom/... options.
Result<formats::RobotLog> read_log(const LocalizeOptions& o) {
  if (!is_bag_path(o.log)) return formats::read_robot_log(o.log);
  std::vector<fs::path> files;
  auto run = read_bag_run(o.log, o.bag, &files);
  if (!run) return run.error();
  formats::RobotLog log = std::move(run->log);
  log.dir = o.log;
  log.files = std::move(files);
  return log;
}

/// --bag-out: /amcl_pose (mean and particle covariance) per step, /particlecloud at the kept snapshots.
Status write_estimate(const fs::path& dir, const localize::LocalizationResult& r) {
  std::vector<formats::rosbag::EstimateStep> steps;
  for (std::size_t i = 0; i < r.steps.size(); ++i) {
    formats::rosbag::EstimateStep e;
    e.t = r.steps[i].t;
    e.pose = r.steps[i].mean;
    std::copy(r.steps[i].covariance.begin(), r.steps[i].covariance.end(), e.covariance);
    for (const auto& s : r.snapshots)
      if (s.step == i) e.particles = s.poses;
    steps.push_back(std::move(e));
  }
  return formats::rosbag::write_estimate_bag(dir, steps);
}

int run_localize(LocalizeOptions o, const GlobalOptions& global) {
  // A bag's odometry is the robot's own (not a corrected pose, as in CARMEN "corrected" logs): auto
  // leaves it as recorded.
  if (o.odom_noise == "auto" && is_bag_path(o.log)) o.odom_noise = "none";
  const auto noise = parse_noise(o.odom_noise);
  if (!noise) return report(noise.error());
  auto map = read_map(o.map_dir);
  if (!map) return report(map.error());
  auto log = read_log(o);
  if (!log) return report(log.error());
  if (log->scans.empty()) return report(BadInput(fmt::format("{}: the log has no laser scans", o.log)));
  auto inputs = log->files;
  for (const auto& files : {floor_map_files(o.map_dir), map_dir_files(o.map_dir)})  // laser | camera sensor
    inputs.insert(inputs.end(), files.begin(), files.end());
  if (auto st = refuse_overwriting_inputs_in(o.out_dir, kWritten, inputs); !st) return report(st);
  if (!o.bag_out.empty()) {
    const fs::path bag_out = fs::absolute(o.bag_out);
    const std::string whole[] = {bag_out.filename().string() + "/"};
    if (auto st = refuse_overwriting_inputs_in(bag_out.parent_path(), whole, inputs, "--bag-out"); !st) return report(st);
    if (auto st = formats::rosbag::Rosbag2Writer::check_destination(bag_out); !st) return report(st);
  }
  if (o.config.max_scans > 0 && log->scans.size() > o.config.max_scans) log->scans.resize(o.config.max_scans);
  if (log->groundtruth.empty() && localize::ensure_increasing_timestamps(*log)) {
    spdlog::warn("{}: scan timestamps repeat; restamped at 10 Hz to associate poses by time", o.log);
  }
  auto sensor = make_sensor(o, *map);
  if (!sensor) return report(sensor.error());
  const bool degraded = prepare_log(*log, o, *noise);
  const auto initial = localize::pose_at(log->groundtruth, log->scans.front().t, 0.5).value_or(log->scans.front().robot_pose);
  if (o.no_kld) o.config.filter.kld.enabled = false;
  if (o.no_recovery) o.config.filter.recovery.enabled = false;
  if (o.global_candidates > 0) o.config.global_candidates = o.global_candidates;
  o.config.filter.kld.max_particles = std::max(o.config.filter.kld.max_particles, o.config.particles);
  o.config.filter.kld.min_particles = std::min(o.config.filter.kld.min_particles, o.config.particles);
  ProgressBar bar("localizing", global.quiet);
  const auto result = localize::run_localization(*log, *map, *make_motion(o.motion), **sensor, o.config, initial, o.seed,
                                                 [&](double f) { bar.update(f); });
  bar.finish();
  if (auto st = write_outputs(o, *map, result, *log, degraded); !st) return report(st);
  if (!o.bag_out.empty()) {
    if (auto st = write_estimate(o.bag_out, result); !st) return report(st);
  }
  if (const auto* camera = dynamic_cast<const localize::CameraSensorModel*>(sensor->get()); camera && !o.no_plots) {
    if (auto st = localize::write_camera_comparisons(fs::path(o.out_dir) / "plots", *camera, *log, result); !st) return report(st);
  }
  const auto e = localize::compare_trajectories(result.best, log->groundtruth);
  if (e) spdlog::info("localize: {} updates, best-lineage error mean {:.3f} m, max {:.3f} m", result.steps.size() - 1, e->mean_xy, e->max_xy);
  return 0;
}

}  // namespace

Command add_localize_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub = app.add_subcommand("localize", "Monte Carlo localization of a robot log in a floor map");
  auto o = std::make_shared<LocalizeOptions>();
  sub->add_option("MAPDIR", o->map_dir, "Map folder with floor.yaml, or any ROS map_server YAML (PGM or PNG image)")->required();
  sub->add_option("LOGDIR", o->log, "Robot log folder, a CARMEN .clf/.log(.gz) file, or a ROS bag (rosbag2 folder, .db3, .mcap, .bag)")->required();
  sub->add_option("-o,--output", o->out_dir, "Output folder")->required();
  sub->add_option("--sensor", o->sensor, "laser | camera | floorline")->capture_default_str();
  sub->add_option("--model", o->model, "Laser model: likelihood | beam | propagation")->capture_default_str();
  sub->add_option("--motion", o->motion, "Motion model: eliazar-parr | odometry")->capture_default_str();
  sub->add_option("--particles", o->config.particles, "Initial particles (KLD adapts within min..max)")->capture_default_str();
  sub->add_option("--min-particles", o->config.filter.kld.min_particles, "KLD minimum")->capture_default_str();
  sub->add_option("--max-particles", o->config.filter.kld.max_particles, "KLD maximum")->capture_default_str();
  sub->add_flag("--no-kld", o->no_kld, "Keep the particle count fixed");
  sub->add_flag("--no-recovery", o->no_recovery, "No augmented-MCL random particles");
  sub->add_flag("--no-plots", o->no_plots, "Write trajectories and summary.json only, no PNGs");
  sub->add_flag("--global", o->config.global, "Unknown start: particles uniform over the free space");
  sub->add_option("--global-candidates", o->global_candidates,
                  "Global: uniform draws per particle weighed by the first update (default: 40 for the laser and the camera)");
  sub->add_option("--seed", o->seed, "Random seed")->capture_default_str();
  sub->add_option("--odom-noise", o->odom_noise, "auto | none | T,R,D: odometry degradation (auto: CARMEN logs without ground truth; never bags)")->capture_default_str();
  sub->add_option("--beams", o->laser.beams, "Beams used per scan")->capture_default_str();
  sub->add_option("--max-range", o->laser.max_range, "Readings at or beyond are no return [m]; 0: the log's");
  sub->add_option("--update-min-d", o->config.update_min_translation, "Update after this travel [m]")->capture_default_str();
  sub->add_option("--update-min-a", o->config.update_min_rotation, "... or this turn [rad]")->capture_default_str();
  sub->add_option("--max-scans", o->config.max_scans, "Use only the first N scans; 0: all");
  sub->add_option("--sigma2", o->camera.score.sigma2, "Camera: sigma^2 of exp(-l^2 / 2 sigma^2)")->capture_default_str();
  sub->add_option("--camera-gaps", o->camera_gaps,
                  "Camera: pixels the map cannot color are inpainted (the paper; default) or masked out of the score")
      ->check(CLI::IsMember({"inpaint", "mask"}));
  sub->add_option("--floorline-scale", o->floorline.likelihood_scale,
                  "Floorline: factor on the summed log-likelihood (beams are not independent)")->capture_default_str();
  sub->add_option("--floorline-z-rand", o->floorline.z_rand, "Floorline: weight of a random reading")->capture_default_str();
  sub->add_option("--threads", o->config.filter.threads, "Weighting threads; 0: all");
  add_bag_options(sub, o->bag, /*with_image=*/false);
  sub->add_option("--bag-out", o->bag_out,
                  "Also write the estimate as a rosbag2 folder: /amcl_pose (PoseWithCovarianceStamped) per update, "
                  "/particlecloud (PoseArray) at the plotted steps");
  return {sub, [o, sub, &global] {
            // --particles alone fixes the largest set too (KLD may still shrink it).
            if (sub->count("--particles") > 0 && sub->count("--max-particles") == 0) {
              o->config.filter.kld.max_particles = o->config.particles;
            }
            if (o->camera_gaps == localize::gap_scoring_name(localize::GapScoring::kMask))
              o->camera.score.gaps = localize::GapScoring::kMask;
            return run_localize(*o, global);
          }};
}

}  // namespace texgrid::cli
