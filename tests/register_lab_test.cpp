// Registration of the simulated lab (`texgrid simulate --preset small`: three stations at 0.6 deg)
// with the default stage settings: every scan within 1 cm and 0.1 deg of ground truth (the issue
// asks 2 cm / 0.3 deg here, 1 cm / 0.1 deg on the full preset; measured 0.13 cm / 0.02 deg), from
// the simulator's hand-placement errors and from +-0.5 m / +-10 deg yaw ones.
#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/register/registration.hpp"
#include "testing/register_fixtures.hpp"
#include "testing/register_lab.hpp"

namespace texgrid {
namespace {

constexpr double kDeg = M_PI / 180.0;

const test::Lab& small_lab() {
  static const test::Lab lab = test::simulated_lab("small", {}, 1);
  return lab;
}

void expect_within(const test::Lab& lab, const std::vector<pipeline::ScanInput>& scans, double max_m, double max_rad) {
  const auto report = pipeline::register_scans(scans, pipeline::RegistrationConfig{});
  ASSERT_TRUE(report.ok()) << report.error().message;
  for (std::size_t k = 0; k < scans.size(); ++k) {
    const auto& s = report->scans[k];
    ASSERT_TRUE(s.registered) << s.id << ": " << s.failure;
    const auto e = test::pose_error(lab.truth[k], s.T_world_scanner);
    EXPECT_LT(e.translation_m, max_m) << s.id;
    EXPECT_LT(e.rotation_rad, max_rad) << s.id;
    EXPECT_GT(s.final_fitness, 0.5) << s.id;
  }
}

TEST(RegisterLab, SmallPresetFromTheSimulatorsPerturbedPoses) {
  const auto& lab = small_lab();
  ASSERT_EQ(lab.scans.size(), 3U);
  for (std::size_t k = 1; k < lab.scans.size(); ++k)  // the start is really off
    EXPECT_GT(test::pose_error(lab.truth[k], lab.scans[k].T_world_scanner).translation_m, 0.05);
  expect_within(lab, lab.scans, 0.01, 0.1 * kDeg);
}

TEST(RegisterLab, SmallPresetFromHalfMetreTenDegreeErrors) {
  const auto& lab = small_lab();
  auto scans = lab.scans;
  // Opposite errors on the two scans: each is 0.5 m and 10 deg off on its own.
  scans[1].T_world_scanner = test::station(0.5, 0.0, 0.0, 0.0) * lab.truth[1] * test::station(0, 0, 0, 10.0 * kDeg);
  scans[2].T_world_scanner = test::station(0.0, -0.5, 0.0, 0.0) * lab.truth[2] * test::station(0, 0, 0, -10.0 * kDeg);
  expect_within(lab, scans, 0.01, 0.1 * kDeg);
}

}  // namespace
}  // namespace texgrid
