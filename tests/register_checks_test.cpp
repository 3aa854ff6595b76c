// The figures that catch a slide, on synthetic data: degenerate directions of an information
// matrix, updates projected off them, a pose graph that down-weights the pair disagreeing with the
// rest, and the trust region's verdict through `register` (suspect, --strict).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <fstream>

#include "formats/cloud_io.hpp"
#include "formats/scan_set.hpp"
#include "pipeline/register/degeneracy.hpp"
#include "pipeline/register/registration.hpp"
#include "pipeline/register/robust_pose_graph.hpp"
#include "testing/register_fixtures.hpp"
#include "testing/temp_dir.hpp"
#include "testing/texgrid_cli.hpp"

namespace texgrid {
namespace {
namespace fs = std::filesystem;
using formats::Pose3;
using pipeline::detail::Matrix6d;
using pipeline::detail::Vector6d;
using testing::slurp;
using testing::TempDir;

/// Point-to-plane information sum J^T J of points with the given normals (right perturbation).
Matrix6d plane_information(const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& points_normals) {
  Matrix6d H = Matrix6d::Zero();
  for (const auto& [p, n] : points_normals) {
    Vector6d j;
    j.head<3>() = n;
    j.tail<3>() = p.cross(n);
    H += j * j.transpose();
  }
  return H;
}

TEST(Degeneracy, AFloorLeavesItsInPlaneShiftsAndYawFree) {
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> floor, box;
  for (int i = -5; i <= 5; ++i)
    for (int j = -5; j <= 5; ++j) {
      floor.push_back({{0.2 * i, 0.2 * j, -1.5}, Eigen::Vector3d::UnitZ()});
      box.push_back({{0.2 * i, 0.2 * j, -1.5}, Eigen::Vector3d::UnitZ()});
      box.push_back({{2.0, 0.2 * i, 0.2 * j}, -Eigen::Vector3d::UnitX()});
      box.push_back({{0.2 * i, 2.0, 0.2 * j}, -Eigen::Vector3d::UnitY()});
    }
  const auto a = pipeline::detail::analyze_degeneracy(plane_information(floor), {0.003, 2.0});
  EXPECT_EQ(a.degenerate, 3);  // x, y and yaw
  EXPECT_NE(pipeline::detail::describe_degenerate(a).find("translation along"), std::string::npos);
  // An update along x and along z: only z survives the projection.
  Vector6d d = Vector6d::Zero();
  d[0] = 0.3;
  d[2] = 0.1;
  const Vector6d kept = a.projector * d;
  EXPECT_NEAR(kept[0], 0.0, 1e-9);
  EXPECT_NEAR(kept[2], 0.1, 1e-9);
  // Three walls fix every direction: nothing degenerate, the update passes unchanged.
  const auto b = pipeline::detail::analyze_degeneracy(plane_information(box), {0.003, 2.0});
  EXPECT_EQ(b.degenerate, 0);
  EXPECT_TRUE((b.projector * d).isApprox(d, 1e-9));
  EXPECT_GT(b.smallest, 0.0);
  EXPECT_TRUE(pipeline::detail::describe_degenerate(b).empty());
}

/// A square loop of four stations, every pair measured exactly except one that is 0.6 m off.
TEST(RobustPoseGraph, ThePairThatDisagreesIsDownWeighted) {
  std::vector<Pose3> truth = {test::station(0, 0, 0, 0), test::station(4, 0, 0, 0.5), test::station(4, 4, 0, 1.0),
                              test::station(0, 4, 0, 1.5)};
  std::vector<pipeline::PoseGraphEdge> edges;
  const Matrix6d info = 1000.0 * Matrix6d::Identity();
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t j = i + 1; j < 4; ++j) edges.push_back({i, j, truth[i].inverse() * truth[j], info});
  const std::size_t wrong = 3;  // 1 -> 2
  ASSERT_EQ(edges[wrong].i, 1U);
  ASSERT_EQ(edges[wrong].j, 2U);
  edges[wrong].T_i_j = edges[wrong].T_i_j * test::station(0.6, 0.0, 0.0, 0.0);
  std::vector<Pose3> start = truth;
  for (std::size_t k = 1; k < 4; ++k) start[k] = truth[k] * test::station(0.05, -0.04, 0.0, 0.01);
  const std::vector<bool> fixed = {true, false, false, false};
  const auto plain = pipeline::optimize_pose_graph(start, edges, fixed, 30);
  pipeline::RobustGraphConfig config;
  config.scale_m = 0.1;
  const auto robust = pipeline::optimize_robust_pose_graph(start, edges, fixed, 30, config);
  double plain_worst = 0.0, robust_worst = 0.0;
  for (std::size_t k = 0; k < 4; ++k) {
    plain_worst = std::max(plain_worst, test::pose_error(truth[k], plain.poses[k]).translation_m);
    robust_worst = std::max(robust_worst, test::pose_error(truth[k], robust.graph.poses[k]).translation_m);
  }
  EXPECT_GT(plain_worst, 0.1);  // least squares spreads the wrong pair over the loop
  EXPECT_LT(robust_worst, 0.01);
  for (std::size_t e = 0; e < edges.size(); ++e) {
    if (e == wrong) {
      EXPECT_LT(robust.weights[e], 0.05);
      EXPECT_NEAR(robust.disagreement_m[e], 0.6, 0.02);
    } else {
      EXPECT_GT(robust.weights[e], 0.9) << e;
    }
  }
}

/// Two stations of the synthetic room, the second started 0.45 m off with a stated 1 cm: a move
/// of 45 sigma. The fit it gains is evidence enough by default; demanding more than any fit can
/// gain, the move is refused: the scan keeps its initial pose (the pose graph too) and is suspect.
TEST(TrustRegion, AMoveWithoutOverwhelmingEvidenceIsRefused) {
  const auto room = test::make_room(0.07F);
  const Pose3 A = test::station(3, 3, 1.2, 0), B = test::station(4, 3.4, 1.2, 0.3);
  const Pose3 start = B * test::station(0.4, 0.2, 0.0, 0.0);
  std::vector<pipeline::ScanInput> scans = {{"a", test::view_from(room, A, 6.0, 0.002, 1), A},
                                            {"b", test::view_from(room, B, 6.0, 0.002, 2), start, 0.01, 0.01}};
  pipeline::RegistrationConfig config;
  config.preprocess.voxel_m = config.map_voxel_m = 0.1;
  config.pair.levels_m = {0.4, 0.2, 0.1};
  const auto accepted = pipeline::register_scans(scans, config);
  ASSERT_TRUE(accepted.ok()) << accepted.error().message;
  EXPECT_FALSE(accepted->scans[1].refused);
  EXPECT_LT(test::pose_error(B, accepted->scans[1].T_world_scanner).translation_m, 0.01);
  EXPECT_GT(accepted->scans[1].move_sigmas, 40.0);
  EXPECT_TRUE(accepted->scans[1].suspect);  // beyond 3 sigma, if accepted
  config.trust_evidence = 1.01;              // more than a fitness can gain
  const auto refused = pipeline::register_scans(scans, config);
  ASSERT_TRUE(refused.ok()) << refused.error().message;
  const auto& b = refused->scans[1];
  EXPECT_TRUE(b.refused);
  EXPECT_TRUE(b.suspect);
  EXPECT_NE(b.suspect_reason.find("without overwhelming evidence"), std::string::npos) << b.suspect_reason;
  EXPECT_LT(test::pose_error(start, b.T_world_scanner).translation_m, 1e-9);
  EXPECT_LT(b.move_sigmas, 1e-6);
  // Off: the same move, neither refused nor judged against a trust region.
  config.trust_sigmas = 0.0;
  const auto off = pipeline::register_scans(scans, config);
  ASSERT_TRUE(off.ok());
  EXPECT_FALSE(off->scans[1].refused);
  EXPECT_LT(test::pose_error(B, off->scans[1].T_world_scanner).translation_m, 0.01);
}

/// Exit code of `texgrid ARGS`, its stdout in DIR/out.txt and stderr in DIR/err.txt.
int run(const std::string& args, const fs::path& dir) { return testing::run_texgrid(args, dir / "out.txt", dir / "err.txt"); }

/// Two stations of the synthetic room, the second 0.2 m off. Stated 0.5 m, that is well within the
/// trust region; stated 5 mm, the same correct move is 40 sigma: suspect, and --strict exits 3.
TEST(RegisterCommand, AMoveFarBeyondTheStatedUncertaintyIsSuspect) {
  const TempDir dir("register_checks_cli");
  const auto room = test::make_room(0.06F);
  const std::vector<Pose3> truth = {test::station(3, 3, 1.2, 0), test::station(4, 3.4, 1.2, 0.3)};
  formats::ScanSet set;
  fs::create_directories(dir.path() / "scans");
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const auto file = fs::path("scans") / ("s" + std::to_string(k) + ".ply");
    ASSERT_TRUE(formats::write_cloud(dir.path() / file, test::view_from(room, truth[k], 6.0, 0.002, k)).ok());
    set.scans.push_back({"s" + std::to_string(k), file, k == 0 ? truth[k] : truth[k] * test::station(0.2, 0, 0, 0)});
  }
  ASSERT_TRUE(formats::write_scan_set(dir.path() / "loose.yaml", set).ok());
  set.scans[1].sigma_m = 0.005;
  set.scans[1].sigma_deg = 0.5;
  ASSERT_TRUE(formats::write_scan_set(dir.path() / "tight.yaml", set).ok());
  const auto reg = [&](const std::string& in, const std::string& out, const std::string& extra) {
    return run("-q register '" + (dir.path() / in).string() + "' -o '" + (dir.path() / out).string() + "' --voxel 0.1" +
                   extra,
               dir.path());
  };
  ASSERT_EQ(reg("loose.yaml", "loose_out.yaml", " --strict"), 0) << slurp(dir.path() / "err.txt");
  auto loose = formats::read_scan_set(dir.path() / "loose_out.yaml");
  ASSERT_TRUE(loose.ok()) << loose.error().message;
  ASSERT_TRUE(loose->registration);
  const auto& moved = loose->registration->scans[1];
  EXPECT_FALSE(moved.suspect) << moved.suspect_reason;
  EXPECT_NEAR(moved.moved_m, 0.2, 0.02);
  EXPECT_NEAR(moved.move_sigmas, 0.4, 0.05);  // 0.2 m of the default 0.5 m
  EXPECT_EQ(moved.degenerate_directions, 0);
  EXPECT_GT(moved.eigenvalue_ratio, 0.0);
  EXPECT_LT(test::pose_error(truth[1], loose->scans[1].T_world_scanner).translation_m, 0.02);

  EXPECT_EQ(reg("tight.yaml", "tight_lenient.yaml", ""), 0) << slurp(dir.path() / "err.txt");
  auto tight = formats::read_scan_set(dir.path() / "tight_lenient.yaml");
  ASSERT_TRUE(tight.ok()) << tight.error().message;
  ASSERT_TRUE(tight->registration);
  EXPECT_TRUE(tight->registration->scans[1].suspect);
  EXPECT_NE(tight->registration->scans[1].suspect_reason.find("sigma"), std::string::npos);
  EXPECT_EQ(tight->scans[1].sigma_m, 0.005);  // kept for the next run
  EXPECT_EQ(reg("tight.yaml", "tight_strict.yaml", " --strict"), 3);
  EXPECT_NE(slurp(dir.path() / "err.txt").find("s1"), std::string::npos) << slurp(dir.path() / "err.txt");
  EXPECT_TRUE(fs::exists(dir.path() / "tight_strict.yaml"));  // written, flags included
}

TEST(ScanSetSigma, ReadWrittenAndBadValuesNamed) {
  const TempDir dir("register_checks_sigma");
  std::ofstream(dir / "a.ply") << "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                                  "property float z\nend_header\n0 0 0\n";
  const auto write = [&](const std::string& extra) {
    std::ofstream(dir / "s.yaml") << "scans:\n  - id: a\n    file: a.ply\n"
                                     "    pose: {translation: [0, 0, 0], rotation: [1, 0, 0, 0]}\n" << extra;
    return formats::read_scan_set(dir / "s.yaml");
  };
  auto good = write("    sigma_m: 0.1\n    sigma_deg: 2\n");
  ASSERT_TRUE(good.ok()) << good.error().message;
  EXPECT_EQ(good->scans[0].sigma_m, 0.1);
  EXPECT_EQ(good->scans[0].sigma_deg, 2.0);
  auto none = write("");
  ASSERT_TRUE(none.ok());
  EXPECT_FALSE(none->scans[0].sigma_m.has_value());
  for (const std::string bad : {"    sigma_m: -0.1\n", "    sigma_deg: x\n", "    sigma_m: 0\n"}) {
    auto r = write(bad);
    ASSERT_FALSE(r.ok()) << bad;
    EXPECT_NE(r.error().message.find("line 5"), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find("sigma_"), std::string::npos) << r.error().message;
  }
}

}  // namespace
}  // namespace texgrid
