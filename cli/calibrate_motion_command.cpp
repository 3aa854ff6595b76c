// texgrid calibrate-motion LOGDIR [--reference REF.tum | --reference-from-log | --map MAPDIR] -o motion.yaml
// [--motion MODEL] [--plot RESIDUALS.png] [--json]: maximum-likelihood fit of a motion model's
// noise terms to the log's odometry increments against reference increments, over the increments
// the filter applies (scans gated by --update-min-d / --update-min-a as in localize); with --map
// and no reference, Eliazar & Parr's EM (localize, fit to the localized trajectory, repeat). Writes
// motion.yaml (the file localize reads beside a log or a map) and reports the fit on stderr (and
// stdout with --json).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/command.hpp"
#include "cli/command_table.hpp"
#include "cli/localize_options.hpp"
#include "cli/output_guard.hpp"
#include "formats/map_server_reader.hpp"
#include "formats/motion_yaml.hpp"
#include "formats/robot_log.hpp"
#include "formats/trajectory.hpp"
#include "localize/core/free_space.hpp"
#include "localize/core/localization_run.hpp"
#include "localize/core/motion_em.hpp"
#include "localize/core/motion_fit.hpp"
#include "localize/core/odometry_noise.hpp"
#include "localize/eval/motion_fit_plot.hpp"
#include "localize/eval/plots.hpp"
#include "localize/laser/laser_models.hpp"

namespace texgrid::cli {
namespace {

namespace fs = std::filesystem;

struct CalibrateOptions {
  std::string log, reference, output, plot, map, motion = "eliazar-parr", odom_noise = "none";
  bool reference_from_log = false, json = false, fit_bias = false;
  double max_dt = 0.05;  ///< [s] a scan's reference pose is the nearest within this
  std::uint64_t seed = 1;
  localize::LocalizerConfig filter;  ///< its update gate
};

/// The odometry and reference poses of the scans the filter would update at (the first scan,
/// then each one that moved update_min_translation or turned update_min_rotation since the last).
Result<std::pair<std::vector<formats::Pose2>, std::vector<formats::Pose2>>> update_poses(
    const formats::RobotLog& log, const formats::Trajectory& reference, const CalibrateOptions& o,
    const std::string& reference_name) {
  std::vector<formats::Pose2> odometry, truth;
  std::size_t updates = 0, unmatched = 0;
  for (const auto& scan : log.scans) {
    if (!odometry.empty()) {
      const auto delta = formats::between(scan.robot_pose, odometry.back());
      if (std::hypot(delta.x, delta.y) < o.filter.update_min_translation &&
          std::abs(delta.yaw) < o.filter.update_min_rotation)
        continue;
    }
    ++updates;
    const auto ref = localize::pose_at(reference, scan.t, o.max_dt);
    if (!ref) {  // skipped: the increment runs on to the next scan that has a reference pose
      ++unmatched;
      continue;
    }
    odometry.push_back(scan.robot_pose);
    truth.push_back(*ref);
  }
  if (unmatched > 0)
    spdlog::warn("calibrate-motion: {} update scans have no {} pose within {} s", unmatched, reference_name, o.max_dt);
  if (updates < 2)
    return BadInput(fmt::format("{}: the odometry never moves {} m or turns {} rad: no increment to fit", o.log,
                                o.filter.update_min_translation, o.filter.update_min_rotation));
  if (odometry.size() < 2)
    return BadInput(fmt::format("{}: fewer than two scans have a {} pose within {} s (times {}..{})", o.log,
                                reference_name, o.max_dt, log.scans.front().t, log.scans.back().t));
  return std::make_pair(std::move(odometry), std::move(truth));
}

/// Without reference poses: EM on the map (localize/core/motion_em.hpp), tracking from the first
/// scan's odometry pose as localize does.
int run_em(const CalibrateOptions& o, const GlobalOptions& global, formats::RobotLog log,
           const std::optional<localize::OdometryNoiseConfig>& noise) {
  const fs::path yaml = formats::floor_yaml(o.map);
  if (!fs::exists(yaml)) return report(BadInput(fmt::format("{}: no floor map ({}) here", o.map, formats::kFloorYaml)));
  auto map = formats::read_map_server(yaml);
  if (!map) return report(map.error());
  if (localize::count_free_cells(*map) == 0) return report(BadInput(fmt::format("{}: the map has no free cell", yaml.string())));
  if (noise) localize::degrade_scan_odometry(log, *noise, o.seed ^ 0x9E3779B97F4A7C15ull);
  // The E-step weighs with the scan's likelihood, not the tracker's flattened one (em_laser_config).
  const localize::LikelihoodFieldModel sensor(*map, localize::em_laser_config({}, map->resolution));
  if (!global.quiet) spdlog::info("calibrate-motion: no reference poses; EM on {} (localize, fit, repeat)", o.map);
  const auto em = localize::calibrate_motion_em(o.motion, log, *map, sensor, o.filter, log.scans.front().robot_pose, o.seed);
  if (!em) return report(BadInput(fmt::format("{}: {}", o.log, em.error().message)));
  const auto& fit = em->fit;
  formats::MotionYaml motion_yaml{o.motion, fit.parameters};
  const std::vector<std::string> header = {
      fmt::format("texgrid calibrate-motion {}: {} model learned without reference poses (EM on {}, {} iterations{})",
                  o.log, o.motion, o.map, em->iterations.size(), em->converged ? "" : ", not converged"),
      fmt::format("log-likelihood against the localized trajectory {:.1f}", fit.log_likelihood)};
  if (auto st = formats::write_motion_yaml(o.output, motion_yaml, header); !st) return report(st);
  if (!o.plot.empty())
    if (auto st = localize::write_png(o.plot, localize::plot_motion_residuals(fit)); !st) return report(st);
  if (!global.quiet) {
    for (std::size_t i = 0; i < em->iterations.size(); ++i)
      spdlog::info("  EM iteration {}: log-likelihood {:.1f}, largest parameter change {:.1f}%", i + 1,
                   em->iterations[i].log_likelihood, 100.0 * em->iterations[i].max_change);
    for (const auto& [name, value] : fit.parameters) spdlog::info("  {:<9} {:.6g}", name, value);
    if (!em->converged) spdlog::warn("calibrate-motion: EM did not settle within {} iterations", em->iterations.size());
    spdlog::info("calibrate-motion: wrote {}", o.output);
  }
  if (o.json) {
    nlohmann::json parameters = nlohmann::json::object();
    for (const auto& [name, value] : fit.parameters) parameters[name] = value;
    const nlohmann::json j = {{"log", o.log},           {"map", o.map},
                              {"model", o.motion},      {"parameters", parameters},
                              {"log_likelihood", fit.log_likelihood},
                              {"em_iterations", em->iterations.size()},
                              {"converged", em->converged}, {"output", o.output}};
    std::cout << j.dump() << "\n";
  }
  return 0;
}

int run_calibrate(const CalibrateOptions& o, const GlobalOptions& global) {
  const auto noise = parse_odometry_noise(o.odom_noise);
  if (!noise) return report(noise.error());
  auto log = formats::read_robot_log(o.log);
  if (!log) return report(log.error());
  if (log->scans.size() < 2) return report(BadInput(fmt::format("{}: the log has fewer than two laser scans", o.log)));
  auto inputs = log->files;
  if (!o.reference.empty()) inputs.push_back(o.reference);
  if (!o.map.empty()) inputs.push_back(formats::floor_yaml(o.map));
  if (auto st = refuse_overwriting_inputs(o.output, inputs); !st) return report(st);
  if (auto st = refuse_overwriting_inputs(o.plot, inputs, "--plot"); !o.plot.empty() && !st) return report(st);

  std::string reference_name = "reference";
  formats::Trajectory reference;
  if (!o.reference.empty()) {
    auto file = formats::read_tum(o.reference);
    if (!file) return report(file.error());
    reference = std::move(file).value();
    reference_name = o.reference;
  } else if (o.reference_from_log) {
    if (!noise->has_value())
      spdlog::warn("calibrate-motion: --reference-from-log without --odom-noise compares the log's poses with themselves");
    if (localize::ensure_increasing_timestamps(*log))
      spdlog::warn("{}: scan timestamps repeat; restamped at 10 Hz to associate poses by time", o.log);
    for (const auto& s : log->scans) reference.push_back({s.t, formats::to_pose3(s.robot_pose)});
    reference_name = "log";
  } else if (!log->groundtruth.empty() && o.map.empty()) {
    reference = log->groundtruth;
    reference_name = (fs::path(o.log) / "groundtruth.tum").string();
  } else if (!o.map.empty()) {
    return run_em(o, global, std::move(log).value(), *noise);
  } else {
    return report(BadInput(fmt::format(
        "{}: no reference poses: give --reference REF.tum, put a groundtruth.tum in the log folder, or use "
        "--reference-from-log for a corrected log, or --map MAPDIR to learn without a reference (EM)",
        o.log)));
  }
  if (reference.empty()) return report(BadInput(fmt::format("{}: the reference has no poses", reference_name)));
  // The same degradation localize applies for the same --odom-noise and --seed.
  if (*noise) localize::degrade_scan_odometry(*log, **noise, o.seed ^ 0x9E3779B97F4A7C15ull);

  const auto poses = update_poses(*log, reference, o, reference_name);
  if (!poses) return report(poses.error());
  const auto samples = localize::motion_samples(poses->first, poses->second);
  localize::MotionFitConfig fit_config;
  fit_config.fit_bias = o.fit_bias;
  const auto fit = localize::fit_motion_model(o.motion, samples, localize::MotionNoiseConfig{}, fit_config);
  if (!fit) return report(BadInput(fmt::format("{}: {}", o.log, fit.error().message)));

  formats::MotionYaml yaml{o.motion, fit->parameters};
  const std::vector<std::string> header = {
      fmt::format("texgrid calibrate-motion {}: {} model fitted to {} update increments against {}", o.log, o.motion,
                  fit->samples_used, reference_name),
      fmt::format("log-likelihood {:.1f} (the defaults: {:.1f})", fit->log_likelihood, fit->start_log_likelihood)};
  if (auto st = formats::write_motion_yaml(o.output, yaml, header); !st) return report(st);
  if (!o.plot.empty())
    if (auto st = localize::write_png(o.plot, localize::plot_motion_residuals(*fit)); !st) return report(st);

  if (!global.quiet) {
    spdlog::info("calibrate-motion: {} model, {} increments used, {} skipped (no motion), {} EM iterations", o.motion,
                 fit->samples_used, fit->samples_skipped, fit->iterations);
    for (const auto& [name, value] : fit->parameters) spdlog::info("  {:<9} {:.6g}", name, value);
    spdlog::info("calibrate-motion: log-likelihood {:.1f} (defaults {:.1f}); wrote {}", fit->log_likelihood,
                 fit->start_log_likelihood, o.output);
  }
  if (o.json) {
    nlohmann::json parameters = nlohmann::json::object();
    for (const auto& [name, value] : fit->parameters) parameters[name] = value;
    const nlohmann::json j = {{"log", o.log},
                              {"reference", reference_name},
                              {"model", o.motion},
                              {"parameters", parameters},
                              {"log_likelihood", fit->log_likelihood},
                              {"default_log_likelihood", fit->start_log_likelihood},
                              {"increments_used", fit->samples_used},
                              {"increments_skipped", fit->samples_skipped},
                              {"output", o.output}};
    std::cout << j.dump() << "\n";
  }
  return 0;
}

}  // namespace

Command add_calibrate_motion_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub = app.add_subcommand("calibrate-motion", describe_command("calibrate-motion"));
  auto o = std::make_shared<CalibrateOptions>();
  sub->add_option("LOGDIR", o->log, "Robot log folder or CARMEN log file")->required();
  sub->add_option("-o,--output", o->output, "motion.yaml to write (localize reads it beside a log or a map)")->required();
  sub->add_option("--motion", o->motion, "Motion model to fit: eliazar-parr | odometry")
      ->check(CLI::IsMember(localize::motion_model_names()))
      ->capture_default_str();
  auto* reference = sub->add_option("--reference", o->reference, "Reference poses (TUM); default: the log folder's groundtruth.tum");
  sub->add_flag("--reference-from-log", o->reference_from_log,
                "The log's own poses are the reference (corrected logs such as CARMEN's; with --odom-noise)")
      ->excludes(reference);
  sub->add_option("--map", o->map,
                  "Floor map folder: without reference poses, learn by EM (localize, fit to the localized path, repeat)")
      ->excludes(reference);
  sub->add_option("--odom-noise", o->odom_noise, "none | default | T,R,D: degrade the odometry first, as localize does")
      ->capture_default_str();
  sub->add_option("--seed", o->seed, "Seed of --odom-noise (localize's --seed gives the same odometry)")->capture_default_str();
  sub->add_option("--max-dt", o->max_dt, "A scan's reference pose is the nearest within this [s]")->capture_default_str();
  sub->add_option("--update-min-d", o->filter.update_min_translation, "Increments end after this travel [m] (as localize)")
      ->capture_default_str();
  sub->add_option("--update-min-a", o->filter.update_min_rotation, "... or this turn [rad]")->capture_default_str();
  sub->add_flag("--fit-bias", o->fit_bias, "Eliazar-Parr: fit the means mu_* too (default: only the spreads)");
  sub->add_option("--plot", o->plot, "PNG of the residuals against the fitted distributions");
  sub->add_flag("--json", o->json, "Print the fit as one JSON object on stdout");
  return {sub, [o, &global] { return run_calibrate(*o, global); }};
}

}  // namespace texgrid::cli
