// Camera tracking in the simulated lab at the small simulation size (tests/camera_sim.hpp), 50
// particles: the floor near the robot renders textured, so resampling is rarely delayed (it was
// delayed at nearly every step), and the best lineage stays within issue 8's 0.40 m maximum. The
// issue's 0.15 m mean is not reached yet: the bound below guards what is achieved.
// Global localization (1,000 particles, hallway) takes minutes on 2 cores: bench/camera_paper_bench.
#include <gtest/gtest.h>

#include <iostream>

#include "tests/camera_sim.hpp"

namespace texgrid::test {
namespace {

const std::string kWorlds = std::string(TEXGRID_SAMPLE_DATA) + "/worlds/";

std::size_t delayed(const localize::LocalizationResult& r) {
  std::size_t n = 0;
  for (std::size_t i = 1; i < r.steps.size(); ++i) n += r.steps[i].stats.resampling_delayed ? 1 : 0;
  return n;
}

TEST(CameraSim, TracksTheLabWith50Particles) {
  auto w = simulate_camera_world(kWorlds + "lab.yaml", {.angular_step_deg = 0.6, .max_stations = 4, .max_frames = 16});
  ASSERT_TRUE(w) << w.error().message;
  const localize::CameraSensorModel camera(render::VoxelScene::build(localize::scene_input(w->grid)).value(),
                                           in_memory_images(w->run));
  // Three filter seeds: one seed's mean ranges over 0.1-0.27 m on this short run.
  double mean = 0.0, max = 0.0;
  std::size_t updates = 0, delayed_updates = 0;
  for (const std::uint64_t seed : {1, 2, 3}) {
    const auto r = run_filter(*w, camera, fixed_filter(50), seed);
    const auto e = errors(r.best, w->run.log.groundtruth);
    ASSERT_TRUE(e);
    std::cout << "camera, 50 particles, seed " << seed << ": mean " << e->mean_xy << " m, max " << e->max_xy << " m\n";
    mean += e->mean_xy / 3.0, max = std::max(max, e->max_xy);
    updates += r.steps.size() - 1, delayed_updates += delayed(r);
  }
  const auto dead = errors(run_filter(*w, camera, fixed_filter(1), 1).dead_reckoning, w->run.log.groundtruth);
  ASSERT_TRUE(dead);
  std::cout << "camera, 50 particles, 3 seeds: mean " << mean << " m, max " << max << " m, " << updates << " updates, "
            << delayed_updates << " delayed; dead reckoning mean " << dead->mean_xy << " m\n";
  EXPECT_GE(updates, 30u);
  // Issue 8's target is 0.15 m mean: not met yet. Measured on this 4-station map: 0.23 m (max
  // 0.39 m); 0.17 m (0.37 m) with the voxels' own faces drawn two-sided. Over 8 seeds the two are
  // 0.22 / 0.20 m here and 0.17 / 0.17 m on the whole loop of the 9-station map, whose max falls
  // from 0.74 to 0.53 m and delayed updates from 14 to 10 of 95 (bench/camera_landscape_bench):
  // the guard is not tightened.
  EXPECT_LE(mean, 0.30);
  EXPECT_LE(max, 0.40);
  EXPECT_LE(delayed_updates, updates / 4);  // the floor near the robot is textured
}

}  // namespace
}  // namespace texgrid::test
