// NeighborGrid (registration's voxel-hash search) against brute force, in both of its layouts:
// dense cells over a room-sized box and hashed cells over a sparse, wide one; excluded index
// ranges; LevelMerger's voxels.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "pipeline/register/cloud_metrics.hpp"
#include "pipeline/register/gicp.hpp"

namespace texgrid {
namespace {

using pipeline::detail::NeighborGrid;

/// Uniform in a flat box of half-width extent_m, spread over `clusters` such boxes 1 km apart.
std::vector<Eigen::Vector3f> random_points(std::size_t n, float extent_m, int clusters, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-extent_m, extent_m);
  std::vector<Eigen::Vector3f> points(n);
  for (std::size_t i = 0; i < n; ++i)
    points[i] = {u(rng) + 1000.0F * static_cast<float>(i % static_cast<std::size_t>(clusters)), u(rng), 0.2F * u(rng)};
  return points;
}

/// Indices of the k nearest of `points` within radius_m, nearest first, ties by index.
std::vector<std::size_t> brute_k_nearest(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3f& q,
                                         std::size_t k, double radius_m) {
  std::vector<std::pair<float, std::size_t>> near;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (const float d2 = (points[i] - q).squaredNorm(); d2 <= radius_m * radius_m) near.push_back({d2, i});
  std::sort(near.begin(), near.end());
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < std::min(k, near.size()); ++i) out.push_back(near[i].second);
  return out;
}

void expect_matches_brute_force(int clusters) {
  constexpr float extent_m = 2.0F;
  constexpr double radius_m = 0.15;
  const auto points = random_points(3000, extent_m, clusters, 7);
  const NeighborGrid grid(points, radius_m);
  std::vector<NeighborGrid::Hit> hits;
  std::size_t found = 0;
  for (const auto& q : random_points(400, extent_m, clusters, 8)) {
    const auto brute = brute_k_nearest(points, q, 10, radius_m);
    grid.k_nearest_within(q, 10, radius_m, hits);
    ASSERT_EQ(hits.size(), brute.size());
    // Equal distances may come in either order of index; the distances must agree one by one.
    for (std::size_t i = 0; i < hits.size(); ++i)
      EXPECT_FLOAT_EQ(hits[i].squared_distance_m2, (points[brute[i]] - q).squaredNorm());
    const auto nearest = grid.nearest_within(q, radius_m);
    ASSERT_EQ(nearest.has_value(), !brute.empty());
    if (nearest) {
      EXPECT_FLOAT_EQ(nearest->squared_distance_m2, (points[brute[0]] - q).squaredNorm());
      ++found;
    }
  }
  EXPECT_GT(found, 100U);  // the radius finds neighbours often enough to test something
}

TEST(NeighborGrid, DenseCellsFindWhatBruteForceFinds) { expect_matches_brute_force(1); }

// Boxes 1 km apart: the bounding box would hold millions of cells, so the grid hashes them.
TEST(NeighborGrid, HashedCellsFindWhatBruteForceFinds) { expect_matches_brute_force(4); }

TEST(NeighborGrid, FacingSkipsPointsWhoseNormalIsOpposite) {
  // Two faces of a 4 cm wall: the nearer face looks the other way and must be skipped.
  const std::vector<Eigen::Vector3f> points = {{0.0F, 0.0F, 0.0F}, {0.04F, 0.0F, 0.0F}};
  const std::vector<Eigen::Vector3f> normals = {{1.0F, 0.0F, 0.0F}, {-1.0F, 0.0F, 0.0F}};
  const NeighborGrid grid(points, 0.15, normals);
  const Eigen::Vector3f facing(-1.0F, 0.0F, 0.0F);
  const auto any = grid.nearest_within({0.01F, 0.0F, 0.0F}, 0.15);
  const auto faced = grid.nearest_within({0.01F, 0.0F, 0.0F}, 0.15, &facing);
  ASSERT_TRUE(any && faced);
  EXPECT_EQ(any->index, 0U);
  EXPECT_EQ(faced->index, 1U);
}

TEST(NeighborGrid, ExcludedRangeIsNeverFound) {
  // A grid of two "scans" (indices [0, 1500) and [1500, 3000)): a query excluding one finds the
  // nearest point of the other, as brute force over the other alone, and never one of its own.
  const auto points = random_points(3000, 2.0F, 1, 11);
  const NeighborGrid grid(points, 0.15);
  const pipeline::detail::IndexRange first{0, 1500};
  std::size_t found = 0;
  for (const auto& q : random_points(400, 2.0F, 1, 12)) {
    const std::vector<Eigen::Vector3f> second(points.begin() + 1500, points.end());
    const auto brute = brute_k_nearest(second, q, 1, 0.15);
    const auto hit = grid.nearest_within(q, 0.15, nullptr, first);
    ASSERT_EQ(hit.has_value(), !brute.empty());
    if (!hit) continue;
    EXPECT_GE(hit->index, 1500U);
    EXPECT_FLOAT_EQ(hit->squared_distance_m2, (second[brute[0]] - q).squaredNorm());
    ++found;
  }
  EXPECT_GT(found, 100U);
}

TEST(LevelMerger, KeepsOnePointPerVoxelAndFacingAndNeverMergesFarApartPoints) {
  pipeline::detail::LevelCloud part;
  part.voxel_m = 0.05;
  // Two points in one voxel facing alike (one kept), one facing the other way (kept), and two
  // 2^20 voxels apart, which 20 bits per axis would give one key.
  const float wrap = 0.05F * static_cast<float>(1 << 20);
  part.points = {{0.01F, 0.01F, 0.01F}, {0.02F, 0.02F, 0.02F}, {0.02F, 0.02F, 0.03F}, {3e4F, 0.0F, 0.0F},
                 {3e4F - wrap, 0.0F, 0.0F}};
  part.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, -1}, {0, 0, 1}, {0, 0, 1}};
  part.covariances.assign(part.points.size(), Eigen::Matrix3f::Identity());
  pipeline::detail::LevelMerger merger;
  merger.add(part, formats::Pose3::Identity());
  EXPECT_EQ(merger.points().size(), 4U);
  merger.add(part, formats::Pose3::Identity());  // the same voxels again: nothing new but the far points
  EXPECT_EQ(merger.points().size(), 5U);
}

}  // namespace
}  // namespace texgrid
