// Camera tracking in the simulated lab at the small simulation size (tests/camera_sim.hpp), 50
// particles: the floor near the robot renders textured, so resampling is rarely delayed (it was
// delayed at nearly every step), and the best lineage stays within issue 8's 0.40 m maximum. The
// issue's 0.15 m mean is not reached yet (0.25 m here): the bound below guards what is achieved.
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
  const auto r = run_filter(*w, camera, fixed_filter(50), 3);
  const auto e = errors(r.best, w->run.log.groundtruth);
  const auto dead = errors(r.dead_reckoning, w->run.log.groundtruth);
  ASSERT_TRUE(e && dead);
  std::cout << "camera, 50 particles: mean " << e->mean_xy << " m, max " << e->max_xy << " m, " << r.steps.size() - 1
            << " updates, " << delayed(r) << " delayed; dead reckoning mean " << dead->mean_xy << " m\n";
  EXPECT_GE(r.steps.size() - 1, 10u);
  EXPECT_LE(e->mean_xy, 0.30);  // issue 8's target is 0.15 m: not met yet
  EXPECT_LE(e->max_xy, 0.40);
  EXPECT_LE(delayed(r), (r.steps.size() - 1) / 4);  // the floor near the robot is textured
}

}  // namespace
}  // namespace texgrid::test
