// Registration without initial poses of the simulated lab (`texgrid simulate --preset small`): every
// pose unknown (identity), 6-DoF and upright, each scan within 1 cm / 0.1 deg of the truth,
// relative to the first scan (the frame registration anchors at), as from the simulator's guesses.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "pipeline/register/global/unposed_registration.hpp"
#include "testing/register_fixtures.hpp"
#include "testing/register_lab.hpp"

namespace texgrid {
namespace {

constexpr double kDeg = M_PI / 180.0;

TEST(RegisterGlobalLab, SmallPresetWithEveryPoseUnknown) {
  const test::Lab lab = test::simulated_lab("small", {}, 1);
  ASSERT_EQ(lab.scans.size(), 3U);
  auto scans = lab.scans;
  for (auto& s : scans) s.T_world_scanner = formats::Pose3::Identity();
  for (const bool upright : {false, true}) {
    pipeline::global::UnposedConfig unposed;
    unposed.features.upright = upright;
    const auto report = pipeline::global::register_without_poses(
        scans, std::vector<std::optional<formats::Pose3>>(scans.size()), pipeline::RegistrationConfig{}, unposed);
    ASSERT_TRUE(report.ok()) << report.error().message;
    const auto& r = report->registration;
    ASSERT_EQ(r.order.front(), 0U);
    const formats::Pose3 to_truth = lab.truth[0] * r.scans[0].T_world_scanner.inverse();
    for (std::size_t k = 0; k < scans.size(); ++k) {
      ASSERT_TRUE(r.scans[k].registered) << r.scans[k].id << ": " << r.scans[k].failure;
      const auto e = test::pose_error(lab.truth[k], to_truth * r.scans[k].T_world_scanner);
      std::cout << (upright ? "upright " : "6-DoF ") << r.scans[k].id << ": " << e.translation_m * 100 << " cm, "
                << e.rotation_rad / kDeg << " deg\n";
      EXPECT_LT(e.translation_m, 0.01) << r.scans[k].id;
      EXPECT_LT(e.rotation_rad, 0.1 * kDeg) << r.scans[k].id;
      if (k > 0) {  // identity, the baseline, is far off
        EXPECT_GT(test::pose_error(lab.truth[k], to_truth).translation_m, 0.5);
      }
    }
  }
}

/// A mixed set: scan 0 at its true pose, scan 2 at the simulator's rough guess (a prior), scan 1
/// unknown. Every scan lands within 1 cm / 0.1 deg of the truth in the known poses' world frame.
TEST(RegisterGlobalLab, SmallPresetWithSomePosesKnown) {
  const test::Lab lab = test::simulated_lab("small", {}, 1);
  ASSERT_EQ(lab.scans.size(), 3U);
  EXPECT_GT(test::pose_error(lab.truth[2], lab.scans[2].T_world_scanner).translation_m, 0.05);  // rough
  std::vector<std::optional<formats::Pose3>> known = {lab.scans[0].T_world_scanner, std::nullopt,
                                                      lab.scans[2].T_world_scanner};
  auto scans = lab.scans;
  scans[1].T_world_scanner = formats::Pose3::Identity();
  const auto report =
      pipeline::global::register_without_poses(scans, known, pipeline::RegistrationConfig{}, {});
  ASSERT_TRUE(report.ok()) << report.error().message;
  const auto& r = report->registration;
  for (std::size_t k = 0; k < scans.size(); ++k) {
    ASSERT_TRUE(r.scans[k].registered) << r.scans[k].id << ": " << r.scans[k].failure;
    const auto e = test::pose_error(lab.truth[k], r.scans[k].T_world_scanner);
    EXPECT_LT(e.translation_m, 0.01) << r.scans[k].id;
    EXPECT_LT(e.rotation_rad, 0.1 * kDeg) << r.scans[k].id;
  }
}

}  // namespace
}  // namespace texgrid
