// Known poses as weighted priors in the pose graph (pipeline/register/pose_prior.hpp): a scan
// whose pairs leave a direction weakly constrained is held there by its stated pose, and follows
// its pairs where they constrain it better than its stated uncertainty.
#include <gtest/gtest.h>

#include "pipeline/register/pose_prior.hpp"
#include "pipeline/register/robust_pose_graph.hpp"
#include "testing/register_fixtures.hpp"

namespace texgrid {
namespace {
using formats::Pose3;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// A pair that fixes y, z and the rotations 1e5 times better than x (a corridor along x: x is
/// degenerate at the default ratio 0.003), information 1e6 along its best direction.
Matrix6d corridor_information() {
  Matrix6d I = Matrix6d::Zero();
  I.diagonal() << 10.0, 1e6, 1e6, 1e6, 1e6, 1e6;
  return I;
}

TEST(PosePrior, MetricScaleIsTheMedianPairsRmseOnItsBestDirection) {
  const double metric = pipeline::metric_per_edge_unit(
      {{corridor_information(), 0.01, 100}, {corridor_information(), 0.02, 100}, {4.0 * corridor_information(), 0.01, 100}},
      0.001);
  // Per pair 100 / (rmse² · 1e6 or 4e6): 1, 0.25, 0.25; the median is 0.25.
  EXPECT_NEAR(metric, 0.25, 1e-12);
  EXPECT_EQ(pipeline::metric_per_edge_unit({}, 0.001), 0.0);
  EXPECT_EQ(pipeline::metric_per_edge_unit({{corridor_information(), 0.01, 0}}, 0.001), 0.0);
  // An RMSE under the floor counts as the floor.
  EXPECT_NEAR(pipeline::metric_per_edge_unit({{corridor_information(), 1e-9, 1}}, 0.001), 1.0 / (1e-6 * 1e6), 1e-9);
}

TEST(PosePrior, AStatedPoseHoldsAWeaklyConstrainedScan) {
  // Scan 1 stands at x = 2 m (its stated pose, 2 cm / 1 deg); its only pair, to the anchor (100
  // residuals of 1 cm: 1 mm across the corridor, 32 cm along it), is 20 cm off along the corridor
  // and 1 cm off across it.
  const Pose3 stated = test::station(2.0, 0.0, 0.0, 0.0);
  const Pose3 measured = test::station(2.2, 0.01, 0.0, 0.0);
  const std::vector<pipeline::PoseGraphEdge> edges = {{0, 1, measured, corridor_information()}};
  const double metric = pipeline::metric_per_edge_unit({{corridor_information(), 0.01, 100}}, 0.0005);
  pipeline::RobustGraphConfig robust;
  robust.rounds = 1;
  const auto without = pipeline::optimize_robust_pose_graph({Pose3::Identity(), stated}, edges, {true, false}, 20, robust);
  const auto prior = pipeline::prior_edge(2, 1, stated, 0.02, M_PI / 180.0, metric);
  const auto with = pipeline::optimize_robust_pose_graph({Pose3::Identity(), stated, Pose3::Identity()}, edges,
                                                         {true, false, true}, 20, robust, {prior});
  const Eigen::Vector3d free_t = without.graph.poses[1].translation(), held_t = with.graph.poses[1].translation();
  // Without the prior the pair drags the scan its 20 cm along the corridor.
  EXPECT_NEAR(free_t.x(), 2.2, 1e-3);
  // With it, the scan stays within its stated 2 cm along the corridor ...
  EXPECT_LT(std::abs(held_t.x() - 2.0), 0.02);
  // ... and still follows the pair across it, where the pair is better than the prior.
  EXPECT_NEAR(held_t.y(), 0.01, 0.002);
  EXPECT_EQ(with.weights.size(), edges.size());  // the prior is not one of the reweighted edges
}

}  // namespace
}  // namespace texgrid
