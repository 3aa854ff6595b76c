#include "formats/cloud_ops.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <random>

#include "testing/cloud_test_util.hpp"

namespace texgrid::formats {
namespace {

TEST(CloudOps, CropIsInclusiveAndKeepsAttributes) {
  const ColorCloud c = testing::small_cloud(true, true, true);
  const ColorCloud out = crop(c, Eigen::Vector3f(0, -3, 0), Eigen::Vector3f(1.5f, 1, 3));
  ASSERT_EQ(out.size(), 3u);  // (0,0,0), (1.5,-2.25,3) on the faces, (0.1,0.2,0.3) inside
  EXPECT_EQ(out.points[1], c.points[1]);
  EXPECT_EQ(out.colors[2], c.colors[2]);
  EXPECT_EQ(out.normals[1], c.normals[1]);
  EXPECT_EQ(out.intensity[2], c.intensity[2]);
  EXPECT_TRUE(out.valid());
  EXPECT_TRUE(crop(c, Eigen::Vector3f::Constant(50), Eigen::Vector3f::Constant(60)).empty());
}

TEST(CloudOps, VoxelDownsampleAveragesPositionColorIntensityAndNormal) {
  ColorCloud c;
  c.points = {{0.1f, 0.1f, 0.1f}, {0.3f, 0.3f, 0.3f}, {1.5f, 0.f, 0.f}, {-0.2f, 0.f, 0.f}};
  c.colors = {{0, 0, 0}, {255, 101, 10}, {7, 7, 7}, {1, 2, 3}};
  c.intensity = {1.f, 3.f, 5.f, 9.f};
  c.normals = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 1}};
  const ColorCloud out = voxel_downsample(c, 1.0);
  ASSERT_EQ(out.size(), 3u);
  // sorted by voxel key: (-1,0,0), (0,0,0), (1,0,0)
  EXPECT_EQ(out.points[0], c.points[3]);
  EXPECT_TRUE(out.points[1].isApprox(Eigen::Vector3f(0.2f, 0.2f, 0.2f)));
  EXPECT_EQ(out.colors[1], (Rgb{128, 51, 5}));  // mean, rounded
  EXPECT_EQ(out.intensity[1], 2.f);
  EXPECT_TRUE(out.normals[1].isApprox(Eigen::Vector3f(1, 1, 0).normalized()));
  EXPECT_EQ(out.points[2], c.points[2]);
}

TEST(CloudOps, VoxelDownsampleLeavesOutPointsWithoutAVoxel) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  ColorCloud c;
  c.points = {{0.1f, 0.1f, 0.1f}, {nan, 0.f, 0.f}, {0.3f, 0.3f, 0.3f}, {0.f, inf, 0.f}, {0.f, 0.f, 1e30f}, {2.5f, 0.f, 0.f}};
  c.colors = {{10, 10, 10}, {99, 99, 99}, {30, 30, 30}, {99, 99, 99}, {99, 99, 99}, {5, 6, 7}};
  const ColorCloud out = voxel_downsample(c, 1.0);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_TRUE(out.points[0].isApprox(Eigen::Vector3f(0.2f, 0.2f, 0.2f)));
  EXPECT_EQ(out.colors[0], (Rgb{20, 20, 20}));
  EXPECT_EQ(out.colors[1], (Rgb{5, 6, 7}));
  EXPECT_TRUE(voxel_downsample(ColorCloud{{{nan, nan, nan}}, {}, {}, {}}, 0.1).empty());
}

TEST(CloudOps, VoxelDownsampleIsDeterministicAndIndependentOfInputOrder) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<float> u(-5.f, 5.f);
  ColorCloud c;
  for (int i = 0; i < 5000; ++i) {
    c.points.emplace_back(u(rng), u(rng), u(rng));
    c.colors.push_back({std::uint8_t(i), std::uint8_t(i * 3), std::uint8_t(i * 7)});
  }
  const ColorCloud a = voxel_downsample(c, 0.5), b = voxel_downsample(c, 0.5);
  testing::expect_same_cloud(a, b);
  EXPECT_LT(a.size(), c.size());
  EXPECT_GT(a.size(), 500u);
  ColorCloud reversed = c;
  std::reverse(reversed.points.begin(), reversed.points.end());
  std::reverse(reversed.colors.begin(), reversed.colors.end());
  const ColorCloud r = voxel_downsample(reversed, 0.5);
  ASSERT_EQ(r.size(), a.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(a.points[i].isApprox(r.points[i], 1e-5f));
  EXPECT_THROW(voxel_downsample(c, 0.0), std::invalid_argument);
}

/// Mean point per voxel, voxels in key order, points of a voxel summed in input order: what
/// voxel_downsample must give bit for bit, by a plain map.
std::vector<Eigen::Vector3f> reference_means(const ColorCloud& c, double voxel_m) {
  std::map<std::array<std::int64_t, 3>, std::vector<std::size_t>> voxels;
  for (std::size_t i = 0; i < c.size(); ++i) {
    std::array<std::int64_t, 3> key;
    for (int a = 0; a < 3; ++a) key[std::size_t(a)] = std::int64_t(std::floor(double(c.points[i][a]) / voxel_m));
    voxels[key].push_back(i);
  }
  std::vector<Eigen::Vector3f> out;
  for (const auto& [key, members] : voxels) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const auto i : members) sum += c.points[i].cast<double>();
    out.push_back((sum / double(members.size())).cast<float>());
  }
  return out;
}

TEST(CloudOps, VoxelDownsampleMatchesAPlainMapWhateverTheKeysWidth) {
  // Spans of 20, 2e6 and 2e10 voxels per axis: packed keys of 32 bits or less, of up to 63, and
  // wider than that (the comparison sort).
  for (const double voxel_m : {0.5, 5e-6, 5e-10}) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<float> u(-5.f, 5.f);
    ColorCloud c;
    for (int i = 0; i < 3000; ++i) c.points.emplace_back(u(rng), u(rng), std::round(u(rng)));  // shared z voxels
    const auto expected = reference_means(c, voxel_m);
    const ColorCloud out = voxel_downsample(c, voxel_m);
    ASSERT_EQ(out.size(), expected.size()) << voxel_m;
    for (std::size_t i = 0; i < out.size(); ++i) ASSERT_EQ(out.points[i], expected[i]) << voxel_m << " point " << i;
  }
}

TEST(CloudOps, TransformedMovesPointsAndRotatesNormals) {
  const ColorCloud c = testing::small_cloud(true, true, false);
  Pose3 T = Pose3::Identity();
  T.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(1, 2, 3);
  const ColorCloud out = transformed(c, T);
  EXPECT_TRUE(out.points[1].isApprox(Eigen::Vector3f(1 + 2.25f, 2 + 1.5f, 6.f)));
  EXPECT_TRUE(out.normals[1].isApprox(Eigen::Vector3f(0, 1, 0)));
  EXPECT_EQ(out.colors, c.colors);
}

}  // namespace
}  // namespace texgrid::formats
