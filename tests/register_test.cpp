// Registration on synthetic rooms: known transforms recovered, loops closed, targets exact,
// bad scans failing clearly.
#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/register/pose_graph.hpp"
#include "pipeline/register/registration.hpp"
#include "pipeline/register/target_align.hpp"
#include "testing/register_fixtures.hpp"

namespace texgrid {
namespace {

using formats::Pose3;
using pipeline::RegistrationMethod;
using test::pose_error;
using test::station;

constexpr double kDeg = M_PI / 180.0;

const formats::ColorCloud& room() {
  static const formats::ColorCloud r = test::make_room(0.07F);
  return r;
}

/// The default levels (0.4 -> 0.1 -> 0.05 m) cost seconds per pair on two cores; the tests run
/// the same stages on 0.1 m voxels.
pipeline::RegistrationConfig fast_config() {
  pipeline::RegistrationConfig config;
  config.preprocess.voxel_m = config.map_voxel_m = 0.1;
  config.pair.levels_m = {0.4, 0.2, 0.1};
  return config;
}

formats::ColorCloud preprocessed(const formats::ColorCloud& c) {
  auto r = pipeline::preprocess_scan(c, fast_config().preprocess, "test");
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return r.ok() ? *r : formats::ColorCloud{};
}

/// Truth composed with an error of (dx, dy) metres and dyaw radians.
Pose3 perturbed(const Pose3& truth, double dx, double dy, double dyaw) {
  return truth * station(dx, dy, 0.0, dyaw);
}

struct ViewPair {
  formats::ColorCloud target, source;
  Pose3 truth;  ///< T_target_source
};

/// Two preprocessed views of the room from stations 0.9 m and 20 degrees apart.
const ViewPair& overlapping_pair() {
  static const ViewPair pair = [] {
    const Pose3 A = station(3.0, 3.0, 1.2, 0.3), B = station(3.8, 3.4, 1.3, 0.65);
    return ViewPair{preprocessed(test::view_from(room(), A, 8.0, 0.002, 1)),
                    preprocessed(test::view_from(room(), B, 8.0, 0.002, 2)), A.inverse() * B};
  }();
  return pair;
}

class PairTest : public ::testing::TestWithParam<RegistrationMethod> {};

TEST_P(PairTest, RecoversRotationAndTranslationFromHalfMetreTenDegreeError) {
  const auto& [a, b, truth] = overlapping_pair();
  pipeline::PairConfig config = fast_config().pair;
  config.method = GetParam();
  for (const double sign : {1.0, -1.0}) {
    const auto r = pipeline::align_pair(a, b, perturbed(truth, 0.5 * sign, -0.3 * sign, 10.0 * kDeg * sign), config);
    ASSERT_TRUE(r.ok()) << r.failure;
    const auto e = pose_error(truth, r.T_target_source);
    EXPECT_LT(e.translation_m, 0.02) << "sign " << sign;
    EXPECT_LT(e.rotation_rad, 0.3 * kDeg) << "sign " << sign;
    EXPECT_GT(r.fitness, 0.8);
    EXPECT_GT(r.iterations, 0);
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, PairTest,
                         ::testing::Values(RegistrationMethod::kGicp, RegistrationMethod::kNdt, RegistrationMethod::kIcp),
                         [](const auto& test_info) { return std::string(pipeline::registration_method_name(test_info.param)); });

TEST(Register, PartialOverlapPairIsRecovered) {
  const Pose3 A = station(2.5, 3.5, 1.2, 0.0), B = station(6.5, 3.0, 1.2, -0.4);
  const auto a = preprocessed(test::view_from(room(), A, 4.5, 0.002, 3));
  const auto b = preprocessed(test::view_from(room(), B, 4.5, 0.002, 4));
  const Pose3 truth = A.inverse() * B;
  const double overlap = pipeline::estimate_overlap(a, b, truth, 0.1);
  EXPECT_GT(overlap, 0.2);
  EXPECT_LT(overlap, 0.8);
  pipeline::PairConfig config = fast_config().pair;
  config.min_fitness = 0.2;
  const auto r = pipeline::align_pair(a, b, perturbed(truth, -0.4, 0.3, -8.0 * kDeg), config);
  ASSERT_TRUE(r.ok()) << r.failure;
  const auto e = pose_error(truth, r.T_target_source);
  EXPECT_LT(e.translation_m, 0.02);
  EXPECT_LT(e.rotation_rad, 0.3 * kDeg);
  EXPECT_NEAR(r.overlap, overlap, 0.15);
}

TEST(Register, ThinnedSourceRecoversThePairAndEstimatesItsFigures) {
  const auto& [a, b, truth] = overlapping_pair();
  pipeline::PairConfig all = fast_config().pair;
  all.max_source_points = 0;
  pipeline::PairConfig thinned = all;
  thinned.max_source_points = b.size() / 8;  // every 8th point of the finest level, more of the coarser
  ASSERT_GT(thinned.max_source_points, 100U);
  const Pose3 guess = perturbed(truth, 0.4, -0.3, 8.0 * kDeg);
  const auto full = pipeline::align_pair(a, b, guess, all);
  const auto thin = pipeline::align_pair(a, b, guess, thinned);
  ASSERT_TRUE(full.ok() && thin.ok()) << full.failure << thin.failure;
  EXPECT_LT(pose_error(truth, thin.T_target_source).translation_m, 0.02);
  EXPECT_LT(pose_error(truth, thin.T_target_source).rotation_rad, 0.3 * kDeg);
  // The figures come from the sample: estimates of the whole cloud's, counting fewer inliers.
  EXPECT_NEAR(thin.fitness, full.fitness, 0.03);
  EXPECT_NEAR(thin.overlap, full.overlap, 0.03);
  EXPECT_LT(thin.inliers, full.inliers / 4);
}

TEST(PoseGraph, ExactEdgesRecoverALoopFromPerturbedPoses) {
  std::vector<Pose3> truth = {station(0, 0, 0, 0), station(2, 0, 0.1, 0.5), station(2, 2, 0, 1.6),
                              station(0, 2, -0.1, 2.8), station(-1, 1, 0, -2.0)};
  std::vector<pipeline::PoseGraphEdge> edges;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const std::size_t j = (i + 1) % truth.size();  // a loop: the last edge closes it
    edges.push_back({i, j, truth[i].inverse() * truth[j], Eigen::Matrix<double, 6, 6>::Identity()});
  }
  std::vector<Pose3> initial = truth;
  for (std::size_t k = 1; k < initial.size(); ++k) initial[k] = perturbed(truth[k], 0.2 * k, -0.1, 0.05 * k);
  const auto result = pipeline::optimize_pose_graph(initial, edges, {}, 30);
  ASSERT_EQ(result.poses.size(), truth.size());
  EXPECT_LT(result.final_cost, 1e-12);
  for (std::size_t k = 0; k < truth.size(); ++k) {
    EXPECT_LT(pose_error(truth[k], result.poses[k]).translation_m, 1e-6) << k;
    EXPECT_LT(pose_error(truth[k], result.poses[k]).rotation_rad, 1e-6) << k;
  }
}

/// Six stations around the pillars: each sees its neighbours, and the last sees the first.
std::vector<Pose3> ring_of_stations() {
  std::vector<Pose3> out;
  for (int k = 0; k < 6; ++k) {
    const double a = 2.0 * M_PI * k / 6.0;
    out.push_back(station(5.0 + 3.0 * std::cos(a), 3.5 + 2.2 * std::sin(a), 1.2 + 0.05 * (k % 2), a + 0.3 * k));
  }
  return out;
}

TEST(Register, LoopOfStationsCloses) {
  const auto truth = ring_of_stations();
  std::vector<pipeline::ScanInput> scans;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> shift(-0.3, 0.3), turn(-6.0 * kDeg, 6.0 * kDeg);
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const Pose3 initial = k == 0 ? truth[0] : perturbed(truth[k], shift(rng), shift(rng), turn(rng));
    scans.push_back({"s" + std::to_string(k), test::view_from(room(), truth[k], 4.5, 0.002, 20 + k), initial});
  }
  pipeline::RegistrationConfig config = fast_config();
  config.pair.min_fitness = 0.2;
  const auto report = pipeline::register_scans(scans, config);
  ASSERT_TRUE(report.ok()) << report.error().message;
  ASSERT_EQ(report->scans.size(), truth.size());
  std::size_t graph_edges = 0;
  for (const auto& p : report->pairs) graph_edges += p.used_in_graph ? 1 : 0;
  EXPECT_GE(graph_edges, truth.size());  // more edges than a tree: a loop
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const auto& s = report->scans[k];
    ASSERT_TRUE(s.registered) << s.id << ": " << s.failure;
    const auto e = pose_error(truth[k], s.T_world_scanner);
    EXPECT_LT(e.translation_m, 0.02) << s.id;
    EXPECT_LT(e.rotation_rad, 0.3 * kDeg) << s.id;
    EXPECT_GT(s.final_fitness, 0.5) << s.id;
  }
  const auto block = pipeline::to_registration_block(*report);
  EXPECT_EQ(block.method, "gicp");
  EXPECT_EQ(block.scans.size(), truth.size());
  EXPECT_EQ(block.pairs.size(), report->pairs.size());
}

/// The room seen from a station, with the one face of a 0.15 m partition (y = 3.45 or 3.6 m, x 2-8 m,
/// 2.2 m high) that faces it: each side of a thin wall is seen only from that side, as the simulated
/// lab's partition is.
formats::ColorCloud seen_with_partition(const Pose3& T_world_scanner, float face_y, std::uint64_t seed) {
  formats::ColorCloud face;
  for (float x = 2.0F; x <= 8.0F; x += 0.07F)
    for (float z = 0.0F; z <= 2.2F; z += 0.07F) {
      face.points.emplace_back(x, face_y, z);
      face.colors.push_back({150, 150, 150});
    }
  auto view = test::view_from(room(), T_world_scanner, 8.0, 0.002, seed);
  const auto part = test::view_from(face, T_world_scanner, 8.0, 0.002, seed + 1);
  view.points.insert(view.points.end(), part.points.begin(), part.points.end());
  view.colors.insert(view.colors.end(), part.colors.begin(), part.colors.end());
  return view;
}

TEST(Register, ThinWallSeenFromBothSidesDoesNotPullTheScans) {
  const Pose3 A = station(5.0, 1.5, 1.2, 0.2), B = station(5.0, 5.5, 1.3, -0.3);
  const std::vector<pipeline::ScanInput> scans = {{"south", seen_with_partition(A, 3.45F, 31), A},
                                                  {"north", seen_with_partition(B, 3.6F, 33), perturbed(B, 0.1, -0.1, 2.0 * kDeg)}};
  double error_m[2] = {0.0, 0.0};
  for (const bool facing : {true, false}) {
    pipeline::RegistrationConfig config = fast_config();
    config.pair.match_facing = facing;
    if (!facing) config.pair.robust_factor = 0.0;  // the robust kernel alone takes most of the pull away (to 2.8 mm)
    const auto report = pipeline::register_scans(scans, config);
    ASSERT_TRUE(report.ok()) << report.error().message;
    error_m[facing ? 0 : 1] = pose_error(B, report->scans[1].T_world_scanner).translation_m;
  }
  EXPECT_LT(error_m[0], 0.002);
  // Matched face to face, the partition pulls the north scan towards the south face (2.3 cm).
  EXPECT_GT(error_m[1], 0.01) << error_m[0] << " m with the facing check, " << error_m[1] << " without";
}

TEST(Register, ScanWithoutOverlapFailsNamingIt) {
  const Pose3 A = station(3, 3, 1.2, 0), B = station(4, 3.5, 1.2, 0.2);
  formats::ColorCloud far = test::view_from(room(), A, 6.0, 0.002, 5);
  std::vector<pipeline::ScanInput> scans = {{"a", test::view_from(room(), A, 6.0, 0.002, 6), A},
                                            {"b", test::view_from(room(), B, 6.0, 0.002, 7), B},
                                            {"lost", far, station(60, 40, 1.2, 0)}};
  auto report = pipeline::register_scans(scans, fast_config());
  ASSERT_FALSE(report.ok());
  EXPECT_EQ(report.error().code, ErrorCode::kStageFailed);
  EXPECT_NE(report.error().message.find("scan lost"), std::string::npos) << report.error().message;
  EXPECT_NE(report.error().message.find("overlap"), std::string::npos) << report.error().message;

  pipeline::RegistrationConfig partial = fast_config();
  partial.allow_partial = true;
  report = pipeline::register_scans(scans, partial);
  ASSERT_TRUE(report.ok()) << report.error().message;
  EXPECT_TRUE(report->scans[0].registered);
  EXPECT_TRUE(report->scans[1].registered);
  EXPECT_FALSE(report->scans[2].registered);
  EXPECT_EQ(pipeline::to_registration_block(*report).scans.size(), 2U);
}

TEST(Register, NanLadenAndEmptyScansFailClearly) {
  const Pose3 A = station(3, 3, 1.2, 0);
  formats::ColorCloud nans = test::view_from(room(), A, 6.0, 0.002, 8);
  for (std::size_t i = 0; i < nans.size(); ++i)
    if (i % 5000 != 0) nans.points[i].x() = std::numeric_limits<float>::quiet_NaN();
  const auto pre = pipeline::preprocess_scan(nans, {}, "nan_scan");
  ASSERT_FALSE(pre.ok());
  EXPECT_NE(pre.error().message.find("nan_scan"), std::string::npos);
  EXPECT_NE(pre.error().message.find("finite"), std::string::npos) << pre.error().message;

  std::vector<pipeline::ScanInput> scans = {{"a", test::view_from(room(), A, 6.0, 0.002, 9), A},
                                            {"empty", {}, A}};
  const auto report = pipeline::register_scans(scans, fast_config());
  ASSERT_FALSE(report.ok());
  EXPECT_NE(report.error().message.find("scan empty: empty scan"), std::string::npos) << report.error().message;
  EXPECT_FALSE(pipeline::register_scans({}, {}).ok());
}

TEST(Targets, NoiseFreeTargetsAlignExactly) {
  const std::vector<Pose3> truth = {station(1, 1, 1.2, 0.1), station(4, 2, 1.1, 1.3), station(7, 5, 1.3, -2.2)};
  const std::vector<Eigen::Vector3d> world = {{0, 0, 1}, {10, 0, 2}, {10, 7, 1.5}, {0, 7, 2.5}, {5, 3.5, 0.2}};
  const std::vector<std::vector<int>> seen = {{0, 1, 3, 4}, {0, 1, 2, 4}, {1, 2, 3}};  // scan 2 shares 3 with the rest
  std::vector<pipeline::ScanTargets> targets(truth.size());
  for (std::size_t k = 0; k < truth.size(); ++k)
    for (const int t : seen[k]) targets[k]["T" + std::to_string(t)] = truth[k].inverse() * world[t];
  std::vector<Pose3> initial = {truth[0], station(0, 0, 0, 0), station(3, 3, 0, 0)};
  const auto aligned = pipeline::align_by_targets(targets, initial);
  for (std::size_t k = 0; k < truth.size(); ++k) {
    ASSERT_TRUE(aligned.aligned[k]) << k;
    EXPECT_LT(pose_error(truth[k], aligned.T_world_scanner[k]).translation_m, 1e-9) << k;
    EXPECT_LT(pose_error(truth[k], aligned.T_world_scanner[k]).rotation_rad, 1e-9) << k;
    EXPECT_LT(aligned.rmse_m[k], 1e-9);
  }
  EXPECT_EQ(aligned.shared_targets[2], 3);

  // Two shared targets are not enough: the scan keeps its initial pose and is reported unaligned.
  targets[2].erase("T3");
  const auto short_of_targets = pipeline::align_by_targets(targets, initial);
  EXPECT_FALSE(short_of_targets.aligned[2]);
  EXPECT_LT(pose_error(initial[2], short_of_targets.T_world_scanner[2]).translation_m, 1e-12);
}

/// Three scans of known pose share the targets; the FIRST known pose is 1 m / 10 deg off. The
/// anchor is the scan whose pose the targets carry to the most other known poses (scan 1, not 0),
/// so the frame is the right poses' and scan 0 is fitted onto the truth; from scan 0 (the baseline
/// rule: the first known scan with targets) every other scan would be 1 m off.
TEST(Targets, TheAnchorIsTheKnownPoseTheOthersAgreeWith) {
  const std::vector<Pose3> truth = {station(1, 1, 1.2, 0.1), station(4, 2, 1.1, 1.3), station(7, 5, 1.3, -2.2)};
  const std::vector<Eigen::Vector3d> world = {{0, 0, 1}, {10, 0, 2}, {10, 7, 1.5}, {0, 7, 2.5}, {5, 3.5, 0.2}};
  std::vector<pipeline::ScanTargets> targets(truth.size());
  for (std::size_t k = 0; k < truth.size(); ++k)
    for (std::size_t t = 0; t < world.size(); ++t) targets[k]["T" + std::to_string(t)] = truth[k].inverse() * world[t];
  std::vector<Pose3> initial = truth;
  initial[0] = station(1.0, 0, 0, 10 * M_PI / 180.0) * truth[0];
  const auto anchor = pipeline::consensus_target_anchor(targets, initial, {0, 1, 2});
  EXPECT_EQ(anchor, 1u);
  const auto aligned = pipeline::align_by_targets(targets, initial, anchor);
  for (std::size_t k = 0; k < truth.size(); ++k) EXPECT_LT(pose_error(truth[k], aligned.T_world_scanner[k]).translation_m, 1e-9) << k;
  const auto baseline = pipeline::align_by_targets(targets, initial, 0);
  EXPECT_GT(pose_error(truth[2], baseline.T_world_scanner[2]).translation_m, 0.9);
  // All poses right: the first stays the anchor.
  EXPECT_EQ(pipeline::consensus_target_anchor(targets, truth, {0, 1, 2}), 0u);
}

}  // namespace
}  // namespace texgrid
