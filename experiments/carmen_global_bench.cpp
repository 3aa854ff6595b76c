// Global localization (LocalizerConfig::global) in the five CARMEN buildings: independent map,
// realistic degradation. Per building and degradation seed: the update the run converged at, whether
// it stays converged, the final error; with TRACE set, the first updates of each run one by one
// (estimate error, clusters, weight near the truth, N_eff, set size, injected particles, the scan's
// log-likelihood at the corrected pose and at the estimate). Usage: carmen_global_bench [SEEDS,
// e.g. 2,3,4; default 17] [BUILDING; default all] [TRACE updates; default 0] [THREADS; default 0: all]
// [CANDIDATES per particle at the global start; default: the sensor's] [SIGMA_HIT of the laser
// model, m; default: LaserModelConfig's] [START updates of the coarse-to-fine start; default:
// GlobalStartConfig's; -1: off] [FIRST_EXPONENT of the start's likelihood; default: GlobalStartConfig's]
// [TRACE_FROM: the first traced update; default 1] [MIN_PARTICLES: KLD's floor; default ParticleCount's].
// The trace also gives the scan-to-map residual (mean distance of the scan's end points to the
// nearest occupied cell, each capped at 0.5 m) at the corrected pose and at the estimate, and where scan matching
// (refine_poses) from the corrected pose ends.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "localize/core/localization_run.hpp"
#include "localize/core/pose_refine.hpp"
#include "localize/eval/eval.hpp"
#include "localize/laser/laser_models.hpp"
#include "testing/carmen_fixtures.hpp"

namespace {

/// Mean distance [m] of the scan's end points (range < 20 m) at `robot` to the nearest occupied
/// cell, each capped at 0.5 m (a beam through a door the map closes counts 0.5, not metres).
double mean_residual(const texgrid::formats::Grid2D& map, const texgrid::formats::LaserScan& scan,
                       const texgrid::formats::Pose2& robot) {
  const auto mount = texgrid::formats::between(scan.laser_pose, scan.robot_pose);
  const auto laser = texgrid::formats::compose(robot, mount);
  const int reach = int(std::ceil(0.5 / map.resolution));
  std::vector<double> d;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    if (!(r > 0.0) || r >= 20.0 || (scan.max_range > 0.0 && r >= scan.max_range)) continue;
    const double a = laser.yaw + scan.bearing(i);
    const Eigen::Vector2d end(laser.x + r * std::cos(a), laser.y + r * std::sin(a));
    const Eigen::Vector2i c = map.world_to_cell(end);
    double best = 0.5;
    for (int dy = -reach; dy <= reach; ++dy)
      for (int dx = -reach; dx <= reach; ++dx) {
        const int x = c.x() + dx, y = c.y() + dy;
        if (!map.in_bounds(x, y) || map.at(x, y) != texgrid::formats::Cell::kOccupied) continue;
        best = std::min(best, map.resolution * std::hypot(double(dx), double(dy)));
      }
    d.push_back(best);
  }
  if (d.empty()) return -1.0;
  double sum = 0.0;
  for (double v : d) sum += v;
  return sum / double(d.size());
}

}  // namespace

int main(int argc, char** argv) {
  using namespace texgrid::localize;
  namespace cf = carmen_fixtures;
  std::vector<std::uint64_t> seeds;
  std::stringstream list(argc > 1 ? argv[1] : "17");
  for (std::string item; std::getline(list, item, ',');) seeds.push_back(std::stoull(item));
  const std::string only = argc > 2 ? argv[2] : "";
  const std::size_t trace = argc > 3 ? std::size_t(std::atol(argv[3])) : 0;
  const int threads = argc > 4 ? std::atoi(argv[4]) : 0;
  const long candidates = argc > 5 ? std::atol(argv[5]) : 0;
  const double sigma_hit = argc > 6 ? std::atof(argv[6]) : 0.0;
  const long start_updates = argc > 7 ? std::atol(argv[7]) : 0;
  const double first_exponent = argc > 8 ? std::atof(argv[8]) : 0.0;
  const std::size_t trace_from = argc > 9 ? std::size_t(std::max(1L, std::atol(argv[9]))) : 1;
  const long min_particles = argc > 10 ? std::atol(argv[10]) : 0;
  std::printf("| building | seed | converged at | stays | mean [m] | final [m] |\n|---|---|---|---|---|---|\n");
  for (const char* file : cf::kBuildings) {
    if (!only.empty() && cf::building_name(file) != only) continue;
    for (const auto seed : seeds) {
      const auto c = cf::load_case(file, 0, "realistic", seed);
      if (!c) {
        std::printf("| %s | absent |\n", file);
        break;
      }
      LaserModelConfig laser;
      laser.max_range = cf::kMaxRange;
      if (sigma_hit > 0.0) laser.sigma_hit = sigma_hit;
      const LikelihoodFieldModel model(c->map, laser);
      LocalizerConfig config;
      config.global = true;
      config.filter.threads = threads;
      if (candidates > 0) config.global_candidates = std::size_t(candidates);
      if (start_updates != 0) config.filter.global_start.updates = std::size_t(std::max(start_updates, 0L));
      if (first_exponent > 0.0) config.filter.global_start.first_exponent = first_exponent;
      if (min_particles > 0) config.filter.particles.min = std::size_t(min_particles);
      const auto r = run_localization(c->track, c->map, EliazarParrMotionModel(config.motion.eliazar_parr), model,
                                      config, {}, 3);
      const auto e = compare_trajectories(r.mean, c->reference);
      std::printf("| %s | %llu | %s | %s | %.3f | %.3f |\n", cf::building_name(file).c_str(), (unsigned long long)seed,
                  r.convergence_step ? std::to_string(*r.convergence_step).c_str() : "never",
                  r.stays_converged ? "yes" : "no", e ? e->mean_xy : -1.0, e ? e->final_xy : -1.0);
      for (std::size_t k = trace_from; k < r.steps.size() && k < trace_from + trace; ++k) {
        const auto& s = r.steps[k];
        const auto truth = pose_at(c->reference, s.t, 0.05);
        const auto& scan = c->track.scans[s.scan_index];
        const Observation z{scan.t, &scan, nullptr, &c->track};
        std::vector<texgrid::formats::Pose2> at = {truth.value_or(s.mean), s.mean};
        std::vector<double> ll(2);
        model.log_likelihood(z, at, ll);
        std::printf("    update %zu: error %.2f m, clusters %zu, heaviest %.2f, near truth %.2f, N_eff %.0f of %zu, "
                    "kept %zu, injected %zu (p %.2f), %.0f ms, exponent %.2f%s, scan ll truth %.1f estimate %.1f%s\n",
                    k, s.truth_error.value_or(-1.0), s.clusters, s.cluster_weight, s.weight_near_truth.value_or(-1.0),
                    s.stats.n_eff, s.stats.particles_weighted, s.stats.particles_after, s.stats.injected,
                    s.stats.inject_probability, s.update_ms, s.stats.likelihood_exponent,
                    s.stats.refined ? " refined" : "", ll[0], ll[1], s.converged ? ", converged" : "");
        std::vector<texgrid::formats::Pose2> matched = {at[0]};
        std::vector<double> matched_ll = {ll[0]};
        refine_poses(model, z, matched, matched_ll, {});
        const auto m = matched[0];
        std::printf("      residual mean truth %.3f m, estimate %.3f m; scan matched from the truth: %.2f m, %.1f deg "
                    "away, ll %.1f, residual %.3f m; estimate - truth (%.2f, %.2f) m\n",
                    mean_residual(c->map, scan, at[0]), mean_residual(c->map, scan, at[1]),
                    std::hypot(m.x - at[0].x, m.y - at[0].y),
                    texgrid::formats::wrap_angle(m.yaw - at[0].yaw) * 180.0 / M_PI, matched_ll[0],
                    mean_residual(c->map, scan, m), at[1].x - at[0].x, at[1].y - at[0].y);
      }
    }
  }
  return 0;
}
