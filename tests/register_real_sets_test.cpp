// Registration from perturbed published poses on the small real sets (SUN3D study room frames
// 0-2, MRPT's four Kinect views; tests/register_real_sets.hpp), from 5 cm / 3 deg and 15 cm /
// 8 deg (seeded). Each scan must end within the distance to its published pose that Open3D's
// coarse-to-fine point-to-plane ICP reaches from the same start (bench/register_bench, one run:
// docs/experiments.md), and no farther from it than it started, beyond the published pose's own
// offset from the geometric optimum (the same registration started from the published poses),
// unless it is flagged suspect. Skips when ../shared/data is absent.
#include <gtest/gtest.h>

#include <iostream>
#include <map>
#include <string>

#include "pipeline/register/registration.hpp"
#include "testing/register_fixtures.hpp"
#include "testing/register_real_sets.hpp"

namespace texgrid {
namespace {

constexpr double kDeg = M_PI / 180.0;
/// [m] How far an unflagged scan may end beyond start + its published pose's own offset: what the
/// two optima (from the published and from the perturbed poses) may differ by on a planar scene.
constexpr double kSlackM = 0.01;

void expect_within_open3d(const test::RealSet& set, const std::map<std::string, double>& open3d_m) {
  const auto config = test::real_set_config(set.voxel_m, set.levels_m, set.overlap_radius_m);
  auto published = set.scans;
  for (std::size_t k = 0; k < published.size(); ++k) published[k].T_world_scanner = set.published[k];
  const auto optimum = pipeline::register_scans(published, config);
  const auto report = pipeline::register_scans(set.scans, config);
  ASSERT_TRUE(optimum.ok()) << optimum.error().message;
  ASSERT_TRUE(report.ok()) << report.error().message;
  for (std::size_t k = 1; k < set.scans.size(); ++k) {
    const auto& s = report->scans[k];
    ASSERT_TRUE(s.registered) << s.id << ": " << s.failure;
    const double start = test::pose_error(set.published[k], set.scans[k].T_world_scanner).translation_m;
    const double end = test::pose_error(set.published[k], s.T_world_scanner).translation_m;
    const double offset = test::pose_error(set.published[k], optimum->scans[k].T_world_scanner).translation_m;
    std::cout << s.id << ": start " << 100 * start << " cm, end " << 100 * end << " cm (Open3D "
              << 100 * open3d_m.at(s.id) << " cm), published pose " << 100 * offset << " cm from the optimum"
              << (s.suspect ? ", SUSPECT: " + s.suspect_reason : "") << "\n";
    EXPECT_LE(end, open3d_m.at(s.id)) << s.id;
    if (!s.suspect) {
      EXPECT_LT(end, start + offset + kSlackM) << s.id << " ended farther than it started, unflagged";
    }
  }
}

/// Open3D's distances from the same starts (both starts reach the same poses to 0.1 mm).
const std::map<std::string, double> kSun3dOpen3dM = {{"frame-000001", 0.0279}, {"frame-000002", 0.0550}};
/// Open3D diverges on these views from either start (1.5-1.9 m / 50-90 deg): the bound is its figure.
const std::map<std::string, double> kMrptOpen3dM = {{"view1", 1.59}, {"view2", 1.56}, {"view3", 1.53}};

TEST(RegisterRealSets, Sun3dFromFiveCentimetresThreeDegrees) {
  const auto set = test::sun3d_frames(0.05, 3.0 * kDeg);
  if (set.scans.empty()) GTEST_SKIP() << "SUN3D frames absent";
  expect_within_open3d(set, kSun3dOpen3dM);
}

TEST(RegisterRealSets, Sun3dFromFifteenCentimetresEightDegrees) {
  const auto set = test::sun3d_frames(0.15, 8.0 * kDeg);
  if (set.scans.empty()) GTEST_SKIP() << "SUN3D frames absent";
  expect_within_open3d(set, kSun3dOpen3dM);
}

TEST(RegisterRealSets, MrptViewsFromFiveCentimetresThreeDegrees) {
  const auto set = test::mrpt_views(0.05, 3.0 * kDeg);
  if (set.scans.empty()) GTEST_SKIP() << "MRPT views absent";
  expect_within_open3d(set, kMrptOpen3dM);
}

TEST(RegisterRealSets, MrptViewsFromFifteenCentimetresEightDegrees) {
  const auto set = test::mrpt_views(0.15, 8.0 * kDeg);
  if (set.scans.empty()) GTEST_SKIP() << "MRPT views absent";
  expect_within_open3d(set, kMrptOpen3dM);
}

}  // namespace
}  // namespace texgrid
