// texgrid localize MAPDIR LOGDIR --sensor laser [--model ...] -o OUTDIR: Monte Carlo localization
// of a robot log in a floor map. Writes trajectory_best.tum, trajectory_mean.tum, summary.json and
// plots/*.png. The log's odometry is used as recorded (--odom-noise degrades it, as an experiment);
// errors are reported only against an explicit reference (--reference, the log folder's
// groundtruth.tum, or --reference-from-log); the run's own quality is reported always.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>

#include "cli/bag_input.hpp"
#include "cli/command.hpp"
#include "cli/command_table.hpp"
#include "cli/localize_options.hpp"
#include "cli/localize_outputs.hpp"
#include "cli/output_guard.hpp"
#include "cli/progress.hpp"
#include "formats/grid2d.hpp"
#include "formats/map_server_reader.hpp"
#include "formats/motion_yaml.hpp"
#include "formats/robot_log.hpp"
#include "formats/rosbag/log_bag.hpp"
#include "formats/rosbag/rosbag2_writer.hpp"
#include "localize/camera/camera_compare.hpp"
#include "localize/camera/camera_start.hpp"
#include "localize/core/localization_run.hpp"
#include "localize/core/motion_noise.hpp"
#include "localize/eval/eval.hpp"
#include "localize/eval/run_quality.hpp"
#include "localize/sensors/sensor_factory.hpp"

namespace texgrid::cli {
namespace {

namespace fs = std::filesystem;

Result<formats::Grid2D> read_map(const fs::path& map) {
  const fs::path yaml = formats::floor_yaml(map);
  if (!fs::exists(yaml)) return BadInput(fmt::format("{}: no floor map ({}) here", map.string(), formats::kFloorYaml));
  auto grid = formats::read_map_server(yaml);
  if (grid && localize::count_free_cells(*grid) == 0) return BadInput(fmt::format("{}: the map has no free cell", yaml.string()));
  return grid;
}

fs::path folder_of(const std::string& path) {
  std::error_code ec;
  return fs::is_directory(path, ec) ? fs::path(path) : fs::path(path).parent_path();
}

/// The motion model's parameters: the defaults, then MAPDIR's motion.yaml, then the log's (in
/// LOGDIR, or beside a log file), then --motion-file, then --motion-noise, each over the one
/// before. A motion.yaml's `model` chooses the model unless --motion does. Returns the files read.
Result<std::vector<fs::path>> configure_motion(LocalizeOptions& o) {
  const fs::path map_folder = folder_of(o.map_dir), log_folder = folder_of(o.log);
  std::vector<fs::path> candidates = {map_folder / formats::kMotionYaml};
  std::error_code ec;
  if (!fs::equivalent(map_folder.empty() ? "." : map_folder, log_folder.empty() ? "." : log_folder, ec))
    candidates.push_back(log_folder / formats::kMotionYaml);
  if (!o.motion_file.empty()) {
    if (!fs::is_regular_file(o.motion_file, ec)) return BadInput(fmt::format("{}: --motion-file: no such file", o.motion_file));
    candidates.push_back(o.motion_file);
  }
  std::vector<fs::path> read;
  for (const auto& path : candidates) {
    if (!fs::is_regular_file(path, ec)) continue;
    auto yaml = formats::read_motion_yaml(path, localize::motion_parameter_names(), localize::motion_model_names());
    if (!yaml) return yaml.error();
    for (const auto& [name, value] : yaml->parameters)
      if (auto st = localize::set_motion_parameter(o.config.motion, name, value); !st)
        return BadInput(fmt::format("{}: {}", path.string(), st.error().message));
    if (!yaml->model.empty() && !o.motion_given) o.motion = yaml->model;
    if (!yaml->model.empty() && o.motion_given && yaml->model != o.motion)
      spdlog::warn("{}: its parameters are for the {} model; --motion {} is used", path.string(), yaml->model, o.motion);
    read.push_back(path);
  }
  if (!o.motion_noise.empty())
    if (auto st = localize::apply_motion_parameters(o.config.motion, o.motion_noise); !st) return st.error();
  return read;
}

/// Puts the chosen reference into log.groundtruth (read_robot_log filled it from groundtruth.tum,
/// if the folder has one): --reference's file, else the log's own poses with --reference-from-log.
Result<ReferenceSource> choose_reference(formats::RobotLog& log, const LocalizeOptions& o) {
  ReferenceSource source;
  if (!o.reference.empty()) {
    auto reference = formats::read_tum(o.reference);
    if (!reference) return reference.error();
    if (reference->empty()) return BadInput(fmt::format("{}: --reference has no poses", o.reference));
    log.groundtruth = std::move(reference).value();
    source = {"file", o.reference};
  } else if (o.reference_from_log) {
    log.groundtruth.clear();
    for (const auto& s : log.scans) log.groundtruth.push_back({s.t, formats::to_pose3(s.robot_pose)});
    source = {"log", o.log};
  } else if (!log.groundtruth.empty() && is_bag_path(o.log)) {
    source = {"bag", o.log};  // the bag's --reference-topic
  } else if (!log.groundtruth.empty()) {
    source = {"groundtruth", fs::path(o.log) / "groundtruth.tum"};
  }
  return source;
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
  const auto noise = parse_odometry_noise(o.odom_noise);
  if (!noise) return report(noise.error());
  const auto motion_files = configure_motion(o);
  if (!motion_files) return report(motion_files.error());
  auto map = read_map(o.map_dir);
  if (!map) return report(map.error());
  auto log = read_log(o);
  if (!log) return report(log.error());
  if (log->scans.empty()) return report(BadInput(fmt::format("{}: the log has no laser scans", o.log)));
  auto inputs = log->files;
  if (!o.reference.empty()) inputs.push_back(o.reference);
  for (const auto& files : {floor_map_files(o.map_dir), map_dir_files(o.map_dir)})  // laser | camera sensor
    inputs.insert(inputs.end(), files.begin(), files.end());
  if (auto st = refuse_overwriting_inputs_in(o.out_dir, localize_written(), inputs); !st) return report(st);
  if (!o.bag_out.empty()) {
    const fs::path bag_out = fs::absolute(o.bag_out);
    const std::string whole[] = {bag_out.filename().string() + "/"};
    if (auto st = refuse_overwriting_inputs_in(bag_out.parent_path(), whole, inputs, "--bag-out"); !st) return report(st);
    if (auto st = formats::rosbag::Rosbag2Writer::check_destination(bag_out); !st) return report(st);
  }
  if (o.config.max_scans > 0 && log->scans.size() > o.config.max_scans) log->scans.resize(o.config.max_scans);
  if (log->groundtruth.empty() && o.reference.empty() && localize::ensure_increasing_timestamps(*log)) {
    spdlog::warn("{}: scan timestamps repeat; restamped at 10 Hz to associate poses by time", o.log);
  }
  // spreads fitted to the robot keep a start the first image chose; the defaults' do not
  const bool calibrated_motion = !motion_files->empty() || !o.motion_noise.empty();
  o.sensor.camera.tracking_candidates = localize::camera_start_candidates(calibrated_motion);
  auto sensor = localize::make_sensor_model(o.sensor, *map, o.map_dir);
  if (!sensor) return report(sensor.error());
  const auto reference = choose_reference(*log, o);  // before any degradation: the log's poses as recorded
  if (!reference) return report(reference.error());
  if (*noise) localize::degrade_scan_odometry(*log, **noise, o.seed ^ 0x9E3779B97F4A7C15ull);
  const auto initial = localize::pose_at(log->groundtruth, log->scans.front().t, 0.5).value_or(log->scans.front().robot_pose);
  ProgressBar bar("localizing", global.quiet);
  const auto result = localize::run_localization(*log, *map, *localize::make_motion_model(o.motion, o.config.motion), *sensor->model,
                                                 o.config, initial, o.seed,
                                                 [&](double f) { bar.update(f); });
  bar.finish();
  localize::RunQualityConfig quality_config;
  quality_config.converged_weight = o.config.converged_weight;
  const localize::ScanFitter fitter(*map, o.sensor.laser, quality_config.fit_sigmas);
  const auto quality = localize::assess_run(result, *log, &fitter, quality_config);
  const LocalizeRun run{*map, *log, result, quality, *reference, *noise, fitter.fit_distance(), *motion_files};
  if (auto st = write_localize_outputs(o, run); !st) return report(st);
  if (!o.bag_out.empty()) {
    if (auto st = write_estimate(o.bag_out, result); !st) return report(st);
  }
  if (sensor->camera != nullptr && !o.no_plots) {
    if (auto st = localize::write_camera_comparisons(fs::path(o.out_dir) / "plots", *sensor->camera, *log, result); !st)
      return report(st);
  }
  const std::string converged = quality.converged_update ? fmt::format("converged at update {}", *quality.converged_update)
                                                         : std::string("not converged");
  spdlog::info("localize: {} updates, {}, scan fit {:.0f}% of end points, {} odometry jumps", result.steps.size() - 1,
               converged, 100.0 * quality.mean_fit, quality.jumps.size());
  if (const auto e = localize::compare_trajectories(result.best, log->groundtruth); e && reference->present())
    spdlog::info("localize: best-lineage error vs the reference mean {:.3f} m, max {:.3f} m", e->mean_xy, e->max_xy);
  return 0;
}

}  // namespace

Command add_localize_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub = app.add_subcommand("localize", describe_command("localize"));
  auto o = std::make_shared<LocalizeOptions>();
  add_localize_options(*sub, *o);
  return {sub, [o, sub, &global] {
            if (auto st = finish_localize_options(*sub, *o); !st) return report(st);
            if (auto st = select_storey_map(*o); !st) return report(st);
            return run_localize(*o, global);
          }};
}

}  // namespace texgrid::cli
