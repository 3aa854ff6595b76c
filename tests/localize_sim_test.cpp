// Issue 7's targets on simulated robot runs (sim/robot_sim on the sample worlds, laser only):
// tracking with 100 and with 12 particles on the lab and the hallway, global localization (the
// kidnapped robot) on the hallway. The floor map is the world's obstacle band (localize_sim_fixtures.hpp).
// Full-size runs over many seeds: experiments/localization_targets_bench.cpp.
#include <gtest/gtest.h>

#include <iostream>

#include "localize/core/localization_run.hpp"
#include "localize/eval/eval.hpp"
#include "localize/laser/laser_models.hpp"
#include "testing/localize_sim_fixtures.hpp"

namespace texgrid::localize {
namespace {

using sim_fixtures::SimRun;

// The whole waypoint loops: 90 scans in the lab, 133 in the hallway (about a second to simulate).
const SimRun& lab() {
  static const SimRun run = sim_fixtures::simulate_run("lab", 0, 11);
  return run;
}
const SimRun& hallway() {
  static const SimRun run = sim_fixtures::simulate_run("hallway", 0, 12);
  return run;
}

TrajectoryErrors errors(const formats::Trajectory& estimate, const SimRun& run) {
  auto e = compare_trajectories(estimate, run.log.groundtruth);
  EXPECT_TRUE(e.ok()) << e.error().message;
  return e.ok() ? *e : TrajectoryErrors{};
}

LocalizationResult track(const SimRun& run, std::size_t particles, std::uint64_t seed) {
  const LikelihoodFieldModel model(run.map);
  LocalizerConfig config;
  config.filter.particles = {.initial = particles, .min = particles, .max = particles};
  return run_localization(run.log, run.map, EliazarParrMotionModel(sim_fixtures::robot_motion()), model, config,
                          run.start(), seed);
}

void expect_tracking(const SimRun& run, std::size_t particles, double mean_m, double max_m) {
  const auto result = track(run, particles, 3);
  const auto mean = errors(result.mean, run), best = errors(result.best, run), odom = errors(result.dead_reckoning, run);
  std::cout << run.world.name << ", " << particles << " particles: mean trajectory " << mean.mean_xy << " / "
            << mean.max_xy << " m, best lineage " << best.mean_xy << " / " << best.max_xy << " m, dead reckoning "
            << odom.mean_xy << " / " << odom.max_xy << " m (mean / max), " << result.scans_used << " updates\n";
  EXPECT_GE(result.scans_used, 50u);
  EXPECT_GT(odom.max_xy, max_m) << "the odometry alone must miss the target";
  EXPECT_LE(mean.mean_xy, mean_m);
  EXPECT_LE(mean.max_xy, max_m);
  EXPECT_LE(best.mean_xy, mean_m);
  EXPECT_LE(best.max_xy, max_m);
  for (const auto& s : result.steps) EXPECT_LE(s.stats.particles_weighted, particles);
}

TEST(LocalizeSim, FloorMapsAreClosedAroundTheRun) {
  for (const SimRun* run : {&lab(), &hallway()}) {
    std::size_t free = 0, occupied = 0;
    for (const auto c : run->map.cells) free += c == formats::Cell::kFree, occupied += c == formats::Cell::kOccupied;
    EXPECT_GT(occupied, 1000u) << run->world.name;
    // Free is what the start reaches: the building's inside, not the margin around it.
    const double free_m2 = double(free) * run->map.resolution * run->map.resolution;
    const Eigen::Vector4d b = sim::floor_bounds(run->world);
    EXPECT_LT(free_m2, (b[2] - b[0]) * (b[3] - b[1])) << run->world.name;
    for (const auto& p : run->log.groundtruth) {
      const Eigen::Vector2i c = run->map.world_to_cell(p.pose.translation().head<2>());
      EXPECT_EQ(run->map.at(c.x(), c.y()), formats::Cell::kFree) << run->world.name << " at t " << p.t;
    }
  }
}

// The targets: mean XY error <= 0.10 m, max <= 0.30 m.
TEST(LocalizeSim, TracksTheLabWith100Particles) { expect_tracking(lab(), 100, 0.10, 0.30); }
TEST(LocalizeSim, TracksTheHallwayWith100Particles) { expect_tracking(hallway(), 100, 0.10, 0.30); }

// 12 particles still track (the paper's small sets): never lost, a little less accurate.
TEST(LocalizeSim, TracksWithTwelveParticles) {
  expect_tracking(lab(), 12, 0.15, 0.40);
  expect_tracking(hallway(), 12, 0.15, 0.40);
}

TEST(LocalizeSim, GlobalLocalizationOnTheHallway) {
  const SimRun& run = hallway();
  const LikelihoodFieldModel model(run.map);
  LocalizerConfig config;
  config.global = true;
  config.filter.particles.initial = 5000;
  const auto result = run_localization(run.log, run.map, EliazarParrMotionModel(sim_fixtures::robot_motion()), model,
                                       config, {}, 1);
  ASSERT_TRUE(result.convergence_step.has_value());
  std::cout << "hallway global: converged at update " << *result.convergence_step << ", stays converged "
            << result.stays_converged << ", " << result.steps.back().stats.particles_after << " particles at the end\n";
  for (std::size_t k = *result.convergence_step; k < result.steps.size(); ++k) {
    const auto& s = result.steps[k];
    if (!s.converged) {
      std::cout << "  update " << k << " not converged: error " << s.truth_error.value_or(-1.0) << " m, spread "
                << s.spread.xy << " m, " << s.spread.yaw << " rad\n";
    }
  }
  // Converged: 95% of the weight within 0.5 m of the truth, within 15 updates and from then on.
  EXPECT_LE(*result.convergence_step, 15u);
  EXPECT_TRUE(result.stays_converged);
  EXPECT_EQ(result.steps[1].stats.particles_weighted, 40u * 5000u) << "the first update weighs the candidates";
  EXPECT_LE(result.steps[2].stats.particles_weighted, 5000u);
  formats::Trajectory tail(result.mean.begin() + long(*result.convergence_step), result.mean.end());
  EXPECT_LE(errors(tail, run).max_xy, 0.30);
}

}  // namespace
}  // namespace texgrid::localize
