#include "cli/localize_outputs.hpp"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "formats/atomic_file.hpp"
#include "localize/core/motion_noise.hpp"
#include "localize/eval/eval.hpp"
#include "localize/eval/plots.hpp"
#include "localize/eval/run_quality_plot.hpp"

namespace texgrid::cli {
namespace {

namespace fs = std::filesystem;

constexpr double kDeg = 180.0 / M_PI;

const std::string kWritten[] = {"trajectory_best.tum", "trajectory_mean.tum", "dead_reckoning.tum", "reference.tum",
                                "summary.json", "plots/trajectories.png", "plots/quality.png",
                                "plots/particles_step_*.png", "plots/compare_*.png"};

nlohmann::json optional_json(const std::optional<std::size_t>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

nlohmann::json errors_json(const formats::Trajectory& est, const formats::Trajectory& ref) {
  const auto e = localize::compare_trajectories(est, ref);
  if (!e) return nullptr;
  return {{"matched", e->matched}, {"mean_xy_m", e->mean_xy}, {"max_xy_m", e->max_xy}, {"ate_rmse_m", e->ate_rmse},
          {"final_xy_m", e->final_xy}, {"mean_heading_deg", e->mean_heading_deg}};
}

/// The reference-free measures: aggregates (one level, for the stage table) and per-update arrays.
nlohmann::json quality_json(const LocalizeRun& run, const localize::LocalizerConfig& config) {
  const auto& q = run.quality;
  nlohmann::json spread_xy = nlohmann::json::array(), spread_yaw = nlohmann::json::array();
  nlohmann::json near = nlohmann::json::array(), fit = nlohmann::json::array(), fit_d = nlohmann::json::array();
  nlohmann::json odo_xy = nlohmann::json::array(), odo_yaw = nlohmann::json::array();
  for (const auto& u : q.updates) {
    spread_xy.push_back(u.spread.xy);
    spread_yaw.push_back(u.spread.yaw * kDeg);
    near.push_back(u.spread.weight_near);
    fit.push_back(u.fit ? nlohmann::json(u.fit->fraction) : nlohmann::json(nullptr));
    fit_d.push_back(u.fit ? nlohmann::json(u.fit->mean_distance) : nlohmann::json(nullptr));
    odo_xy.push_back(u.odometry.translation);
    odo_yaw.push_back(u.odometry.rotation * kDeg);
  }
  nlohmann::json j = {{"converged_update", optional_json(q.converged_update)},
                      {"converged_radius_m", config.converged_radius},
                      {"converged_heading_deg", config.converged_heading * kDeg},
                      {"converged_weight", config.converged_weight},
                      {"scans_fitted", q.scans_fitted},
                      {"fit_distance_m", run.fit_distance},
                      {"odometry_jumps", q.jumps.size()},
                      {"jump_updates", q.jumps},
                      {"spread_xy_m", spread_xy}, {"spread_yaw_deg", spread_yaw}, {"weight_near_mean", near},
                      {"scan_fit", fit}, {"scan_fit_distance_m", fit_d},
                      {"odometry_disagreement_m", odo_xy}, {"odometry_disagreement_deg", odo_yaw}};
  if (q.scans_fitted > 0) j["mean_scan_fit"] = q.mean_fit, j["mean_scan_fit_distance_m"] = q.mean_fit_distance;
  if (q.mean_fit_converged) j["mean_scan_fit_converged"] = *q.mean_fit_converged;
  if (!q.updates.empty()) j["final_spread_m"] = q.updates.back().spread.xy;
  return j;
}

nlohmann::json summary_json(const LocalizeOptions& o, const LocalizeRun& run) {
  const auto& r = run.result;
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
  nlohmann::json j = {{"map", o.map_dir}, {"log", o.log}, {"sensor", localize::sensor_kind_name(o.sensor.kind)}, {"model", localize::laser_model_name(o.sensor.laser_model)},
                      {"motion", o.motion}, {"seed", o.seed}, {"global", o.config.global},
                      {"particles_requested", o.config.filter.particles.initial_count()},
                      {"steps", r.steps.size()}, {"updates", updates}, {"scans_used", r.scans_used},
                      {"scans_skipped", r.scans_skipped}, {"odometry_degraded", run.odometry_noise.has_value()},
                      {"particles", particles}, {"n_eff", n_eff}, {"update_ms", ms},
                      {"mean_update_ms", updates > 0 ? total_ms / double(updates) : 0.0},
                      {"converged_update", optional_json(run.quality.converged_update)},
                      {"resampling_delayed", delayed},
                      {"delayed_resamplings", delayed_count}, {"zero_weight_particles", zero_weight}};
  if (const auto& n = run.odometry_noise) {
    j["odometry_noise"] = {{"translation_sigma", n->translation_sigma}, {"rotation_sigma", n->rotation_sigma},
                           {"drift_sigma", n->drift_sigma}, {"translation_bias", n->translation_bias},
                           {"drift_bias", n->drift_bias}};
  }
  nlohmann::json motion = {{"files", nlohmann::json::array()}, {"command_line", o.motion_noise}};
  for (const auto& f : run.motion_files) motion["files"].push_back(f.string());
  for (const auto& name : localize::motion_parameter_names(o.motion))
    motion["parameters"][name] = localize::motion_parameter(o.config.motion, name);
  j["motion_noise"] = motion;
  j["quality"] = quality_json(run, o.config);
  if (o.sensor.kind == localize::SensorKind::camera) {  // the sensor model's parameters (section V-B)
    const auto& score = o.sensor.camera.score;
    const bool constant = score.temperature == localize::Temperature::kConstant;
    j["camera"] = {{"temperature", localize::temperature_name(score.temperature)},
                   {"sigma2", constant ? nlohmann::json(score.sigma2) : nlohmann::json(nullptr)},
                   {"target_ess_fraction", constant ? nlohmann::json(nullptr) : nlohmann::json(score.target_ess_fraction)},
                   {"t1", score.missing_texture_t1}, {"t2", score.delayed_t2},
                   {"max_missing_occupancy", score.max_missing_occupancy},
                   {"gaps", localize::gap_scoring_name(score.gaps)},
                   {"start_candidates", o.config.initial_candidates.value_or(o.sensor.camera.tracking_candidates)}};
  }
  j["reference"] = run.reference.present()
                       ? nlohmann::json{{"source", run.reference.kind}, {"file", run.reference.file.string()}}
                       : nlohmann::json(nullptr);
  if (!run.reference.present()) return j;  // nothing to measure errors against: no error block
  j["convergence_step"] = optional_json(r.convergence_step);
  j["stays_converged"] = r.stays_converged;
  const auto& ref = run.log.groundtruth;
  j["errors"] = {{"best", errors_json(r.best, ref)}, {"mean", errors_json(r.mean, ref)},
                 {"dead_reckoning", errors_json(r.dead_reckoning, ref)}};
  return j;
}

Status write_plots(const fs::path& dir, const LocalizeRun& run) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return BadInput(fmt::format("{}: cannot create: {}", dir.string(), ec.message()));
  const auto& r = run.result;
  std::vector<localize::PlotPath> paths;
  if (run.reference.present()) paths.push_back({"reference", &run.log.groundtruth, {0, 160, 0}});
  paths.push_back({"dead reckoning", &r.dead_reckoning, {0, 140, 255}});
  paths.push_back({"estimate (best lineage)", &r.best, {255, 60, 0}});
  if (auto st = localize::write_png(dir / "trajectories.png", localize::plot_trajectories(run.map, paths)); !st) return st;
  if (auto st = localize::write_png(dir / "quality.png", localize::plot_run_quality(run.quality, run.fit_distance)); !st)
    return st;
  for (const auto& s : r.snapshots) {
    const auto& step = r.steps[s.step];
    const auto truth = localize::pose_at(run.log.groundtruth, step.t, 0.05);
    const auto title = fmt::format("step {} ({} particles, spread {:.2f} m){}", s.step, s.poses.size(), step.spread.xy,
                                   truth ? "" : "; blue: estimate");
    const auto image = localize::plot_particles(run.map, s.poses, s.weights, truth ? &*truth : nullptr, title, &step.mean);
    if (auto st = localize::write_png(dir / fmt::format("particles_step_{:04d}.png", s.step), image); !st) return st;
  }
  return {};
}

}  // namespace

std::span<const std::string> localize_written() { return kWritten; }

Status write_localize_outputs(const LocalizeOptions& o, const LocalizeRun& run) {
  const fs::path out(o.out_dir);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) return BadInput(fmt::format("{}: cannot create the output folder: {}", out.string(), ec.message()));
  const auto& r = run.result;
  for (const auto& [name, trajectory] : {std::pair{"trajectory_best.tum", &r.best}, std::pair{"trajectory_mean.tum", &r.mean},
                                         std::pair{"dead_reckoning.tum", &r.dead_reckoning}}) {
    if (auto st = formats::write_tum(out / name, *trajectory); !st) return st;
  }
  if (run.reference.present()) {
    if (auto st = formats::write_tum(out / "reference.tum", run.log.groundtruth); !st) return st;
  } else {
    fs::remove(out / "reference.tum", ec);  // an earlier run's: this one has no reference
  }
  const auto summary = summary_json(o, run);
  if (auto st = formats::write_file_atomic(out / "summary.json", [&](std::ostream& s) {
        s << summary.dump(2) << "\n";
        return Status{};
      }); !st) {
    return st;
  }
  return o.no_plots ? Status{} : write_plots(out / "plots", run);
}

}  // namespace texgrid::cli
