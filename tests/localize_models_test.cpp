// Motion models, KLD bound, low-variance resampling, laser models, map from a log, eval.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "localize/core/kld.hpp"
#include "localize/core/motion_model.hpp"
#include "localize/core/path_smoother.hpp"
#include "localize/core/resample.hpp"
#include "localize/eval/eval.hpp"
#include "localize/laser/laser_models.hpp"
#include "localize/laser/log_map.hpp"
#include "testing/localize_fixtures.hpp"

namespace texgrid::localize {
namespace {

struct Moments {
  double mean_x = 0, mean_y = 0, mean_yaw = 0, var_x = 0, var_y = 0, var_yaw = 0;
};

Moments sample_moments(const MotionModel& model, const formats::Pose2& delta, int n = 20000) {
  std::mt19937_64 rng(7);
  std::vector<formats::Pose2> s(n);
  for (auto& p : s) p = model.sample({}, delta, rng);
  Moments m;
  for (const auto& p : s) m.mean_x += p.x / n, m.mean_y += p.y / n, m.mean_yaw += p.yaw / n;
  for (const auto& p : s) {
    m.var_x += (p.x - m.mean_x) * (p.x - m.mean_x) / n;
    m.var_y += (p.y - m.mean_y) * (p.y - m.mean_y) / n;
    m.var_yaw += (p.yaw - m.mean_yaw) * (p.yaw - m.mean_yaw) / n;
  }
  return m;
}

TEST(MotionModel, EliazarParrStraightMeanAndVariance) {
  EliazarParrConfig c;
  const auto m = sample_moments(EliazarParrMotionModel(c), {1.0, 0.0, 0.0});
  EXPECT_NEAR(m.mean_x, 1.0, 0.005);
  EXPECT_NEAR(m.mean_y, 0.0, 0.005);
  // Along: sigma_dd^2 D^2; across: sigma_cd^2 D^2 plus the turn's share (D T'/2 to first order).
  EXPECT_NEAR(m.var_x, c.sigma_dd * c.sigma_dd, 0.1 * c.sigma_dd * c.sigma_dd);
  const double var_turn = c.sigma_td * c.sigma_td;
  EXPECT_NEAR(m.var_y, c.sigma_cd * c.sigma_cd + var_turn / 4.0, 0.1 * c.sigma_cd * c.sigma_cd);
  EXPECT_NEAR(m.var_yaw, var_turn, 0.1 * var_turn);
}

TEST(MotionModel, EliazarParrTurnInPlaceAndBias) {
  EliazarParrConfig c;
  c.mu_tt = 0.1;  // turns 10 % more than reported
  const auto m = sample_moments(EliazarParrMotionModel(c), {0.0, 0.0, 1.0});
  EXPECT_NEAR(m.mean_yaw, 1.1, 0.01);
  EXPECT_NEAR(m.var_yaw, c.sigma_tt * c.sigma_tt, 0.1 * c.sigma_tt * c.sigma_tt);
  // d and lateral are both rotated by T'/2: var_x = sigma_dt^2 cos^2 + sigma_ct^2 sin^2.
  EXPECT_NEAR(m.var_x, c.sigma_dt * c.sigma_dt * std::pow(std::cos(0.55), 2) + c.sigma_ct * c.sigma_ct * std::pow(std::sin(0.55), 2), 4e-5);
}

TEST(MotionModel, OdometryModelVariances) {
  OdometryModelConfig c{0.05, 0.01, 0.04, 0.0};
  const auto m = sample_moments(OdometryMotionModel(c), {2.0, 0.0, 0.0});
  EXPECT_NEAR(m.mean_x, 2.0 * std::exp(-0.5 * c.alpha2 * 4.0), 0.01);  // E[cos(rot1)] shrinks it
  EXPECT_NEAR(m.var_x, c.alpha3 * 4.0, 0.1 * c.alpha3 * 4.0);
  // rot1 and rot2 each have variance a2 trans^2; the heading sums them.
  EXPECT_NEAR(m.var_yaw, 2.0 * c.alpha2 * 4.0, 0.1 * 2.0 * c.alpha2 * 4.0);
  // The lateral error is trans * rot1.
  EXPECT_NEAR(m.var_y, 4.0 * c.alpha2 * 4.0, 0.12 * 4.0 * c.alpha2 * 4.0);
}

TEST(MotionModel, NoiseFreeModelsReproduceTheIncrement) {
  const formats::Pose2 delta{0.3, 0.1, 0.4}, start{1.0, 2.0, 0.5};
  std::mt19937_64 rng(1);
  const EliazarParrConfig ep{0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  for (const MotionModel* m : std::initializer_list<const MotionModel*>{
           new EliazarParrMotionModel(ep), new OdometryMotionModel({0, 0, 0, 0})}) {
    const auto p = m->sample(start, delta, rng);
    const auto expected = formats::compose(start, delta);
    EXPECT_NEAR(p.x, expected.x, 1e-9);
    EXPECT_NEAR(p.y, expected.y, 1e-9);
    EXPECT_NEAR(p.yaw, expected.yaw, 1e-9);
    delete m;
  }
}

TEST(MotionModel, DensityIsTheOneTheSamplesComeFrom) {
  // The smoother's backward weights (path_smoother.hpp) need log p(to | from, delta) of exactly
  // the distribution sample() draws from: the mean log-density of its own samples is minus the
  // entropy of the three Gaussians, sum of -0.5 log(2 pi e var), and a pose off the increment
  // scores lower than one on it.
  const formats::Pose2 start{1.0, 2.0, 0.5}, delta{0.4, 0.05, 0.3};
  EliazarParrConfig ep;
  const double T = delta.yaw, D = std::cos(T / 2) * delta.x + std::sin(T / 2) * delta.y;
  const auto var = [&](double per_m, double per_rad) { return D * D * per_m * per_m + T * T * per_rad * per_rad; };
  const double ep_entropy = 0.5 * (std::log(2 * M_PI * M_E * var(ep.sigma_dd, ep.sigma_dt)) +
                                   std::log(2 * M_PI * M_E * var(ep.sigma_cd, ep.sigma_ct)) +
                                   std::log(2 * M_PI * M_E * var(ep.sigma_td, ep.sigma_tt)));
  const OdometryModelConfig od{0.05, 0.01, 0.04, 0.01};
  const double trans = std::hypot(delta.x, delta.y), rot1 = std::atan2(delta.y, delta.x), rot2 = T - rot1;
  const double od_entropy =
      0.5 * (std::log(2 * M_PI * M_E * (od.alpha1 * rot1 * rot1 + od.alpha2 * trans * trans)) +
             std::log(2 * M_PI * M_E * (od.alpha3 * trans * trans + od.alpha4 * (rot1 * rot1 + rot2 * rot2))) +
             std::log(2 * M_PI * M_E * (od.alpha1 * rot2 * rot2 + od.alpha2 * trans * trans)));
  const EliazarParrMotionModel ep_model(ep);
  const OdometryMotionModel od_model(od);
  const std::pair<const MotionModel*, double> cases[] = {{&ep_model, ep_entropy}, {&od_model, od_entropy}};
  for (const auto& [model, entropy] : cases) {
    std::mt19937_64 rng(3);
    double mean = 0.0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) mean += model->log_density(start, model->sample(start, delta, rng), delta) / n;
    EXPECT_NEAR(mean, -entropy, 0.03);
    const auto on = formats::compose(start, delta);
    EXPECT_GT(model->log_density(start, on, delta), model->log_density(start, {on.x + 0.1, on.y, on.yaw}, delta));
  }
}

TEST(PathSmoother, EarlierPosesAreWeighedByTheLaterOnes) {
  // Two equally weighted hypotheses at step 0, 1 m apart; the robot then reports 1 m forward and
  // the only particle of step 1 is 1 m ahead of the first: the filter's step 0 says 50/50, the
  // smoothed paths pick the hypothesis the later step supports.
  EliazarParrConfig c;
  const EliazarParrMotionModel model(c);
  std::vector<ParticleFilter::Step> steps(2);
  steps[0].poses = {{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}};
  steps[0].log_w = {std::log(0.5), std::log(0.5)};
  steps[1].poses = {{1.02, 0.0, 0.0}};
  steps[1].log_w = {0.0};
  const std::vector<formats::Pose2> deltas = {{}, {1.0, 0.0, 0.0}};
  const auto paths = sample_smoothed_paths(steps, deltas, model, 200, 9);
  ASSERT_EQ(paths.size(), 200u);
  int first = 0;
  for (const auto& p : paths) {
    ASSERT_EQ(p.size(), 2u);
    EXPECT_DOUBLE_EQ(p[1].x, 1.02);
    first += p[0].x == 0.0;
  }
  EXPECT_EQ(first, 200);
  // Same seed, same paths; mismatched deltas: none.
  EXPECT_EQ(sample_smoothed_paths(steps, deltas, model, 200, 9)[17][0].x, paths[17][0].x);
  EXPECT_TRUE(sample_smoothed_paths(steps, std::vector<formats::Pose2>(1), model, 5, 9).empty());
}

TEST(Kld, QuantileAndBound) {
  EXPECT_NEAR(normal_quantile(0.99), 2.326348, 1e-5);
  EXPECT_NEAR(normal_quantile(0.5), 0.0, 1e-9);
  EXPECT_NEAR(normal_quantile(0.025), -1.959964, 1e-5);
  EXPECT_EQ(kld_bound(1, 0.05, 0.01), 1.0);
  // By hand: k = 2 -> 1/(0.1) * (1 - 2/9 + sqrt(2/9) 2.326348)^3.
  const double a = 2.0 / 9.0;
  EXPECT_NEAR(kld_bound(2, 0.05, 0.01), 10.0 * std::pow(1 - a + std::sqrt(a) * 2.326348, 3), 1e-3);
  // Fox 2003: the chi-square quantile chi2(k-1, 1-delta) / (2 eps); chi2(99, 0.99) = 134.642.
  EXPECT_NEAR(kld_bound(100, 0.05, 0.01), 1346.4, 1.0);
  EXPECT_GT(kld_bound(50, 0.05, 0.01), kld_bound(20, 0.05, 0.01));
}

TEST(Kld, HistogramCountsBins) {
  KldConfig c;
  KldHistogram h(c);
  EXPECT_TRUE(h.add({0.1, 0.1, 0.0}));
  EXPECT_FALSE(h.add({0.4, 0.2, 0.05}));
  EXPECT_TRUE(h.add({-0.1, 0.1, 0.0}));
  EXPECT_TRUE(h.add({0.1, 0.1, 1.0}));
  EXPECT_EQ(h.occupied_bins(), 3u);
}

TEST(Resample, LowVarianceDrawsProportionally) {
  std::mt19937_64 rng(3);
  const std::vector<double> w{0.5, 0.25, 0.125, 0.125, 0.0};
  const auto idx = low_variance_resample(w, 8, rng);
  ASSERT_EQ(idx.size(), 8u);
  std::vector<int> count(5, 0);
  for (auto i : idx) ++count[i];
  EXPECT_EQ(count, (std::vector<int>{4, 2, 1, 1, 0}));  // exact: m w is an integer here
  EXPECT_TRUE(std::is_sorted(idx.begin(), idx.end()));
  const auto many = low_variance_resample({0.3, 0.7}, 1000, rng);
  const auto ones = std::count(many.begin(), many.end(), 1u);
  EXPECT_GE(ones, 699);
  EXPECT_LE(ones, 701);
}

formats::LaserScan one_beam(double range, double max_range = 8.0) {
  formats::LaserScan s;
  s.ranges = {float(range)}, s.max_range = max_range, s.start_angle = 0.0, s.angular_resolution = 0.01;
  return s;
}

TEST(LaserModels, LikelihoodFieldValues) {
  // A wall at x in [2.0, 2.05): the beam end point's distance to it sets the likelihood.
  formats::Grid2D g;
  g.resolution = 0.05, g.width = 80, g.height = 40;
  g.cells.assign(std::size_t(g.width) * g.height, formats::Cell::kFree);
  for (int y = 0; y < g.height; ++y) g.at(40, y) = formats::Cell::kOccupied;
  LaserModelConfig c;
  c.beams = 1, c.max_range = 8.0, c.likelihood_scale = 1.0;
  const LikelihoodFieldModel model(g, c);
  const auto scan = one_beam(1.0);
  const Observation z{0.0, &scan, nullptr, nullptr};
  const std::vector<formats::Pose2> poses{{1.025, 1.0, 0.0}, {0.725, 1.0, 0.0}, {1.025, 1.0, M_PI}};
  std::vector<double> ll(3);
  model.log_likelihood(z, poses, ll);
  const auto expected = [&](double d) {
    return std::log(c.z_hit * std::exp(-0.5 * d * d / (c.sigma_hit * c.sigma_hit)) / (c.sigma_hit * std::sqrt(2 * M_PI)) +
                    c.z_rand / 8.0);
  };
  EXPECT_NEAR(ll[0], expected(0.0), 1e-5);   // end point in the wall cell
  EXPECT_NEAR(ll[1], expected(0.3), 1e-5);   // 6 cells short
  EXPECT_NEAR(ll[2], expected(std::min(2.0, c.max_distance)), 1e-5);  // facing away: 2 m from the wall
  EXPECT_GT(ll[0], ll[1]);
}

TEST(LaserModels, AllModelsPreferTheTruePose) {
  const auto g = fixtures::make_world();
  std::mt19937_64 rng(5);
  const formats::Pose2 truth{3.0, 3.5, 0.3};
  const auto scan = fixtures::simulate_scan(g, truth, 0.0, rng);
  const Observation z{0.0, &scan, nullptr, nullptr};
  const LikelihoodFieldModel lf(g);
  const BeamModel beam(g);
  const PropagationModel prop(g);
  const std::vector<formats::Pose2> poses{truth, {3.3, 3.5, 0.3}, {3.0, 3.2, 0.3}, {3.0, 3.5, 0.5}};
  for (const SensorModel* m : std::initializer_list<const SensorModel*>{&lf, &beam, &prop}) {
    std::vector<double> ll(poses.size());
    m->log_likelihood(z, poses, ll);
    for (std::size_t i = 1; i < ll.size(); ++i) EXPECT_GT(ll[0], ll[i] + 1.0) << "pose " << i;
  }
}

TEST(LaserModels, RayCasterFindsTheWall) {
  const auto g = fixtures::make_world();
  const RayCaster caster(g);
  EXPECT_NEAR(caster.cast(3.0, 2.5, 1.0, 0.0, 8.0), 4.0, 0.05);          // partition at x = 7.0
  EXPECT_NEAR(caster.cast(3.0, 2.5, 0.0, -1.0, 8.0), 2.3, 0.05);         // bottom wall at y = 0.2
  EXPECT_NEAR(caster.cast(3.0, 2.5, std::cos(0.3), std::sin(0.3), 8.0),
              fixtures::march(g, 3.0, 2.5, 0.3, 8.0), 0.06);
  EXPECT_EQ(caster.cast(3.0, 3.75, 1.0, 0.0, 8.0), 8.0);                 // through the door, nothing in range
  EXPECT_EQ(caster.cast(3.0, 2.5, 1.0, 0.0, 2.0), 2.0);                  // beyond max range
}

TEST(LogMap, RasterizesWallsAndFreeSpace) {
  const auto world = fixtures::make_world();
  const auto log = fixtures::make_run(world, 11);
  auto truth_log = log;  // map with the true poses
  for (std::size_t i = 0; i < truth_log.scans.size(); ++i) {
    const auto p = formats::to_pose2(log.groundtruth[i].pose);
    truth_log.scans[i].robot_pose = p;
    truth_log.scans[i].laser_pose = formats::compose(p, {0.1, 0.0, 0.0});
  }
  const auto map = map_from_log(truth_log);
  ASSERT_TRUE(map.ok()) << map.error().message;
  const auto cell = [&](double x, double y) {
    const auto c = map->world_to_cell({x, y});
    return map->at(c.x(), c.y());
  };
  EXPECT_EQ(cell(7.02, 1.5), formats::Cell::kOccupied);  // the partition's face, seen from the left room
  EXPECT_EQ(cell(2.0, 0.18), formats::Cell::kOccupied);  // the bottom wall's inner face
  EXPECT_NE(cell(7.1, 1.5), formats::Cell::kFree);       // inside the wall: never crossed
  EXPECT_EQ(cell(2.0, 2.0), formats::Cell::kFree);
  EXPECT_EQ(cell(5.5, 3.5), formats::Cell::kFree);
  EXPECT_EQ(map->occupancy_probability.size(), map->cells.size());
  EXPECT_FALSE(map_from_log(formats::RobotLog{}).ok());
}

TEST(Eval, AssociatesByTimestamp) {
  formats::Trajectory est, ref;
  for (int i = 0; i < 10; ++i) {
    ref.push_back({0.1 * i, formats::to_pose3({double(i), 0.0, 0.0})});
    est.push_back({0.1 * i + 0.01, formats::to_pose3({double(i), i == 9 ? 0.4 : 0.1, 0.1})});
  }
  est.push_back({5.0, formats::to_pose3({0, 0, 0})});  // no reference near t = 5
  const auto e = compare_trajectories(est, ref);
  ASSERT_TRUE(e.ok());
  EXPECT_EQ(e->matched, 10u);
  EXPECT_EQ(e->unmatched, 1u);
  EXPECT_NEAR(e->mean_xy, 0.13, 1e-9);
  EXPECT_NEAR(e->max_xy, 0.4, 1e-9);
  EXPECT_NEAR(e->final_xy, 0.4, 1e-9);
  EXPECT_NEAR(e->ate_rmse, std::sqrt((9 * 0.01 + 0.16) / 10), 1e-9);
  EXPECT_NEAR(e->mean_heading_deg, 0.1 * 180 / M_PI, 1e-6);
  EXPECT_FALSE(compare_trajectories(est, {}).ok());
}

}  // namespace
}  // namespace texgrid::localize
