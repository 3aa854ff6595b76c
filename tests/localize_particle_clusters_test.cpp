// The particle set's clusters and the estimate made from them (particle_clusters.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "localize/core/particle_clusters.hpp"

namespace texgrid::localize {
namespace {

constexpr double kDeg = M_PI / 180.0;

TEST(ParticleClusters, SplitBeliefReportsTheHeavierModeNotTheMeanBetweenThem) {
  // Two modes 3 m apart along x, 60% and 40% of the weight, each spread 0.1 m.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 0.1);
  std::vector<formats::Pose2> poses;
  std::vector<double> weights;
  for (int i = 0; i < 300; ++i) {
    const bool heavy = i % 2 == 0;
    poses.push_back({(heavy ? 0.0 : 3.0) + g(rng), 1.0 + g(rng), 0.2 + 0.1 * g(rng)});
    weights.push_back(heavy ? 0.6 : 0.4);
  }
  const auto clusters = particle_clusters(poses, weights);
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_NEAR(clusters[0].weight, 0.6, 1e-9);
  EXPECT_NEAR(clusters[1].weight, 0.4, 1e-9);
  EXPECT_EQ(clusters[0].count, 150u);
  EXPECT_NEAR(clusters[0].mean.x, 0.0, 0.03);
  EXPECT_NEAR(clusters[0].mean.y, 1.0, 0.03);
  EXPECT_NEAR(clusters[0].mean.yaw, 0.2, 0.01);
  EXPECT_NEAR(clusters[1].mean.x, 3.0, 0.03);
  // The mean of all particles lies between the modes, where there is no particle.
  EXPECT_NEAR(weighted_mean(poses, weights).x, 1.2, 0.05);
}

TEST(ParticleClusters, OneConcentratedSetIsOneClusterWithTheOverallMean) {
  std::mt19937_64 rng(6);
  std::normal_distribution<double> g(0.0, 0.15);
  std::vector<formats::Pose2> poses;
  std::vector<double> weights;
  for (int i = 0; i < 500; ++i) {
    // Headings around +-180 deg: the yaw bins wrap.
    poses.push_back({10.0 + g(rng), -4.0 + g(rng), formats::wrap_angle(M_PI + 3 * kDeg * g(rng) / 0.15)});
    weights.push_back(1.0 + i % 3);
  }
  const auto clusters = particle_clusters(poses, weights);
  ASSERT_EQ(clusters.size(), 1u);
  EXPECT_NEAR(clusters[0].weight, 1.0, 1e-12);
  const auto all = weighted_mean(poses, weights);
  EXPECT_NEAR(clusters[0].mean.x, all.x, 1e-9);
  EXPECT_NEAR(clusters[0].mean.y, all.y, 1e-9);
  EXPECT_NEAR(std::abs(formats::wrap_angle(clusters[0].mean.yaw - M_PI)), 0.0, 2 * kDeg);
}

TEST(ParticleClusters, OppositeHeadingsAtOnePlaceAreTwoClusters) {
  const std::vector<formats::Pose2> poses{{0, 0, 0.0}, {0.1, 0, 0.05}, {0, 0.1, M_PI}, {0.1, 0.1, M_PI - 0.05}};
  const std::vector<double> weights{1, 1, 1, 2};
  const auto clusters = particle_clusters(poses, weights);
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_NEAR(clusters[0].weight, 0.6, 1e-12);
  EXPECT_NEAR(std::abs(clusters[0].mean.yaw), M_PI, 0.05);
}

TEST(ParticleClusters, EmptyOrWeightlessSetsHaveNoClusters) {
  EXPECT_TRUE(particle_clusters({}, {}).empty());
  const std::vector<formats::Pose2> poses{{0, 0, 0}, {1, 1, 1}};
  EXPECT_TRUE(particle_clusters(poses, std::vector<double>{0.0, 0.0}).empty());
}

}  // namespace
}  // namespace texgrid::localize
