// GICP's stop reasons: a small step or a flat cost is convergence; running out of iterations is not
// (the pose is still returned, better than the guess).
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

}  // namespace
}  // namespace texgrid
