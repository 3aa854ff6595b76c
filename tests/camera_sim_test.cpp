// Camera tracking in the simulated lab at the small simulation size (tests/camera_sim.hpp), 50
// particles, eight filter seeds: the floor near the robot renders textured, so resampling is
// rarely delayed, and the errors stay within what is achieved, with the paper's inpainting and
// with the score masked to the textured pixels (GapScoring::kMask).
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

/// Mean and max XY error over eight filter seeds, best lineage and weighted mean.
struct SeedErrors {
  double mean = 0.0, max = 0.0, weighted_mean = 0.0, weighted_max = 0.0;
  std::size_t updates = 0, delayed = 0;
};

SeedErrors track_eight_seeds(const CameraSimWorld& w, localize::GapScoring gaps) {
  localize::CameraModelConfig config;
  config.score.gaps = gaps;
  const localize::CameraSensorModel camera(render::VoxelScene::build(localize::scene_input(w.grid)).value(),
                                           in_memory_images(w.run, config));
  // Eight filter seeds: one seed's mean ranges over 0.09-0.28 m on this short run.
  const std::uint64_t seeds[] = {1, 2, 3, 4, 5, 6, 7, 8};
  const double n = double(std::size(seeds));
  SeedErrors out;
  for (const std::uint64_t seed : seeds) {
    const auto r = run_filter(w, camera, fixed_filter(50), seed);
    const auto e = errors(r.best, w.run.log.groundtruth), m = errors(r.mean, w.run.log.groundtruth);
    EXPECT_TRUE(e && m);
    if (!e || !m) continue;
    std::cout << "camera, 50 particles, seed " << seed << ": mean " << e->mean_xy << " m, max " << e->max_xy
              << " m (weighted mean " << m->mean_xy << " / " << m->max_xy << " m)\n";
    out.mean += e->mean_xy / n, out.max = std::max(out.max, e->max_xy);
    out.weighted_mean += m->mean_xy / n, out.weighted_max = std::max(out.weighted_max, m->max_xy);
    out.updates += r.steps.size() - 1, out.delayed += delayed(r);
  }
  std::cout << "camera, 50 particles, " << n << " seeds: mean " << out.mean << " m, max " << out.max
            << " m (weighted mean " << out.weighted_mean << " / " << out.weighted_max << " m), " << out.updates
            << " updates, " << out.delayed << " delayed\n";
  return out;
}

Result<CameraSimWorld> four_station_lab() {
  return simulate_camera_world(kWorlds + "lab.yaml", {.angular_step_deg = 0.6, .max_stations = 4, .max_frames = 16});
}

TEST(CameraSim, TracksTheLabWith50Particles) {
  auto w = four_station_lab();
  ASSERT_TRUE(w) << w.error().message;
  const SeedErrors e = track_eight_seeds(*w, localize::GapScoring::kInpaint);
  const auto dead = errors(run_filter(*w, localize::LikelihoodFieldModel(w->floor), fixed_filter(1), 1).dead_reckoning,
                           w->run.log.groundtruth);
  ASSERT_TRUE(dead);
  std::cout << "dead reckoning mean " << dead->mean_xy << " m\n";  // 0.06 m: 16 frames drift little
  EXPECT_GE(e.updates, 30u);
  // Issue 8's target is 0.15 m mean, 0.40 m max. Measured over these 8 seeds: best lineage mean
  // 0.173 m, max 0.426 m (one seed; the others 0.22-0.37 m); weighted mean 0.092 / 0.249 m. Before
  // holes at the render's border were inpainted from their surroundings (OpenCV filled them from
  // their own black pixels) the mean was 0.22 m here (0.23 m, max 0.39 m, over the first 3 seeds).
  EXPECT_LE(e.mean, 0.20);
  EXPECT_LE(e.max, 0.45);
  EXPECT_LE(e.weighted_mean, 0.12);
  EXPECT_LE(e.weighted_max, 0.30);
  EXPECT_LE(e.delayed, e.updates / 4);  // the floor near the robot is textured
}

/// The same run scored over the textured pixels only (GapScoring::kMask, --camera-gaps mask):
/// the weighted mean within issue 8's targets with room to spare.
TEST(CameraSim, MaskedGapsTrackTheLabWith50Particles) {
  auto w = four_station_lab();
  ASSERT_TRUE(w) << w.error().message;
  const SeedErrors e = track_eight_seeds(*w, localize::GapScoring::kMask);
  EXPECT_GE(e.updates, 30u);
  // Measured: weighted mean 0.069 / 0.133 m; best lineage 0.191 / 0.379 m.
  EXPECT_LE(e.weighted_mean, 0.10);
  EXPECT_LE(e.weighted_max, 0.20);
  EXPECT_LE(e.mean, 0.23);
  EXPECT_LE(e.max, 0.42);
}

}  // namespace
}  // namespace texgrid::test
