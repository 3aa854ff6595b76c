// TexturedGrid: ray insertion, faces, clamping, colors, both backends.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "pipeline/grid/ray_traversal.hpp"
#include "pipeline/grid/scan_update.hpp"
#include "pipeline/grid/textured_grid.hpp"
#include "testing/grid_scenes.hpp"

namespace texgrid::pipeline {
namespace {

using testing::at;

const Backend kBackends[] = {Backend::kOpenVdb, Backend::kOctomap};

// Reference: every voxel the segment passes through with positive length (slab test per voxel).
std::set<VoxelKey> reference_crossed(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double res) {
  const VoxelKey ka = key_of(a, res), kb = key_of(b, res);
  std::set<VoxelKey> out;
  for (int x = std::min(ka.x, kb.x); x <= std::max(ka.x, kb.x); ++x) {
    for (int y = std::min(ka.y, kb.y); y <= std::max(ka.y, kb.y); ++y) {
      for (int z = std::min(ka.z, kb.z); z <= std::max(ka.z, kb.z); ++z) {
        double t0 = 0.0, t1 = 1.0;
        const int k[3] = {x, y, z};
        for (int i = 0; i < 3; ++i) {
          const double d = b[i] - a[i], lo = k[i] * res, hi = (k[i] + 1) * res;
          if (d == 0.0) {
            if (a[i] < lo || a[i] >= hi) t1 = -1.0;
            continue;
          }
          double e0 = (lo - a[i]) / d, e1 = (hi - a[i]) / d;
          if (e0 > e1) std::swap(e0, e1);
          t0 = std::max(t0, e0);
          t1 = std::min(t1, e1);
        }
        if (t1 - t0 > 1e-9) out.insert({x, y, z});
      }
    }
  }
  return out;
}

TEST(RayTraversal, MatchesReferenceOnRandomRays) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.3, 1.3);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    std::vector<VoxelKey> visited;
    traverse_ray(a, b, 0.05, [&](const VoxelKey& k) { visited.push_back(k); });
    std::set<VoxelKey> expected = reference_crossed(a, b, 0.05);
    expected.erase(key_of(b, 0.05));  // the end voxel is the hit, not a miss
    ASSERT_EQ(std::set<VoxelKey>(visited.begin(), visited.end()), expected) << "trial " << trial;
    ASSERT_EQ(visited.size(), expected.size()) << "a voxel visited twice, trial " << trial;
    for (std::size_t i = 1; i < visited.size(); ++i) {  // 6-connected walk
      const int steps = std::abs(visited[i].x - visited[i - 1].x) + std::abs(visited[i].y - visited[i - 1].y) +
                        std::abs(visited[i].z - visited[i - 1].z);
      ASSERT_EQ(steps, 1);
    }
  }
}

TEST(ScanUpdate, SingleRayMarksExactlyTheReferenceVoxels) {
  formats::ColorCloud cloud;
  cloud.points = {Eigen::Vector3f(2.31f, -1.17f, 0.73f)};
  const formats::Pose3 T = at({0.013, 0.021, 0.4});
  const GridConfig config;
  const ScanUpdate update = compute_scan_update(cloud, T, config);
  ASSERT_EQ(update.hits.size(), 1u);
  const Eigen::Vector3d end_world = T * cloud.points[0].cast<double>();
  const VoxelKey end = key_of(end_world, config.resolution);
  EXPECT_EQ(update.hits[0].key, end);
  // The ray goes to the end voxel's centre (one ray per end voxel).
  std::set<VoxelKey> expected = reference_crossed(T.translation(), center_of(end, config.resolution), config.resolution);
  expected.erase(end);
  const std::vector<VoxelKey> misses = update.miss_keys();
  EXPECT_EQ(std::set<VoxelKey>(misses.begin(), misses.end()), expected);
  EXPECT_EQ(misses.size(), expected.size());
  EXPECT_EQ(update.stats.rays, 1u);
}

// Progress comes per million rays and ends at 1; a scan with no rays still reports its end.
TEST(ScanUpdate, ProgressReportsTheFractionOfRaysCast) {
  formats::ColorCloud cloud;
  cloud.points = {Eigen::Vector3f(1.01f, 0.01f, 0.01f), Eigen::Vector3f(0.01f, 2.01f, 0.01f)};
  for (const bool empty : {false, true}) {
    std::vector<double> seen;
    const ScanUpdate update = compute_scan_update(empty ? formats::ColorCloud{} : cloud, at({0.01, 0.01, 0.01}),
                                                  GridConfig{}, [&](double f) { seen.push_back(f); });
    ASSERT_EQ(seen.size(), 1u) << "fewer than a million rays: one report";
    EXPECT_DOUBLE_EQ(seen.back(), 1.0);
    EXPECT_EQ(update.stats.rays, empty ? 0u : 2u);
  }
}

// The three ways of deduplicating crossed voxels give the same misses: per-thread bitmaps (small
// boxes), one shared atomic bitmap (this 800 x 800 x 150 voxel box), sorted lists (no bitmap).
TEST(ScanUpdate, EveryDeduplicationGivesTheSameMisses) {
  formats::ColorCloud cloud;
  for (const float sx : {-1.f, 1.f}) {
    for (const float sy : {-1.f, 1.f}) {
      for (int i = 0; i < 50; ++i) cloud.points.emplace_back(sx * (19.9f - 0.05f * i), sy * (19.9f - 0.07f * i), 0.6f * (i % 13) - 3.6f);
    }
  }
  const formats::Pose3 T = at({0.3, -0.2, 1.5});
  GridConfig sorted;
  sorted.dense_dedupe_max_voxels = 0;
  const ScanUpdate shared = compute_scan_update(cloud, T, GridConfig{});
  const ScanUpdate lists = compute_scan_update(cloud, T, sorted);
  ASSERT_GT(shared.stats.voxels_missed, 20000u);
  EXPECT_EQ(shared.miss_keys(), lists.miss_keys());
  cloud.points.resize(50);  // one quadrant: a box small enough for per-thread bitmaps
  EXPECT_EQ(compute_scan_update(cloud, T, GridConfig{}).miss_keys(), compute_scan_update(cloud, T, sorted).miss_keys());
}

TEST(ScanUpdate, HitsWinAndRepeatedEndVoxelsCastOneRay) {
  formats::ColorCloud cloud;
  // Two points in one voxel, one point whose ray crosses that voxel's neighbour... and a point
  // behind the first voxel whose ray passes through it: the voxel stays a hit.
  cloud.points = {Eigen::Vector3f(1.01f, 0.01f, 0.01f), Eigen::Vector3f(1.02f, 0.02f, 0.02f),
                  Eigen::Vector3f(2.01f, 0.01f, 0.01f)};
  const ScanUpdate update = compute_scan_update(cloud, at({0.01, 0.01, 0.01}), GridConfig{});
  EXPECT_EQ(update.stats.rays, 2u);
  ASSERT_EQ(update.hits.size(), 2u);
  for (const VoxelKey& m : update.miss_keys()) EXPECT_NE(m, update.hits[0].key);
}

TEST(TexturedGrid, NonFinitePointsAreIgnored) {
  const testing::AnalyticBoxRoom room;
  formats::ColorCloud clean = testing::scan_room(room, {0.3, 0.2, 1.2}, 4000, 0.006, 1);
  formats::ColorCloud dirty = clean;
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  for (const Eigen::Vector3f& p : {Eigen::Vector3f(nan, 0, 0), Eigen::Vector3f(0, inf, 1), Eigen::Vector3f(1, 1, -inf)}) {
    dirty.points.push_back(p);
    dirty.colors.push_back({255, 255, 255});
  }
  for (Backend backend : kBackends) {
    auto a = make_textured_grid(backend, GridConfig{});
    auto b = make_textured_grid(backend, GridConfig{});
    const InsertStats sa = a->insert_scan(clean, at({0.3, 0.2, 1.2}));
    const InsertStats sb = b->insert_scan(dirty, at({0.3, 0.2, 1.2}));
    EXPECT_EQ(sa.nonfinite_skipped, 0u);
    EXPECT_EQ(sb.nonfinite_skipped, 3u);
    EXPECT_EQ(sb.points, clean.size() + 3);
    EXPECT_TRUE(a->freeze() == b->freeze()) << to_string(backend);
  }
}

TEST(TexturedGrid, ClampingHolds) {
  formats::ColorCloud cloud;
  cloud.points = {Eigen::Vector3f(1.0f, 0.0f, 0.0f)};  // world (1.025, 0.025, 0.025): key (20, 0, 0)
  const GridConfig config;
  const OccupancyModel model(config);
  for (Backend backend : kBackends) {
    auto grid = make_textured_grid(backend, config);
    grid->insert_scan(cloud, at({0.025, 0.025, 0.025}));
    FrozenGrid once = grid->freeze();
    ASSERT_EQ(once.occupied().size(), 1u);
    EXPECT_EQ(once.occupied()[0].log_odds, model.hit);  // log_odds(0.7), rounded to a multiple of 2^-16
    EXPECT_EQ(*once.log_odds({5, 0, 0}), model.miss);
    EXPECT_NEAR(model.hit, log_odds(0.7), 1.0 / 131072.0);
    for (int i = 0; i < 30; ++i) grid->insert_scan(cloud, at({0.025, 0.025, 0.025}));
    const FrozenGrid many = grid->freeze();
    EXPECT_EQ(many.occupied()[0].log_odds, model.clamp_max) << to_string(backend);
    EXPECT_EQ(*many.log_odds({5, 0, 0}), model.clamp_min) << to_string(backend);
    EXPECT_EQ(many.free().size(), 20u);  // keys 0..19 along +x, the hit is key 20
    EXPECT_EQ(many.state({20, 0, 0}), VoxelState::kOccupied);
    EXPECT_EQ(many.state({3, 0, 0}), VoxelState::kFree);
    EXPECT_EQ(many.state({21, 0, 0}), VoxelState::kUnknown);
    EXPECT_EQ(many.state({3, 1, 0}), VoxelState::kUnknown);
  }
}

TEST(TexturedGrid, MaxRangeClearsButMarksNoHit) {
  formats::ColorCloud cloud;
  cloud.points = {Eigen::Vector3f(5.0f, 0.0f, 0.0f)};
  GridConfig config;
  config.max_range = 2.0;
  for (Backend backend : kBackends) {
    auto grid = make_textured_grid(backend, config);
    const InsertStats stats = grid->insert_scan(cloud, at({0.025, 0.025, 0.025}));
    EXPECT_EQ(stats.beyond_max_range, 1u);
    const FrozenGrid frozen = grid->freeze();
    EXPECT_TRUE(frozen.occupied().empty());
    EXPECT_EQ(frozen.state({30, 0, 0}), VoxelState::kFree);
    EXPECT_EQ(frozen.state({45, 0, 0}), VoxelState::kUnknown);  // beyond 2 m
    EXPECT_EQ(frozen.state({100, 0, 0}), VoxelState::kUnknown);
  }
}

TEST(TexturedGrid, ColorIsTheMeanOfThePoints) {
  formats::ColorCloud a, b;
  a.points = {Eigen::Vector3f(1.01f, 0.01f, 0.01f), Eigen::Vector3f(1.03f, 0.03f, 0.03f)};
  a.colors = {{10, 100, 200}, {20, 110, 201}};
  b.points = {Eigen::Vector3f(1.02f, 0.02f, 0.02f)};
  b.colors = {{60, 0, 0}};
  formats::ColorCloud uncolored;
  uncolored.points = {Eigen::Vector3f(0.01f, 1.01f, 0.01f)};
  for (Backend backend : kBackends) {
    auto grid = make_textured_grid(backend, GridConfig{});
    grid->insert_scan(a, at({0.01, 0.01, 0.01}));
    grid->insert_scan(b, at({0.01, 0.01, 0.01}));
    grid->insert_scan(uncolored, at({0.01, 0.01, 0.01}));
    const FrozenGrid frozen = grid->freeze();
    const auto i = frozen.find({20, 0, 0});
    ASSERT_TRUE(i.has_value());
    const OccupiedVoxel& v = frozen.occupied()[*i];
    EXPECT_EQ(v.texture.color_count, 3u);
    EXPECT_EQ(v.texture.color_sum, (std::array<std::uint32_t, 3>{90, 210, 401}));
    EXPECT_EQ(*v.mean_color(), (formats::Rgb{30, 70, 134}));  // 401 / 3 = 133.67 rounds up
    const auto j = frozen.find({0, 20, 0});
    ASSERT_TRUE(j.has_value());
    EXPECT_FALSE(frozen.occupied()[*j].mean_color().has_value()) << "no color yet is not a color";
  }
}

}  // namespace
}  // namespace texgrid::pipeline
