// Registration without initial poses, synthetic: max clique, GNC-TLS against plain least squares,
// the whole robust estimate under 90 % wrong matches, FPFH pairs of the synthetic room from any
// yaw, upright and not; the pair graph, Scan Context and levelling.
#include <gtest/gtest.h>

#include <random>

#include "formats/cloud_ops.hpp"
#include "pipeline/register/global/global_align.hpp"
#include "pipeline/register/global/pair_graph.hpp"
#include "pipeline/register/global/robust_estimate.hpp"
#include "pipeline/register/global/scan_context.hpp"
#include "pipeline/register/global/unposed_registration.hpp"
#include "testing/register_fixtures.hpp"

namespace texgrid {
namespace {
using formats::Pose3;
using pipeline::global::RobustConfig;
using test::pose_error;

constexpr double kDeg = M_PI / 180.0;

Pose3 tilted(double x, double y, double z, double yaw, double tilt) {
  Pose3 T = test::station(x, y, z, yaw);
  T.linear() = T.linear() * Eigen::AngleAxisd(tilt, Eigen::Vector3d(1, 0.5, 0).normalized()).toRotationMatrix();
  return T;
}

/// n correspondences of which `inliers` are b = T a + noise and the rest random in a 10 m box.
void make_matches(const Pose3& T, std::size_t n, std::size_t inliers, double noise_m, std::uint64_t seed,
                  std::vector<Eigen::Vector3d>& a, std::vector<Eigen::Vector3d>& b) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> box(-5.0, 5.0), jitter(-noise_m, noise_m);
  a.clear();
  b.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p(box(rng), box(rng), box(rng));
    a.push_back(p);
    b.push_back(i % (n / inliers) == 0 ? Eigen::Vector3d(T * p + Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng)))
                                       : Eigen::Vector3d(box(rng), box(rng), box(rng)));
  }
}

TEST(MaxClique, FindsThePlantedCliqueInARandomGraph) {
  std::mt19937_64 rng(3);
  const std::size_t n = 200;
  std::vector<std::vector<std::size_t>> adj(n);
  std::bernoulli_distribution edge(0.1);
  std::vector<std::size_t> planted;
  for (std::size_t v = 0; v < n; v += 10) planted.push_back(v);  // 20 vertices
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      if ((i % 10 == 0 && j % 10 == 0) || edge(rng)) adj[i].push_back(j), adj[j].push_back(i);
  for (auto& l : adj) std::sort(l.begin(), l.end());
  const auto clique = pipeline::global::max_clique_heuristic(adj);
  EXPECT_EQ(clique, planted);
  for (std::size_t x = 0; x < clique.size(); ++x)  // and it is a clique
    for (std::size_t y = x + 1; y < clique.size(); ++y)
      EXPECT_TRUE(std::binary_search(adj[clique[x]].begin(), adj[clique[x]].end(), clique[y]));
  EXPECT_TRUE(pipeline::global::max_clique_heuristic({}).empty());
}

TEST(GncTls, RejectsOutliersThatPullLeastSquaresAway) {
  const Pose3 T = tilted(1.0, -2.0, 0.3, 50 * kDeg, 10 * kDeg);
  std::vector<Eigen::Vector3d> a, b;
  make_matches(T, 100, 50, 0.01, 5, a, b);  // half wrong
  const std::vector<double> ones(a.size(), 1.0);
  const auto plain = pose_error(T, pipeline::global::weighted_rigid_fit(a, b, ones, false));
  RobustConfig config;
  config.noise_bound_m = 0.05;
  std::vector<double> w;
  const auto robust = pose_error(T, pipeline::global::gnc_tls(a, b, config, w));
  EXPECT_GT(plain.rotation_rad, 5 * kDeg);  // the baseline is pulled far off
  EXPECT_LT(robust.translation_m, 0.01);
  EXPECT_LT(robust.rotation_rad, 0.2 * kDeg);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    kept += w[i] > 0.5;
    if (i % 2 == 0) {
      EXPECT_EQ(w[i], 1.0) << i;
    }
  }
  EXPECT_LE(kept, 55u);
}

TEST(RobustEstimate, NinetyPercentWrongMatchesFullAndUpright) {
  for (const bool upright : {false, true}) {
    const Pose3 T = upright ? test::station(2.0, 0.5, 0.1, 140 * kDeg) : tilted(2.0, 0.5, 0.1, 140 * kDeg, 25 * kDeg);
    std::vector<Eigen::Vector3d> a, b;
    make_matches(T, 1000, 100, 0.02, 11, a, b);
    RobustConfig config;
    config.noise_bound_m = 0.05;
    config.upright = upright;
    const auto est = pipeline::global::robust_estimate(a, b, config);
    ASSERT_TRUE(est.ok);
    EXPECT_GE(est.clique_size, 95u);
    EXPECT_LE(est.clique_size, 110u);
    const auto e = pose_error(T, est.T_target_source);
    EXPECT_LT(e.translation_m, 0.01) << upright;
    EXPECT_LT(e.rotation_rad, 0.3 * kDeg) << upright;
    if (upright) {
      EXPECT_NEAR(std::abs(Eigen::AngleAxisd(est.T_target_source.linear()).axis().z()), 1.0, 1e-9);
    }
  }
  std::vector<Eigen::Vector3d> a = {{0, 0, 0}, {1, 0, 0}}, b = a;
  EXPECT_FALSE(pipeline::global::robust_estimate(a, b, {}).ok);  // two matches fix no pose
}

/// The synthetic room seen from two stations 3 m and 120 deg apart: features and the robust
/// estimate land within GICP's reach, GICP on the truth; identity (the baseline) is far off.
TEST(GlobalPair, SyntheticRoomFromNoGuess) {
  const auto room = test::make_room(0.05F);
  const Pose3 A = test::station(3.0, 3.0, 1.2, 0.0), B = test::station(6.0, 4.0, 1.0, 120 * kDeg);
  pipeline::PreprocessConfig pre;
  const auto ta = pipeline::preprocess_scan(test::view_from(room, A, 12.0, 0.005, 1), pre, "a");
  const auto tb = pipeline::preprocess_scan(test::view_from(room, B, 12.0, 0.005, 2), pre, "b");
  ASSERT_TRUE(ta.ok() && tb.ok());
  const Pose3 truth = A.inverse() * B;
  pipeline::PairConfig pair;
  const auto target = pipeline::prepare_cloud(*ta, pair), source = pipeline::prepare_cloud(*tb, pair);
  for (const bool upright : {false, true}) {
    pipeline::global::GlobalPairConfig config;
    config.upright = upright;
    const double voxel = pipeline::global::feature_voxel(*ta, config.target_points);
    EXPECT_GT(voxel, 0.05);
    const auto fa = pipeline::global::scan_features(*ta, voxel, config);
    const auto fb = pipeline::global::scan_features(*tb, voxel, config);
    EXPECT_GT(fa.points.size(), 2000u);
    const auto r = pipeline::global::register_pair_without_guess(target, source, fa, fb, config, pair);
    ASSERT_TRUE(r.ok()) << r.estimate.failure << " / " << r.refined.failure;
    const auto coarse = pose_error(truth, r.estimate.T_target_source);
    EXPECT_LT(coarse.translation_m, 2.0 * voxel) << upright;
    EXPECT_LT(coarse.rotation_rad, 3 * kDeg) << upright;
    const auto fine = pose_error(truth, r.refined.T_target_source);
    EXPECT_LT(fine.translation_m, 0.01) << upright;
    EXPECT_LT(fine.rotation_rad, 0.1 * kDeg) << upright;
    EXPECT_GT(pose_error(truth, Pose3::Identity()).translation_m, 1.0);
  }
}

}  // namespace
}  // namespace texgrid

namespace texgrid {
namespace {

pipeline::global::PairEdge edge(std::size_t t, std::size_t s, const formats::Pose3& T_t_s, double w) {
  return {t, s, T_t_s, w, true, {}};
}

/// Four scans on a line, every pair matched; one pair (1, 3) matched wrongly (1 m off). Its
/// triangles do not close: it is dropped, the right pairs stay, and the placement is the truth.
TEST(PairGraph, AWrongPairIsDroppedByItsCyclesAndTheRestPlaceTheScans) {
  std::vector<Pose3> truth = {Pose3::Identity(), test::station(2, 0, 0, 0.3), test::station(4, 1, 0, 0.8),
                              test::station(6, 1, 0.2, 1.5)};
  std::vector<pipeline::global::PairEdge> edges;
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t j = i + 1; j < 4; ++j) {
      Pose3 T = truth[i].inverse() * truth[j];
      if (i == 1 && j == 3) T = T * test::station(1.0, 0, 0, 0.4);
      edges.push_back(edge(i, j, T, i == 1 && j == 3 ? 0.95 : 0.8));  // the wrong one fits best
    }
  pipeline::global::reject_inconsistent_cycles(edges, 4, 0.25, 3 * kDeg);
  for (const auto& e : edges) {
    const bool wrong = e.target == 1 && e.source == 3;
    EXPECT_EQ(e.kept, !wrong) << e.target << "-" << e.source << ": " << e.why;
    if (wrong) {
      EXPECT_NE(e.why.find("inconsistent around the cycle"), std::string::npos);
    }
  }
  // The wrong pair is the heaviest: without the check the spanning tree would take it.
  const auto placed = pipeline::global::place_scans(edges, {std::nullopt, std::nullopt, std::nullopt, std::nullopt});
  ASSERT_EQ(placed.order.size(), 4u);
  EXPECT_EQ(placed.order.front(), 0u);
  for (std::size_t k = 0; k < 4; ++k) {
    ASSERT_TRUE(placed.T_world_scanner[k].has_value());
    EXPECT_LT(pose_error(truth[k], *placed.T_world_scanner[k]).translation_m, 1e-9) << k;
  }
}

/// A scan that matches nothing is not placed, and says so; a group tied to no known pose is left
/// out when another group has one; the known poses are kept.
TEST(PairGraph, UnmatchedScansAndUntiedGroupsAreLeftOut) {
  const Pose3 A = test::station(10, 0, 0, 0.0), B = test::station(12, 0, 0, 0.5);
  std::vector<pipeline::global::PairEdge> edges = {edge(0, 1, A.inverse() * B, 0.9),
                                                   edge(2, 3, test::station(1, 0, 0, 0), 0.9)};
  auto failed = edge(0, 4, Pose3::Identity(), 0.1);
  failed.kept = false;
  edges.push_back(failed);
  const auto placed = pipeline::global::place_scans(edges, {A, std::nullopt, std::nullopt, std::nullopt, std::nullopt});
  EXPECT_TRUE(placed.T_world_scanner[0].has_value());
  ASSERT_TRUE(placed.T_world_scanner[1].has_value());
  EXPECT_LT(pose_error(B, *placed.T_world_scanner[1]).translation_m, 1e-9);
  EXPECT_FALSE(placed.T_world_scanner[2].has_value());
  EXPECT_FALSE(placed.T_world_scanner[3].has_value());
  EXPECT_FALSE(placed.T_world_scanner[4].has_value());
  EXPECT_NE(placed.why_not[2].find("tied to none"), std::string::npos);
  EXPECT_NE(placed.why_not[4].find("matches no other scan"), std::string::npos);
  EXPECT_EQ(placed.order, (std::vector<std::size_t>{0, 1}));
  // No pose known at all: the largest group is placed, from its first scan.
  const auto free = pipeline::global::place_scans(edges, std::vector<std::optional<Pose3>>(5));
  EXPECT_EQ(free.order.size(), 2u);
}

/// Three scans, one wrong pair: no triangle closes anywhere, so the lightest pair is blamed.
TEST(PairGraph, ThreeScansBlameTheLightestPair) {
  std::vector<pipeline::global::PairEdge> edges = {edge(0, 1, test::station(1, 0, 0, 0), 0.9),
                                                   edge(1, 2, test::station(1, 0, 0, 0), 0.9),
                                                   edge(0, 2, test::station(3, 1, 0, 1.0), 0.4)};
  pipeline::global::reject_inconsistent_cycles(edges, 3, 0.25, 3 * kDeg);
  EXPECT_TRUE(edges[0].kept);
  EXPECT_TRUE(edges[1].kept);
  EXPECT_FALSE(edges[2].kept);
}

/// Scans 0, 1, 2 agree around their triangle; scan 3 ties to the group by its right pair to 1
/// (its only one) and by a wrong, lighter pair to 2. The open triangle 1-2-3 blames the lighter
/// of its two edges that close nothing: the bridge 1-3 stays and scan 3 is placed right.
TEST(PairGraph, AnOpenTriangleKeepsTheHeavierOfTwoUnclosedEdges) {
  std::vector<Pose3> truth = {Pose3::Identity(), test::station(2, 0, 0, 0.3), test::station(4, 1, 0, 0.8),
                              test::station(6, 1, 0.2, 1.5)};
  const auto right = [&](std::size_t i, std::size_t j, double w) { return edge(i, j, truth[i].inverse() * truth[j], w); };
  std::vector<pipeline::global::PairEdge> edges = {right(0, 1, 0.9), right(1, 2, 0.9), right(0, 2, 0.9), right(1, 3, 0.85),
                                                   edge(2, 3, test::station(-12, 0, 0, M_PI), 0.38)};
  pipeline::global::reject_inconsistent_cycles(edges, 4, 0.25, 3 * kDeg);
  for (std::size_t k = 0; k < 4; ++k) EXPECT_TRUE(edges[k].kept) << k << ": " << edges[k].why;
  EXPECT_FALSE(edges[4].kept);
  const auto placed = pipeline::global::place_scans(edges, std::vector<std::optional<Pose3>>(4));
  ASSERT_TRUE(placed.T_world_scanner[3].has_value());
  EXPECT_LT(pose_error(truth[3], *placed.T_world_scanner[3]).translation_m, 1e-9);
}

/// Three known scans and one unknown, every pair right; the FIRST known pose is 1 m / 10 deg off.
/// The frame comes from the two known poses that agree (the group is placed from scan 1): scans 2
/// and 3 land on the truth, scan 0 is overruled and placed by its pairs, on the truth too. The
/// baseline (the first known pose as the frame) would put scan 3 1 m off. With only two known
/// poses, which disagree, there is no consensus: the first is the frame, nothing is overruled.
TEST(PairGraph, TheFrameIsTheOneMostKnownPosesAgreeOn) {
  std::vector<Pose3> truth = {Pose3::Identity(), test::station(2, 0, 0, 0.3), test::station(4, 1, 0, 0.8),
                              test::station(6, 1, 0.2, 1.5)};
  std::vector<pipeline::global::PairEdge> edges;
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t j = i + 1; j < 4; ++j) edges.push_back(edge(i, j, truth[i].inverse() * truth[j], i == 0 ? 0.9 : 0.8));
  const Pose3 wrong = test::station(1.0, 0, 0, 10 * kDeg) * truth[0];
  const auto placed = pipeline::global::place_scans(edges, {wrong, truth[1], truth[2], std::nullopt});
  ASSERT_EQ(placed.order.size(), 4u);
  EXPECT_EQ(placed.order.front(), 1u);
  for (std::size_t k = 0; k < 4; ++k) {
    ASSERT_TRUE(placed.T_world_scanner[k].has_value()) << k;
    EXPECT_LT(pose_error(truth[k], *placed.T_world_scanner[k]).translation_m, 1e-9) << k;
    EXPECT_EQ(placed.overruled[k], k == 0) << k;
  }
  EXPECT_NE(placed.why_overruled[0].find("1.00 m / 10.0 deg"), std::string::npos) << placed.why_overruled[0];
  const auto two = pipeline::global::place_scans(edges, {wrong, truth[1], std::nullopt, std::nullopt});
  EXPECT_EQ(two.order.front(), 0u);
  EXPECT_FALSE(two.overruled[1]);
  EXPECT_LT(pose_error(truth[1], *two.T_world_scanner[1]).translation_m, 1e-9);  // its stated pose, kept
  EXPECT_GT(pose_error(truth[3], *two.T_world_scanner[3]).translation_m, 0.9);    // the frame moved with scan 0
  // Stated to 0.5 m / 10 deg (rough poses), 1 m / 10 deg is within 3 sigma: nothing is overruled.
  pipeline::global::KnownPoseAgreement rough;
  rough.sigma_m.assign(4, 0.5);
  rough.sigma_rad.assign(4, 10 * kDeg);
  const auto loose = pipeline::global::place_scans(edges, {wrong, truth[1], truth[2], std::nullopt}, rough);
  for (std::size_t k = 0; k < 4; ++k) EXPECT_FALSE(loose.overruled[k]) << k;
}

}  // namespace
}  // namespace texgrid

namespace texgrid {
namespace {

/// Another place: a 6 x 5 x 2.6 m room with its own furniture.
formats::ColorCloud other_room() {
  std::mt19937_64 rng(17);
  formats::ColorCloud room;
  test::sample_box(room, {20, 0, 0}, {26, 5, 2.6F}, 0.05F, {200, 200, 190}, rng);
  test::sample_box(room, {21, 1, 0}, {23, 1.5F, 1.0F}, 0.05F, {90, 90, 90}, rng);
  test::sample_box(room, {24.5F, 3, 0}, {25.5F, 4, 2.0F}, 0.05F, {90, 90, 90}, rng);
  return room;
}

/// Two views of one place 0.4 m and 90 deg apart are nearer by Scan Context than views of another
/// place, the best shift is the yaw, and the shortlist pairs views of the same place only.
TEST(ScanContext, SamePlaceIsNearerAndTheShiftIsTheYaw) {
  const auto a_room = test::make_room(0.05F), b_room = other_room();
  const pipeline::global::ScanContextConfig config;
  std::vector<pipeline::global::ScanContext> contexts;
  const Pose3 stations[] = {test::station(3.0, 3.0, 1.2, 0.0), test::station(3.4, 3.0, 1.2, 90 * kDeg),
                            test::station(3.0, 3.4, 1.2, -60 * kDeg), test::station(22, 2.5, 1.2, 0.0),
                            test::station(22.4, 2.5, 1.2, 45 * kDeg), test::station(22, 2.9, 1.2, 170 * kDeg)};
  for (std::size_t k = 0; k < 6; ++k)
    contexts.push_back(pipeline::global::scan_context(
        test::view_from(k < 3 ? a_room : b_room, stations[k], 12.0, 0.005, k).points, config));
  int shift = -1;
  const double same = pipeline::global::scan_context_distance(contexts[0], contexts[1], &shift);
  const double other = pipeline::global::scan_context_distance(contexts[0], contexts[3]);
  EXPECT_LT(same, 0.5 * other) << same << " vs " << other;
  // Scan 1 turned 90 deg left: its sector c holds what scan 0 sees in sector c + 15 (6 deg each).
  EXPECT_NEAR(std::min(shift, 60 - shift), 15, 1) << shift;
  const auto pairs = pipeline::global::shortlist_pairs(contexts, 2);
  EXPECT_EQ(pairs.size(), 6u);
  for (const auto& [i, j] : pairs) EXPECT_EQ(i < 3, j < 3) << i << "-" << j;
}

/// More scans than all_pairs_up_to: the shortlist still finds the pairs that place every scan.
TEST(ScanContext, ShortlistedRegistrationPlacesEveryScan) {
  const auto room = test::make_room(0.05F);
  std::vector<pipeline::ScanInput> scans;
  std::vector<Pose3> truth;
  for (int k = 0; k < 6; ++k) {
    truth.push_back(test::station(2.0 + 1.2 * k, 2.5 + 0.4 * (k % 3), 1.2, 50.0 * k * kDeg));
    scans.push_back({"s" + std::to_string(k), test::view_from(room, truth.back(), 12.0, 0.005, 40 + k), Pose3::Identity()});
  }
  pipeline::global::UnposedConfig unposed;
  unposed.all_pairs_up_to = 2;
  unposed.shortlist_partners = 2;
  const auto report = pipeline::global::register_without_poses(scans, std::vector<std::optional<Pose3>>(6),
                                                               pipeline::RegistrationConfig{}, unposed);
  ASSERT_TRUE(report.ok()) << report.error().message;
  EXPECT_LE(report->candidates.size(), 12u);  // of 15
  const auto& r = report->registration;
  const Pose3 to_truth = truth[r.order.front()] * r.scans[r.order.front()].T_world_scanner.inverse();
  for (std::size_t k = 0; k < 6; ++k) {
    ASSERT_TRUE(r.scans[k].registered) << r.scans[k].id << ": " << r.scans[k].failure;
    EXPECT_LT(pose_error(truth[k], to_truth * r.scans[k].T_world_scanner).translation_m, 0.01) << k;
  }
}

}  // namespace
}  // namespace texgrid

namespace texgrid {
namespace {

/// Two views of the synthetic room from scanners tilted 12 and 8 deg: with their verticals known
/// (levelling) the upright search places them on the truth; the estimate is already near it.
TEST(Levelling, TiltedScansWithKnownVerticalsSearchUpright) {
  const auto room = test::make_room(0.05F);
  Pose3 A = tilted(3.0, 3.0, 1.2, 0.0, 12 * kDeg), B = tilted(6.0, 4.0, 1.0, 130 * kDeg, -8 * kDeg);
  std::vector<pipeline::ScanInput> scans = {{"a", test::view_from(room, A, 12.0, 0.005, 1), Pose3::Identity()},
                                            {"b", test::view_from(room, B, 12.0, 0.005, 2), Pose3::Identity()}};
  const std::vector<Eigen::Matrix3d> levelling = {pipeline::global::levelling_of(A), pipeline::global::levelling_of(B)};
  EXPECT_NEAR((levelling[0] * A.linear().transpose() * Eigen::Vector3d::UnitZ()).z(), 1.0, 1e-9);  // z up
  const auto report = pipeline::global::register_without_poses(scans, std::vector<std::optional<Pose3>>(2),
                                                               pipeline::RegistrationConfig{}, {}, {}, levelling);
  ASSERT_TRUE(report.ok()) << report.error().message;
  ASSERT_EQ(report->candidates.size(), 1u);
  const Pose3 truth = A.inverse() * B;
  const auto coarse = pose_error(truth, report->candidates[0].estimate.T_target_source);
  EXPECT_LT(coarse.rotation_rad, 3 * kDeg);
  EXPECT_LT(coarse.translation_m, 0.3);
  const auto& r = report->registration;
  ASSERT_TRUE(r.scans[1].registered) << r.scans[1].failure;
  const auto e = pose_error(truth, r.scans[0].T_world_scanner.inverse() * r.scans[1].T_world_scanner);
  EXPECT_LT(e.translation_m, 0.01);
  EXPECT_LT(e.rotation_rad, 0.1 * kDeg);
}

}  // namespace
}  // namespace texgrid
