// GICP's stop reasons: a small step or a flat cost is convergence; running out of iterations is not
// (the pose is still returned, better than the guess); a stop distance ends it once the pose has
// moved that far from the guess (neither converged nor out of iterations).
#include <gtest/gtest.h>

#include "pipeline/register/gicp.hpp"
#include "testing/register_fixtures.hpp"

namespace texgrid {
namespace {

struct Pair {
  pipeline::detail::LevelCloud target, source;
  formats::Pose3 truth, guess;
};

Pair shifted_pair() {
  const auto room = test::make_room(0.05F);
  Pair p;
  const formats::Pose3 a = test::station(5.0, 3.5, 1.5, 0.0);
  p.truth = test::station(0.0, 0.0, 0.0, 0.0);
  p.guess = test::station(0.15, -0.1, 0.02, 0.04);
  p.target = pipeline::detail::make_level(test::view_from(room, a, 12.0, 0.002, 1), 0.1, 0.3);
  p.source = pipeline::detail::make_level(test::view_from(room, a, 12.0, 0.002, 2), 0.1, 0.3);
  return p;
}

TEST(GicpConvergence, OutOfIterationsIsNotConverged) {
  const Pair p = shifted_pair();
  pipeline::detail::GaussNewtonParams params;
  params.max_iterations = 1;
  const auto one = pipeline::detail::align_gauss_newton(p.target, p.source, p.guess, params);
  EXPECT_EQ(one.iterations, 1);
  EXPECT_FALSE(one.converged);
  EXPECT_TRUE(one.out_of_iterations);
  // still a usable pose: closer to the truth than the guess was
  EXPECT_LT(test::pose_error(one.T_target_source, p.truth).translation_m,
            test::pose_error(p.guess, p.truth).translation_m);

  params.max_iterations = 60;
  const auto full = pipeline::detail::align_gauss_newton(p.target, p.source, p.guess, params);
  EXPECT_TRUE(full.converged);
  EXPECT_FALSE(full.out_of_iterations);
  EXPECT_LT(full.iterations, 60);
  EXPECT_LT(test::pose_error(full.T_target_source, p.truth).translation_m, 0.02);
}

TEST(GicpConvergence, StopDistanceEndsTheAlignmentOnceMovedThatFar) {
  const Pair p = shifted_pair();  // the truth lies 0.18 m / 2.3 deg from the guess
  pipeline::detail::GaussNewtonParams params;
  params.max_iterations = 60;
  params.stop_beyond_m = 0.05;
  const auto stopped = pipeline::detail::align_gauss_newton(p.target, p.source, p.guess, params);
  EXPECT_TRUE(stopped.moved_beyond);
  EXPECT_FALSE(stopped.converged);
  EXPECT_FALSE(stopped.out_of_iterations);
  EXPECT_GE(test::pose_error(stopped.T_target_source, p.guess).translation_m, 0.05);
  EXPECT_GT(test::pose_error(stopped.T_target_source, p.truth).translation_m, 0.02);  // not there yet

  params.stop_beyond_m = 0.5;  // farther than the truth: no effect
  const auto full = pipeline::detail::align_gauss_newton(p.target, p.source, p.guess, params);
  EXPECT_FALSE(full.moved_beyond);
  EXPECT_TRUE(full.converged);
  EXPECT_LT(test::pose_error(full.T_target_source, p.truth).translation_m, 0.02);
}

}  // namespace
}  // namespace texgrid
