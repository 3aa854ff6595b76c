// A site whose scans.yaml mixes scans with known poses (stated sigma) and scans without: the known
// ones are priors (pose_prior.hpp) and the frame, the others are found without a guess
// (unposed_registration.hpp). Known scans stay within their stated sigma, unknown ones land on the
// truth; a known pose that is wrong (1 m off, sigma 2 cm) is flagged, not followed, also when it
// is the first known scan (the frame is the one most known poses agree on).
#include <gtest/gtest.h>

#include <cstdio>

#include "pipeline/register/global/unposed_registration.hpp"
#include "testing/register_fixtures.hpp"

namespace texgrid {
namespace {

using formats::Pose3;
using test::pose_error;
constexpr double kDeg = M_PI / 180.0;
constexpr double kSigmaM = 0.02, kSigmaRad = 1.0 * kDeg;

struct MixedSite {
  std::vector<Pose3> truth;
  std::vector<pipeline::ScanInput> scans;
  std::vector<std::optional<Pose3>> known;
};

/// Five stations of the synthetic room; the first three with a known pose (the first exact, the
/// next two 1 cm / 0.3 deg off, sigma 2 cm / 1 deg), the last two without (identity).
MixedSite mixed_site() {
  const auto room = test::make_room(0.05F);
  MixedSite site;
  site.truth = {test::station(2.0, 2.5, 1.2, 0.0), test::station(4.5, 3.5, 1.1, 60 * kDeg),
                test::station(7.5, 2.5, 1.3, 150 * kDeg), test::station(5.5, 5.5, 1.0, -100 * kDeg),
                test::station(8.0, 6.0, 1.2, 200 * kDeg)};
  const Pose3 nudge = test::station(0.008, -0.006, 0.0, 0.3 * kDeg);
  for (std::size_t k = 0; k < site.truth.size(); ++k) {
    const bool known = k < 3;
    const Pose3 stated = k == 0 ? site.truth[k] : Pose3(site.truth[k] * nudge);
    site.scans.push_back({"s" + std::to_string(k), test::view_from(room, site.truth[k], 12.0, 0.005, 60 + k),
                          known ? stated : Pose3::Identity(), known ? kSigmaM : 0.0, known ? kSigmaRad : 0.0});
    site.known.push_back(known ? std::optional<Pose3>(stated) : std::nullopt);
  }
  return site;
}

/// The pairs' figures and each scan's verdict, for the test log.
void print(const pipeline::global::UnposedReport& report, const std::vector<Pose3>& truth) {
  for (const auto& c : report.candidates)
    std::printf("pair %zu-%zu: %zu matches, %zu inliers, fitness %.3f, overlap %.3f: %s%s\n", c.target, c.source,
                c.estimate.matches, c.estimate.inliers, c.refined.fitness, c.refined.overlap, c.kept ? "kept" : "dropped ",
                c.why.c_str());
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const auto& s = report.registration.scans[k];
    const auto e = pose_error(truth[k], s.T_world_scanner);
    std::printf("scan %s: moved %.3f m (%.1f sigma), %.4f m / %.3f deg from the truth%s%s\n", s.id.c_str(), s.moved_m,
                s.move_sigmas, e.translation_m, e.rotation_rad / kDeg, s.suspect ? ", suspect: " : "",
                s.suspect_reason.c_str());
  }
}

/// Scan k's stated (known) pose set to `stated`, as scans.yaml would give it.
void state_pose(MixedSite& site, std::size_t k, const Pose3& stated) {
  site.scans[k].T_world_scanner = stated;
  site.known[k] = stated;
}

/// The site registered with the default settings, its figures printed.
Result<pipeline::global::UnposedReport> register_site(const MixedSite& site) {
  auto report = pipeline::global::register_without_poses(site.scans, site.known, pipeline::RegistrationConfig{}, {});
  if (report) print(*report, site.truth);
  return report;
}

/// Known scan k registered, within its stated sigma of its stated pose, and not suspect.
void expect_within_sigma(const pipeline::global::UnposedReport& report, const MixedSite& site, std::size_t k) {
  const auto& s = report.registration.scans[k];
  ASSERT_TRUE(s.registered) << s.id << ": " << s.failure;
  const auto moved = pose_error(*site.known[k], s.T_world_scanner);
  EXPECT_LE(moved.translation_m, kSigmaM) << s.id;
  EXPECT_LE(moved.rotation_rad, kSigmaRad) << s.id;
  EXPECT_FALSE(s.suspect) << s.id << ": " << s.suspect_reason;
}

/// A scan whose stated pose the data refutes: flagged suspect for its move, tens of sigma.
void expect_flagged(const pipeline::ScanOutcome& s) {
  EXPECT_TRUE(s.suspect) << s.id;
  EXPECT_NE(s.suspect_reason.find("sigma from its initial pose"), std::string::npos) << s.suspect_reason;
  EXPECT_GT(s.move_sigmas, 10.0) << s.id;
}

/// Unknown scans on the truth (1 cm / 0.1 deg, the bound on the simulated lab) where the
/// identity, their only other guess, is metres off.
void expect_unknown_on_truth(const pipeline::global::UnposedReport& report, const MixedSite& site) {
  for (std::size_t k = 3; k < site.truth.size(); ++k) {
    const auto& s = report.registration.scans[k];
    ASSERT_TRUE(s.registered) << s.id << ": " << s.failure;
    const auto e = pose_error(site.truth[k], s.T_world_scanner);
    EXPECT_LT(e.translation_m, 0.01) << s.id;
    EXPECT_LT(e.rotation_rad, 0.1 * kDeg) << s.id;
    EXPECT_GT(pose_error(site.truth[k], Pose3::Identity()).translation_m, 1.0) << s.id;
    EXPECT_FALSE(s.suspect) << s.id << ": " << s.suspect_reason;
  }
}

TEST(MixedPriors, KnownScansStayWithinSigmaUnknownOnesLandOnTheTruth) {
  const auto site = mixed_site();
  const auto report = register_site(site);
  ASSERT_TRUE(report.ok()) << report.error().message;
  EXPECT_EQ(report->candidates.size(), 10u);
  for (std::size_t k = 0; k < 3; ++k) {
    // Within its stated sigma of its stated pose, and nearer the truth than that pose (the prior alone).
    expect_within_sigma(*report, site, k);
    const auto& s = report->registration.scans[k];
    const auto e = pose_error(site.truth[k], s.T_world_scanner);
    EXPECT_LT(e.translation_m, 0.002) << s.id;
    EXPECT_LT(e.rotation_rad, 0.05 * kDeg) << s.id;
    if (k > 0) {
      EXPECT_LT(e.translation_m, 0.5 * pose_error(site.truth[k], *site.known[k]).translation_m) << s.id;
    }
  }
  expect_unknown_on_truth(*report, site);
}

/// The third known pose is 1 m off with a stated 2 cm: its pairs to the other known scans and to
/// the unknown ones all put it elsewhere. It is flagged suspect (moved 50 sigma), and neither the
/// known scans nor the unknown ones it is paired with follow it.
TEST(MixedPriors, AWrongKnownPoseIsFlaggedAndDragsNoNeighbour) {
  auto site = mixed_site();
  state_pose(site, 2, test::station(1.0, 0.0, 0.0, 0.0) * site.truth[2]);
  const auto report = register_site(site);
  ASSERT_TRUE(report.ok()) << report.error().message;
  expect_flagged(report->registration.scans[2]);
  for (std::size_t k = 0; k < 2; ++k) {
    const auto& s = report->registration.scans[k];
    EXPECT_LT(pose_error(site.truth[k], s.T_world_scanner).translation_m, 0.002) << s.id;
    EXPECT_FALSE(s.suspect) << s.id << ": " << s.suspect_reason;
  }
  expect_unknown_on_truth(*report, site);
}

/// The FIRST known pose 1 m / 10 deg off (sigma 2 cm / 1 deg): the map frame is not taken from it
/// but from the two known poses that agree (their priors hold it). Those stay within their sigma
/// of their stated poses, the unknown ones land on the truth, and the first is flagged suspect
/// and ends near the truth (its stated pose is the baseline: 1 m off).
TEST(MixedPriors, AWrongFirstKnownPoseDoesNotMoveTheFrame) {
  auto site = mixed_site();
  const Pose3 wrong = site.truth[0] * test::station(1.0, 0.0, 0.0, 10.0 * kDeg);
  state_pose(site, 0, wrong);
  // The two right known poses err in opposite senses (independent errors): the frame they agree
  // on is near the truth.
  state_pose(site, 2, site.truth[2] * test::station(0.008, -0.006, 0.0, 0.3 * kDeg).inverse());
  const auto report = register_site(site);
  ASSERT_TRUE(report.ok()) << report.error().message;
  const auto& flagged = report->registration.scans[0];
  ASSERT_TRUE(flagged.registered) << flagged.failure;
  expect_flagged(flagged);
  EXPECT_GT(pose_error(site.truth[0], wrong).translation_m, 0.9);
  for (std::size_t k = 1; k < 3; ++k) expect_within_sigma(*report, site, k);
  // The frame is the two right known poses' (each 1 cm / 0.3 deg off): every scan, the wrong one
  // included, within 2.5 cm / 0.25 deg of the truth, and within 2 mm / 0.02 deg of it relative to
  // scan s1 (the frame's own error taken out). From the first known pose they would be 1 m off.
  for (std::size_t k = 0; k < site.truth.size(); ++k) {
    const auto& s = report->registration.scans[k];
    ASSERT_TRUE(s.registered) << s.id << ": " << s.failure;
    const auto e = pose_error(site.truth[k], s.T_world_scanner);
    EXPECT_LT(e.translation_m, 0.025) << s.id;
    EXPECT_LT(e.rotation_rad, 0.25 * kDeg) << s.id;
    const auto& s1 = report->registration.scans[1];
    const auto relative = pose_error(site.truth[1].inverse() * site.truth[k], s1.T_world_scanner.inverse() * s.T_world_scanner);
    EXPECT_LT(relative.translation_m, 0.002) << s.id;
    EXPECT_LT(relative.rotation_rad, 0.02 * kDeg) << s.id;
    if (k >= 3) {
      EXPECT_FALSE(s.suspect) << s.id << ": " << s.suspect_reason;
    }
  }
}

}  // namespace
}  // namespace texgrid
