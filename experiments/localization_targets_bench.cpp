// Issue 7's accuracy targets at full size: the whole waypoint loop of the simulated lab and
// hallway, several simulator seeds, tracking with 100 and 12 particles (likelihood field), and
// global localization on the hallway. Printed side by side with the targets and with the seed
// paper's camera-laser disagreement (0.17-0.25 m mean, 0.41-0.74 m max), ratio = ours / paper's best.
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "localize/core/localization_run.hpp"
#include "localize/eval/eval.hpp"
#include "localize/laser/laser_models.hpp"
#include "testing/localize_sim_fixtures.hpp"

namespace texgrid::localize {
namespace {

using sim_fixtures::SimRun;
constexpr double kPaperMean = 0.17, kPaperMax = 0.41;

TrajectoryErrors errors(const formats::Trajectory& estimate, const SimRun& run) {
  auto e = compare_trajectories(estimate, run.log.groundtruth);
  return e.ok() ? *e : TrajectoryErrors{};
}

/// One tracking run; returns whether both trajectories met (mean_m, max_m).
bool track(const SimRun& run, std::uint64_t sim_seed, std::size_t particles, double mean_m, double max_m) {
  const LikelihoodFieldModel model(run.map);
  LocalizerConfig config;
  config.filter.particles = {.initial = particles, .min = particles, .max = particles};
  const auto start = std::chrono::steady_clock::now();
  const auto r = run_localization(run.log, run.map, EliazarParrMotionModel(sim_fixtures::robot_motion()), model,
                                  config, run.start(), 3);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto m = errors(r.mean, run), b = errors(r.best, run), d = errors(r.dead_reckoning, run);
  const bool ok = m.mean_xy <= mean_m && m.max_xy <= max_m && b.mean_xy <= mean_m && b.max_xy <= max_m;
  std::printf("%-8s %4llu %4zu %4zu | %6.3f %6.3f | %6.3f %6.3f | %6.3f %6.3f | %5.2f %5.2f | %6.2f | %s\n",
              run.world.name.c_str(), (unsigned long long)sim_seed, particles, r.scans_used, m.mean_xy, m.max_xy,
              b.mean_xy, b.max_xy, d.mean_xy, d.max_xy, m.mean_xy / kPaperMean, m.max_xy / kPaperMax, s,
              ok ? "ok" : "MISSED");
  return ok;
}

/// Per-update trace of a missed global run (first 30 updates), to tell a late convergence, a dip
/// and a wrong convergence apart: weight near the truth, near the filter's own mean, particles, injected.
void print_trace(const LocalizationResult& r, const SimRun& run) {
  const std::size_t n = std::min<std::size_t>(r.steps.size(), 30);
  const auto row = [&](const char* name, auto value) {
    std::printf("  %-22s", name);
    for (std::size_t k = 0; k < n; ++k) value(r.steps[k]);
    std::printf("\n");
  };
  row("weight near truth", [](const StepRecord& s) { std::printf(" %.2f", s.weight_near_truth.value_or(0.0)); });
  row("weight near own mean", [](const StepRecord& s) { std::printf(" %.2f", s.weight_near_mean); });
  row("particles", [](const StepRecord& s) { std::printf(" %zu", s.stats.particles_after); });
  row("injected", [](const StepRecord& s) { std::printf(" %zu", s.stats.injected); });
  const auto e = errors(r.mean, run);
  std::printf("  mean trajectory over the whole run: mean %.2f m, final %.2f m\n", e.mean_xy, e.final_xy);
}

bool global(const SimRun& run, std::uint64_t sim_seed, std::uint64_t seed) {
  const LikelihoodFieldModel model(run.map);
  LocalizerConfig config;
  config.global = true;
  config.filter.particles.initial = 5000;
  const auto start = std::chrono::steady_clock::now();
  const auto r = run_localization(run.log, run.map, EliazarParrMotionModel(sim_fixtures::robot_motion()), model,
                                  config, {}, seed);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  double min_after = 1.0;
  for (std::size_t k = r.convergence_step.value_or(r.steps.size()); k < r.steps.size(); ++k)
    min_after = std::min(min_after, r.steps[k].weight_near_truth.value_or(0.0));
  const bool ok = r.convergence_step && *r.convergence_step <= 15 && r.stays_converged;
  const std::string min_w = r.convergence_step ? std::to_string(min_after).substr(0, 5) : "-";
  std::printf("%-8s %4llu %4llu | %4s | %-5s | %5s | %4zu | %6.2f | %s\n", run.world.name.c_str(),
              (unsigned long long)sim_seed, (unsigned long long)seed,
              r.convergence_step ? std::to_string(*r.convergence_step).c_str() : "-", r.stays_converged ? "yes" : "no",
              min_w.c_str(),
              r.steps.back().stats.particles_after, s, ok ? "ok" : "MISSED");
  if (!ok) print_trace(r, run);
  return ok;
}

}  // namespace
}  // namespace texgrid::localize

int main() {
  using namespace texgrid::localize;
  const std::vector<std::uint64_t> sim_seeds = {11, 12, 13, 14, 15};
  std::vector<std::pair<std::string, std::vector<sim_fixtures::SimRun>>> worlds;
  for (const char* name : {"lab", "hallway"}) {
    std::vector<sim_fixtures::SimRun> runs;
    for (const auto seed : sim_seeds) runs.push_back(sim_fixtures::simulate_run(name, 0, seed));
    worlds.emplace_back(name, std::move(runs));
  }
  std::printf("Tracking, whole loop, likelihood field, 60 beams. Targets: 100 particles mean <= 0.10, max <= 0.30 m;\n"
              "12 particles mean <= 0.15, max <= 0.40 m (both the weighted mean and the best lineage).\n"
              "x paper = ours / the paper's best camera-laser disagreement (0.17 mean, 0.41 max).\n");
  std::printf("%-8s %4s %4s %4s | %13s | %13s | %13s | %11s | %6s |\n", "world", "sim", "N", "upd", "mean traj m/M",
              "best lin. m/M", "dead reck m/M", "x paper m/M", "time s");
  int ok = 0, total = 0;
  for (const auto& [name, runs] : worlds) {
    for (std::size_t i = 0; i < runs.size(); ++i) {
      ok += track(runs[i], sim_seeds[i], 100, 0.10, 0.30), ++total;
      ok += track(runs[i], sim_seeds[i], 12, 0.15, 0.40), ++total;
    }
  }
  std::printf("tracking: %d / %d runs met the targets\n\n", ok, total);
  std::printf("Global localization, hallway, 5000 particles (x40 candidates at the first update). Target: 95%% of the\n"
              "weight within 0.5 m of the truth within 15 updates, and at every update after.\n");
  std::printf("%-8s %4s %4s | %4s | %-5s | %5s | %4s | %6s |\n", "world", "sim", "seed", "conv", "stays", "min w",
              "N end", "time s");
  ok = 0, total = 0;
  const auto& hallway = worlds[1].second;
  for (std::size_t i = 0; i < hallway.size(); ++i) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) ok += global(hallway[i], sim_seeds[i], seed), ++total;
  }
  std::printf("global: %d / %d runs met the target\n", ok, total);
  return 0;
}
