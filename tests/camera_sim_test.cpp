// Camera tracking on simulated runs the camera model was not tuned on: simulator seeds 11-13 (new
// scan noise, new robot noise; the model's constants were set on lab and hallway, simulator seeds
// 1-3) and the changed hallway driven in the old hallway's map. The paper's model (inpainting),
// best lineage (the paper's estimate), whole waypoint loop so that odometry drifts, and dead
// reckoning of the same run as the baseline to beat (docs/experiments.md: tuning and test sets).
// The motion model's spreads either the model's defaults or fitted to the robot's odometry on the
// tuning runs (as `texgrid calibrate-motion` does once per robot): the defaults are 3-6x wider
// than this robot's odometry errors, which is most of the best lineage's error (docs/experiments.md,
// "Where the camera's tracking error comes from"); with the fitted spreads the first image also
// weighs ten start draws per particle (docs/experiments.md, "The best lineage's start").
// The paper's table (12-100 particles x six seeds) and the kidnapped robot: experiments/camera_paper_bench.
#include <gtest/gtest.h>

#include <iostream>

#include "testing/camera_sim.hpp"

namespace texgrid::test {
namespace {

const std::string kWorlds = std::string(TEXGRID_SAMPLE_DATA) + "/worlds/";

/// One camera run against ground truth and against the same run's dead reckoning.
struct RunErrors {
  localize::TrajectoryErrors camera, dead_reckoning;
};

/// The Eliazar-Parr spreads fitted on the tuning runs: lab and hallway, simulator seeds 1-3.
const localize::EliazarParrConfig& calibrated_motion() {
  static const localize::EliazarParrConfig fitted = [] {
    auto f = fitted_motion({kWorlds + "lab.yaml", kWorlds + "hallway.yaml"}, {1, 2, 3});
    EXPECT_TRUE(f) << (f ? "" : f.error().message);
    return f ? *f : localize::EliazarParrConfig{};
  }();
  return fitted;
}

/// The camera model with the start weighing on (ten draws per particle at the first image,
/// CameraModelConfig::tracking_candidates): what the calibrated-motion runs use.
localize::CameraModelConfig weighed_start() {
  localize::CameraModelConfig config;
  config.tracking_candidates = 10;
  return config;
}

RunErrors track(const CameraSimWorld& w, std::size_t particles, localize::CameraModelConfig config = {},
                const localize::EliazarParrConfig& motion = {}) {
  const localize::CameraSensorModel camera(render::VoxelScene::build(localize::scene_input(w.grid)).value(),
                                           in_memory_images(w.run, config));
  const auto r = run_filter(w, camera, fixed_filter(particles), 1, motion);
  const auto e = errors(r.best, w.run.log.groundtruth), d = errors(r.dead_reckoning, w.run.log.groundtruth);
  EXPECT_TRUE(e && d);
  if (!e || !d) return {};
  EXPECT_GE(e->matched, 40u);  // the whole loop, not a short straight line
  return {*e, *d};
}

void print(const char* what, std::uint64_t seed, std::size_t particles, const RunErrors& r) {
  std::cout << what << ", simulator seed " << seed << ", " << particles << " particles: camera mean " << r.camera.mean_xy
            << " m, max " << r.camera.max_xy << " m; dead reckoning mean " << r.dead_reckoning.mean_xy << " m, max "
            << r.dead_reckoning.max_xy << " m (" << r.camera.matched << " poses)\n";
}

/// The lab's whole loop at the small simulation size (0.6 deg scanner step, every station).
Result<CameraSimWorld> lab(std::uint64_t seed) {
  return simulate_camera_world(kWorlds + "lab.yaml", {.angular_step_deg = 0.6, .seed = seed});
}

/// Also the same runs with the constant sigma^2 (Temperature::kConstant, set from the lab's
/// simulator seed 1): the temperature taken from the run's data (the default) does no worse.
TEST(CameraSim, BeatsDeadReckoningOnTheLabLoop) {
  double run_mean = 0.0, run_max = 0.0, constant_mean = 0.0, constant_max = 0.0;
  for (const std::uint64_t seed : {11, 12, 13}) {
    auto w = lab(seed);
    ASSERT_TRUE(w) << w.error().message;
    const RunErrors r = track(*w, 50);
    print("lab", seed, 50, r);
    EXPECT_LE(r.camera.mean_xy, 0.5 * r.dead_reckoning.mean_xy) << "seed " << seed;
    EXPECT_LE(r.camera.max_xy, r.dead_reckoning.max_xy) << "seed " << seed;
    localize::CameraModelConfig constant;
    constant.score.temperature = localize::Temperature::kConstant;
    const RunErrors c = track(*w, 50, constant);
    print("lab, constant sigma^2", seed, 50, c);
    run_mean += r.camera.mean_xy / 3.0, run_max = std::max(run_max, r.camera.max_xy);
    constant_mean += c.camera.mean_xy / 3.0, constant_max = std::max(constant_max, c.camera.max_xy);
  }
  // Measured: 0.160 / 0.456 m against the constant's 0.179 / 0.488 m (dead reckoning 0.43 / 1.62 m).
  std::cout << "lab, 3 seeds: camera mean " << run_mean << " m, max " << run_max << " m (sigma^2 from the run); "
            << constant_mean << " / " << constant_max << " m (constant)\n";
  EXPECT_LE(run_mean, constant_mean);
  EXPECT_LE(run_max, constant_max);
}

/// The camera tracking targets for 50 particles (best lineage, whole loop): mean <= 0.12 m, max <= 0.35 m.
constexpr double kTargetMean = 0.12, kTargetMax = 0.35;

/// The robot's motion spreads calibrated on the tuning runs (calibrated_motion), the camera model
/// as in the paper, the first image weighing ten start draws per particle (weighed_start): the
/// lab's test seeds, both targets in each seed and the mean target over the three.
TEST(CameraSim, MeetsTheTargetsOnTheLabLoopWithCalibratedMotion) {
  double mean = 0.0;
  for (const std::uint64_t seed : {11, 12, 13}) {
    auto w = lab(seed);
    ASSERT_TRUE(w) << w.error().message;
    const RunErrors r = track(*w, 50, weighed_start(), calibrated_motion());
    print("lab, calibrated motion", seed, 50, r);
    EXPECT_LE(r.camera.mean_xy, 0.5 * r.dead_reckoning.mean_xy) << "seed " << seed;
    EXPECT_LE(r.camera.mean_xy, kTargetMean) << "seed " << seed;
    EXPECT_LE(r.camera.max_xy, kTargetMax) << "seed " << seed;
    mean += r.camera.mean_xy / 3.0;
    if (seed != 11) continue;
    // Without the start weighing (the start set an unweighted draw) this run's best lineage
    // begins 0.54 m from the start: the weighing is what brings its max under the target.
    const RunErrors u = track(*w, 50, {}, calibrated_motion());
    print("lab, calibrated motion, unweighted start", seed, 50, u);
    EXPECT_GT(u.camera.max_xy, kTargetMax);
    EXPECT_LT(r.camera.mean_xy, u.camera.mean_xy);
  }
  // Measured: 0.063 / 0.230, 0.060 / 0.200, 0.099 / 0.287 m; seed 11 unweighted 0.120 / 0.544 m.
  std::cout << "lab, 3 seeds, calibrated motion: camera mean " << mean << " m\n";
  EXPECT_LE(mean, kTargetMean);
}

/// The same on the hallway's whole loop (~65 m): the mean target over the three test seeds, the
/// max target in each (measured: 0.109 / 0.259, 0.085 / 0.176, 0.077 / 0.204 m; without the start
/// weighing 0.092 / 0.211, 0.083 / 0.154, 0.119 / 0.280; the default spreads on seed 12: 0.223 / 0.614 m).
TEST(CameraSim, MeetsTheTargetsOnTheHallwayLoopWithCalibratedMotion) {
  double mean = 0.0;
  for (const std::uint64_t seed : {11, 12, 13}) {
    auto w = simulate_camera_world(kWorlds + "hallway.yaml", {.angular_step_deg = 0.6, .seed = seed});
    ASSERT_TRUE(w) << w.error().message;
    const RunErrors r = track(*w, 50, weighed_start(), calibrated_motion());
    print("hallway, calibrated motion", seed, 50, r);
    EXPECT_LE(r.camera.mean_xy, 0.5 * r.dead_reckoning.mean_xy) << "seed " << seed;
    EXPECT_LE(r.camera.max_xy, kTargetMax) << "seed " << seed;
    mean += r.camera.mean_xy / 3.0;
  }
  std::cout << "hallway, 3 seeds, calibrated motion: camera mean " << mean << " m\n";
  EXPECT_LE(mean, kTargetMean);
}

/// The hallway's whole loop (~65 m), a simulator seed of the test set.
TEST(CameraSim, BeatsDeadReckoningOnTheHallwayLoop) {
  auto w = simulate_camera_world(kWorlds + "hallway.yaml", {.angular_step_deg = 0.6, .seed = 12});
  ASSERT_TRUE(w) << w.error().message;
  const RunErrors r = track(*w, 50);
  print("hallway", 12, 50, r);
  EXPECT_LE(r.camera.mean_xy, 0.5 * r.dead_reckoning.mean_xy);
  EXPECT_LE(r.camera.max_xy, r.dead_reckoning.max_xy);
}

/// The paper's "new hallway" (Fig. 5): the map of the hallway, the robot driving the changed one.
TEST(CameraSim, TracksTheChangedHallway) {
  auto w = simulate_camera_world(kWorlds + "hallway.yaml", {.angular_step_deg = 0.6, .seed = 11},
                                 kWorlds + "hallway_changed.yaml");
  ASSERT_TRUE(w) << w.error().message;
  const RunErrors r = track(*w, 50);
  print("changed hallway", 11, 50, r);
  EXPECT_LE(r.camera.mean_xy, 0.5 * r.dead_reckoning.mean_xy);
  EXPECT_LE(r.camera.max_xy, 0.8);
  const RunErrors c = track(*w, 50, weighed_start(), calibrated_motion());
  print("changed hallway, calibrated motion", 11, 50, c);
  EXPECT_LE(c.camera.mean_xy, 0.5 * c.dead_reckoning.mean_xy);
  EXPECT_LE(c.camera.max_xy, 0.8);
}

}  // namespace
}  // namespace texgrid::test
