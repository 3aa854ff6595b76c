// The textured grid of the simulated lab (small preset, ground-truth poses) against the world's
// true surfaces at 5 cm (precision and recall of occupied voxels >= 0.95):
//   precision: occupied voxels whose cube, grown by 3 sigma of the scanner's range noise (a point
//              lies within that of its surface along its beam, all but 0.3 % of them), meets a
//              world triangle that returns laser light;
//   recall:    true surface voxels (grid_lab_truth.hpp: those holding the noise-free returns of
//              the same beams) that the map has occupied.
// Every beam of the preset is used (3 stations x 600 x 134 directions at 0.6 deg), no subsampling.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <unordered_set>

#include "pipeline/grid/textured_grid.hpp"
#include "testing/grid_lab_truth.hpp"
#include "testing/register_lab.hpp"

namespace texgrid::pipeline {
namespace {

using KeySet = std::unordered_set<VoxelKey, VoxelKeyHash>;

struct Score {
  double precision = 0.0, recall = 0.0;
  std::size_t occupied = 0, on_surface = 0, truth = 0, found = 0;
  std::size_t missed_free = 0, missed_unknown = 0;  ///< true voxels the map calls free / never saw
  std::size_t missed_with_points = 0;               ///< ... of them holding scan points (a map fault)
};

FrozenGrid build_map(Backend backend, const test::Lab& lab, const Eigen::Vector3d& pose_offset_m) {
  auto grid = make_textured_grid(backend, GridConfig{});  // 5 cm, OctoMap's occupancy defaults
  for (std::size_t i = 0; i < lab.scans.size(); ++i) {
    formats::Pose3 T = lab.truth[i];
    T.translation() += pose_offset_m;
    grid->insert_scan(lab.scans[i].cloud, T);
  }
  return grid->freeze();
}

/// Voxels holding at least one point of the (noisy) scans at their true poses.
KeySet voxels_with_points(const test::Lab& lab, double resolution) {
  KeySet keys;
  for (std::size_t i = 0; i < lab.scans.size(); ++i) {
    for (const Eigen::Vector3f& p : lab.scans[i].cloud.points) keys.insert(key_of(lab.truth[i] * p.cast<double>(), resolution));
  }
  return keys;
}

Score score(const FrozenGrid& map, const test::SurfaceIndex& surfaces, const test::SurfaceVoxels& truth,
            const KeySet& with_points, double tolerance_m) {
  Score s;
  s.occupied = map.occupied().size();
  const double r = map.resolution();
  for (const OccupiedVoxel& v : map.occupied()) {
    const Eigen::Vector3d lo = map.center(v.key) - Eigen::Vector3d::Constant(0.5 * r + tolerance_m);
    s.on_surface += surfaces.touches(lo, lo + Eigen::Vector3d::Constant(r + 2.0 * tolerance_m)) ? 1 : 0;
  }
  s.truth = truth.size();
  for (const auto& [key, twins] : truth) {
    const auto occupied = [&](const VoxelKey& k) { return map.find(k).has_value(); };
    if (occupied(key) || std::any_of(twins.begin(), twins.end(), occupied)) {
      ++s.found;
      continue;
    }
    (map.state(key) == VoxelState::kFree ? s.missed_free : s.missed_unknown) += 1;
    const auto held = [&](const VoxelKey& k) { return with_points.count(k) > 0; };
    s.missed_with_points += held(key) || std::any_of(twins.begin(), twins.end(), held);
  }
  s.precision = s.occupied ? double(s.on_surface) / s.occupied : 0.0;
  s.recall = s.truth ? double(s.found) / s.truth : 0.0;
  return s;
}

void print(const std::string& name, const Score& s, double tolerance_m) {
  std::cout << name << ": " << s.occupied << " occupied, " << s.on_surface << " within " << tolerance_m * 100
            << " cm of a surface: precision " << s.precision << "; " << s.truth << " true surface voxels, " << s.found
            << " occupied: recall " << s.recall << " (missed " << s.missed_free << " free, " << s.missed_unknown
            << " unknown; " << s.missed_with_points << " of them holding scan points)\n";
}

TEST(GridLab, PrecisionAndRecallAgainstTheWorldsTrueSurfaces) {
  const auto start = std::chrono::steady_clock::now();
  const test::Lab lab = test::simulated_lab("small", {}, 1);  // the scans of `simulate --preset small --seed 1`
  const auto world = sim::load_world(std::string(TEXGRID_SAMPLE_DATA) + "/worlds/lab.yaml");
  ASSERT_TRUE(world) << world.error().message;
  const auto small = sim::preset_config("small");
  ASSERT_TRUE(small) << small.error().message;
  auto scene = render::TriangleScene::build(sim::build_world_mesh(*world), world->materials);
  ASSERT_TRUE(scene) << scene.error().message;
  const double resolution = GridConfig{}.resolution;
  ASSERT_DOUBLE_EQ(resolution, 0.05);
  const double tolerance_m = 3.0 * small->scanner.range_sigma_m;
  const test::SurfaceIndex surfaces(scene->mesh(), scene->materials(), 0.25);
  const test::SurfaceVoxels truth = test::true_surface_voxels(*scene, lab.truth, small->scanner, resolution);
  const KeySet with_points = voxels_with_points(lab, resolution);
  ASSERT_GT(truth.size(), 50000u);

  FrozenGrid maps[2];
  const Backend backends[] = {Backend::kOpenVdb, Backend::kOctomap};
  for (int b = 0; b < 2; ++b) {
    maps[b] = build_map(backends[b], lab, Eigen::Vector3d::Zero());
    const Score s = score(maps[b], surfaces, truth, with_points, tolerance_m);
    print(to_string(backends[b]), s, tolerance_m);
    EXPECT_GE(s.precision, 0.95) << to_string(backends[b]);  // the figure; measured 1.0
    EXPECT_GE(s.recall, 0.95) << to_string(backends[b]);     // measured 0.964 (seeds 1-3: 0.963-0.964)
    // Every miss is a voxel the noise moved its beams' points out of, none the map dropped: with
    // three scans, one hit (+0.85) outweighs the other two scans' misses (-0.41 each).
    EXPECT_EQ(s.missed_with_points, 0u) << to_string(backends[b]);
  }
  EXPECT_TRUE(maps[0] == maps[1]) << "the backends apply identical updates";

  // The scoring tells a wrong map: all scans 10 cm off along x and y.
  const Score shifted = score(build_map(Backend::kOpenVdb, lab, {0.1, 0.1, 0.0}), surfaces, truth, with_points, tolerance_m);
  print("openvdb, poses 10 cm off", shifted, tolerance_m);
  EXPECT_LT(shifted.precision, 0.9);
  EXPECT_LT(shifted.recall, 0.9);
  std::cout << "lab accuracy test: " << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()
            << " s\n";
}

}  // namespace
}  // namespace texgrid::pipeline
