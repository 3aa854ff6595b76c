// Global localization (LocalizerConfig::global) in the five CARMEN buildings: independent map,
// realistic degradation. Per building and degradation seed: the update the run converged at, whether
// it stays converged, the final error; with TRACE set, the first updates of each run one by one
// (estimate error, clusters, weight near the truth, N_eff, set size, injected particles, the scan's
// log-likelihood at the corrected pose and at the estimate). Usage: carmen_global_bench [SEEDS,
// e.g. 2,3,4; default 17] [BUILDING; default all] [TRACE updates; default 0] [THREADS; default 0: all]
// [CANDIDATES per particle at the global start; default: the sensor's] [SIGMA_HIT of the laser
// model, m; default: LaserModelConfig's] [START updates of the coarse-to-fine start; default:
// GlobalStartConfig's; -1: off] [FIRST_EXPONENT of the start's likelihood; default: GlobalStartConfig's].
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "localize/core/localization_run.hpp"
#include "localize/eval/eval.hpp"
#include "localize/laser/laser_models.hpp"
#include "testing/carmen_fixtures.hpp"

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
      const auto r = run_localization(c->track, c->map, EliazarParrMotionModel(config.motion.eliazar_parr), model,
                                      config, {}, 3);
      const auto e = compare_trajectories(r.mean, c->reference);
      std::printf("| %s | %llu | %s | %s | %.3f | %.3f |\n", cf::building_name(file).c_str(), (unsigned long long)seed,
                  r.convergence_step ? std::to_string(*r.convergence_step).c_str() : "never",
                  r.stays_converged ? "yes" : "no", e ? e->mean_xy : -1.0, e ? e->final_xy : -1.0);
      for (std::size_t k = 1; k < r.steps.size() && k <= trace; ++k) {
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
      }
    }
  }
  return 0;
}
