// Registration without initial poses of the simulated lab (`texgrid simulate --preset small`): every
// pose unknown (identity), 6-DoF and upright, each scan within 1 cm / 0.1 deg of the truth,
// relative to the first scan (the frame registration anchors at), as from the simulator's guesses.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "pipeline/register/global/unposed_registration.hpp"
#include "tests/register_fixtures.hpp"
#include "tests/register_lab.hpp"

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

}  // namespace
}  // namespace texgrid
