// The five corrected CARMEN buildings with an independent map (every other scan) and the other
// scans' odometry degraded at three levels (odometry_degradation.hpp: per-step heading bias and
// noise, wheel-slip bursts). Per building and level: texgrid with default settings, texgrid with
// the motion model calibrated (motion_fit, against the corrected poses) on another seed's
// degradation, and dead reckoning; errors of the weighted-mean trajectory against the corrected
// poses. Usage: carmen_degradation_bench [SCANS per building after thinning, default
// 0: all] [THREADS, default 0: all] [SEED of the measured degradation, default 2; calibration: seed 1]
// [WIDENING max_scale; default 1: off, as LocalizerConfig's default] [ESTIMATE cluster (default) | mean]
// [BUILDING, e.g. aces; default all] [LEVEL, e.g. realistic; default all] [SLOW running: widening
// against the running-mean fit (MotionWideningConfig::running_mean)] [SPREADS odometry: calibrate with
// the spreads a function of the odometry increment (MotionFitConfig)]. The last column is the
// default run's worst update: its error, the clusters of the set, the heaviest one's weight and the
// weight within 0.5 m of the corrected pose.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "localize/core/localization_run.hpp"
#include "localize/core/motion_fit.hpp"
#include "localize/eval/eval.hpp"
#include "localize/laser/laser_models.hpp"
#include "testing/carmen_fixtures.hpp"

namespace texgrid::localize {
namespace {

namespace cf = carmen_fixtures;
constexpr std::uint64_t kCalibrationSeed = 1;

struct Row {
  TrajectoryErrors errors;
  double seconds = 0.0;
  std::size_t widened = 0;  ///< updates with the motion noise widened by over 5%
  double max_scale = 1.0;
  std::size_t worst_step = 0;
  double worst_error = 0.0;
  StepRecord worst;
};

Row track(const cf::CarmenCase& c, const LocalizerConfig& config, const char* motion_name) {
  LaserModelConfig laser;
  laser.max_range = cf::kMaxRange;
  const LikelihoodFieldModel model(c.map, laser);
  const auto motion = make_motion_model(motion_name, config.motion);
  const auto start = std::chrono::steady_clock::now();
  const auto r = run_localization(c.track, c.map, *motion, model, config, c.start(), 3);
  Row row;
  row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (auto e = compare_trajectories(r.mean, c.reference)) row.errors = *e;
  for (std::size_t k = 0; k < r.steps.size(); ++k) {
    const auto& step = r.steps[k];
    if (step.stats.motion_scale > 1.05) ++row.widened;
    row.max_scale = std::max(row.max_scale, step.stats.motion_scale);
    const auto truth = pose_at(c.reference, step.t, 0.05);
    if (!truth) continue;
    const double error = std::hypot(step.mean.x - truth->x, step.mean.y - truth->y);
    if (error > row.worst_error) row.worst_error = error, row.worst_step = k, row.worst = step;
  }
  return row;
}

/// calibrate-motion's fit (spreads only, its default) on the increments the filter applies.
MotionNoiseConfig calibrate(const cf::CarmenCase& c, const LocalizerConfig& config, const MotionFitConfig& fit_config) {
  std::vector<formats::Pose2> odometry, reference;
  for (std::size_t i = 0; i < c.track.scans.size(); ++i) {
    const auto& pose = c.track.scans[i].robot_pose;
    if (!odometry.empty()) {
      const auto d = formats::between(pose, odometry.back());
      if (std::hypot(d.x, d.y) < config.update_min_translation && std::abs(d.yaw) < config.update_min_rotation) continue;
    }
    odometry.push_back(pose);
    reference.push_back(c.corrected[i]);
  }
  const auto fit = fit_motion_model("eliazar-parr", motion_samples(odometry, reference), {}, fit_config);
  if (!fit) {
    std::fprintf(stderr, "calibration failed: %s\n", fit.error().message.c_str());
    return config.motion;
  }
  return fit->config;
}

}  // namespace
}  // namespace texgrid::localize

int main(int argc, char** argv) {
  using namespace texgrid::localize;
  namespace formats = texgrid::formats;
  const std::size_t scans = argc > 1 ? std::size_t(std::atol(argv[1])) : 0;
  const int threads = argc > 2 ? std::atoi(argv[2]) : 0;
  const std::uint64_t kMeasureSeed = argc > 3 ? std::uint64_t(std::atoll(argv[3])) : 2;
  const double widening = argc > 4 ? std::atof(argv[4]) : 1.0;
  const std::string estimate = argc > 5 ? argv[5] : "cluster";
  const std::string only_building = argc > 6 ? argv[6] : "";
  const std::string only_level = argc > 7 ? argv[7] : "";
  const bool running_mean = argc > 8 && std::string(argv[8]) == "running";
  MotionFitConfig fit_config;
  fit_config.spreads_from_reference = !(argc > 9 && std::string(argv[9]) == "odometry");
  std::printf("Independent maps (even scans), odd scans tracked; first %zu scans (0: all) after thinning to 0.3 m / 0.2 rad;\n"
              "default LocalizerConfig (eliazar-parr, likelihood field, %s threads); calibrated on degradation seed %llu,\n"
              "all runs on seed %llu; motion widening up to %.2f (slow average: %s). Errors of the estimate (%s) vs the corrected poses, mean / max [m].\n",
              scans, threads > 0 ? std::to_string(threads).c_str() : "all", (unsigned long long)kCalibrationSeed,
              (unsigned long long)kMeasureSeed, widening, running_mean ? "running mean" : "recovery's w_slow",
              estimate == "mean" ? "weighted mean of all particles" : "heaviest cluster's mean");
  std::printf("| building | level | scans tracked | default | calibrated | dead reckoning | default s | calibrated s | "
              "widened updates (max scale) | worst update: error, clusters, heaviest, near truth |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const char* file : carmen_fixtures::kBuildings) {
    if (!only_building.empty() && carmen_fixtures::building_name(file) != only_building) continue;
    for (const auto level : odometry_degradation_levels()) {
      if (!only_level.empty() && level != only_level) continue;
      const auto measure = carmen_fixtures::load_case(file, scans, std::string(level), kMeasureSeed);
      if (!measure) {
        std::printf("| %s | absent |\n", file);
        break;
      }
      const auto calibration = carmen_fixtures::load_case(file, scans, std::string(level), kCalibrationSeed);
      LocalizerConfig config;
      config.filter.threads = threads;
      config.filter.widening.enabled = widening > 1.0;
      config.filter.widening.max_scale = widening;
      config.filter.widening.running_mean = running_mean;
      if (estimate == "mean") config.estimate = PoseEstimate::weighted_mean;
      const auto base = track(*measure, config, "eliazar-parr");
      LocalizerConfig calibrated = config;
      calibrated.motion = calibrate(*calibration, config, fit_config);
      const auto fitted = track(*measure, calibrated, "eliazar-parr");
      // Dead reckoning: the odometry placed at the start pose.
      formats::Trajectory odom;
      const auto& first = measure->track.scans.front();
      const auto to_map = formats::compose(measure->start(), formats::between({}, first.robot_pose));
      for (const auto& s : measure->track.scans) odom.push_back({s.t, formats::to_pose3(formats::compose(to_map, s.robot_pose))});
      const auto dr = compare_trajectories(odom, measure->reference);
      const auto& w = base.worst;
      std::printf("| %s | %s | %zu | %.3f / %.2f | %.3f / %.2f | %.2f / %.2f | %.1f | %.1f | %zu (%.2f) | "
                  "#%zu: %.2f m, %zu, %.2f, %.2f |\n",
                  carmen_fixtures::building_name(file).c_str(), std::string(level).c_str(), measure->track.scans.size(),
                  base.errors.mean_xy, base.errors.max_xy, fitted.errors.mean_xy, fitted.errors.max_xy,
                  dr ? dr->mean_xy : 0.0, dr ? dr->max_xy : 0.0, base.seconds, fitted.seconds, base.widened,
                  base.max_scale, base.worst_step, base.worst_error, w.clusters, w.cluster_weight,
                  w.weight_near_truth.value_or(-1.0));
      std::fflush(stdout);
    }
  }
  return 0;
}
