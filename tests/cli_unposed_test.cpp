// A folder of scans without poses from the command line: `ingest scans`, then `register` finds the
// poses; a scan that matches nothing is left out and listed (exit 3 with --strict), never placed;
// `build` refuses a scans.yaml whose poses are unknown; bad files are named (exit 2).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <random>

#include "formats/cloud_io.hpp"
#include "formats/scan_set.hpp"
#include "testing/poses_fixtures.hpp"
#include "testing/register_fixtures.hpp"

namespace texgrid {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr double kDeg = M_PI / 180.0;

struct RunResult {
  int exit_code = -1;
  std::string out, err;
};

class CliUnposedTest : public ::testing::Test {
 protected:
  RunResult texgrid(const std::string& args) {
    const auto out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string cmd = std::string("'") + TEXGRID_BINARY + "' " + args + " > '" + out.string() + "' 2> '" + err.string() + "'";
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, testing::read_text(out), testing::read_text(err)};
  }
  std::string p(const std::string& name) const { return "'" + (dir_ / name).string() + "'"; }
  /// Two stations of the synthetic room (3 m and 100 deg apart) and a cloud of something else.
  void write_scans() {
    fs::create_directories(dir_ / "in");
    const auto room = test::make_room(0.05F);
    truth_ = test::station(3.0, 3.0, 1.2, 0.0).inverse() * test::station(6.0, 4.0, 1.0, 100 * kDeg);
    ASSERT_TRUE(formats::write_cloud(dir_ / "in/a.ply", test::view_from(room, test::station(3.0, 3.0, 1.2, 0.0), 12.0, 0.005, 1)).ok());
    ASSERT_TRUE(formats::write_cloud(dir_ / "in/b.pcd", test::view_from(room, test::station(6.0, 4.0, 1.0, 100 * kDeg), 12.0, 0.005, 2)).ok());
    formats::ColorCloud blob;  // a ball of noise: no surface, no feature, no overlap
    std::mt19937_64 rng(9);
    std::normal_distribution<float> g(0.0F, 0.5F);
    for (int i = 0; i < 3000; ++i) blob.points.emplace_back(g(rng) + 40.0F, g(rng), g(rng));
    ASSERT_TRUE(formats::write_cloud(dir_ / "in/c.xyz", blob).ok());
  }
  formats::Pose3 truth_ = formats::Pose3::Identity();
  testing::TempDir dir_;
};

TEST_F(CliUnposedTest, IngestThenRegisterWithoutPoses) {
  write_scans();
  const RunResult over = texgrid("ingest scans " + p("in") + " -o " + p("in/a.ply"));  // an input
  EXPECT_EQ(over.exit_code, 2);
  EXPECT_TRUE(formats::read_cloud(dir_ / "in/a.ply").ok());
  const RunResult ingest = texgrid("ingest scans " + p("in") + " -o " + p("scans.yaml"));
  ASSERT_EQ(ingest.exit_code, 0) << ingest.err;
  auto set = formats::read_scan_set(dir_ / "scans.yaml");
  ASSERT_TRUE(set) << set.error().message;
  ASSERT_EQ(set->scans.size(), 3u);
  EXPECT_EQ(set->scans[0].id, "a");
  for (const auto& s : set->scans) EXPECT_FALSE(s.pose_known) << s.id;
  const RunResult build = texgrid("build " + p("scans.yaml") + " -o " + p("map"));
  EXPECT_EQ(build.exit_code, 2);
  EXPECT_THAT(build.err, HasSubstr("scan 'a' has no pose"));

  const RunResult reg = texgrid("-q register " + p("scans.yaml") + " -o " + p("registered.yaml"));
  ASSERT_EQ(reg.exit_code, 0) << reg.err;
  auto out = formats::read_scan_set(dir_ / "registered.yaml");
  ASSERT_TRUE(out) << out.error().message;
  ASSERT_EQ(out->scans.size(), 2u);  // c is left out
  EXPECT_EQ(out->scans[0].id, "a");
  EXPECT_EQ(out->scans[1].id, "b");
  const auto e = test::pose_error(truth_, out->scans[0].T_world_scanner.inverse() * out->scans[1].T_world_scanner);
  EXPECT_LT(e.translation_m, 0.01);
  EXPECT_LT(e.rotation_rad, 0.1 * kDeg);
  ASSERT_TRUE(out->registration.has_value());
  ASSERT_EQ(out->registration->left_out.size(), 1u);
  EXPECT_THAT(out->registration->left_out[0], HasSubstr("c: "));
  ASSERT_EQ(out->registration->candidate_pairs.size(), 3u);  // every pair tried, each with its figures
  std::size_t kept = 0;
  for (const auto& c : out->registration->candidate_pairs) {
    kept += c.kept;
    if (c.kept) {
      EXPECT_GT(c.inliers, 8u);
      EXPECT_GT(c.overlap, 0.3);
    } else {
      EXPECT_FALSE(c.why.empty());
    }
  }
  EXPECT_EQ(kept, 1u);
  // Every pose known now: --ignore-poses registers again from no guess, levelled by those poses.
  const RunResult again = texgrid("register " + p("registered.yaml") + " -o " + p("again.yaml") + " --ignore-poses");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_THAT(again.err, HasSubstr("verticals known"));
  auto re = formats::read_scan_set(dir_ / "again.yaml");
  ASSERT_TRUE(re) << re.error().message;
  ASSERT_EQ(re->scans.size(), 2u);
  EXPECT_LT(test::pose_error(truth_, re->scans[0].T_world_scanner.inverse() * re->scans[1].T_world_scanner).translation_m, 0.01);
  const RunResult strict = texgrid("-q register " + p("scans.yaml") + " -o " + p("strict.yaml") + " --strict --upright");
  EXPECT_EQ(strict.exit_code, 3);
  EXPECT_THAT(strict.err, HasSubstr("1 of 3 scans left out (--strict)"));
  const RunResult targets = texgrid("register " + p("scans.yaml") + " -o " + p("t.yaml") + " --targets " + p("scans.yaml") +
                                    " --ignore-poses");
  EXPECT_EQ(targets.exit_code, 1);
}

/// Scans without poses and a targets.yaml: the three scans that share targets are placed by them
/// (the first one's frame is the world's) and held there as priors of the targets' uncertainty,
/// the fourth, which sees no target, is found from its features; all end on the truth.
TEST_F(CliUnposedTest, TargetsPlaceScansWithoutPosesAndTheRestAreFound) {
  fs::create_directories(dir_ / "in");
  const auto room = test::make_room(0.05F);
  const std::vector<formats::Pose3> truth = {test::station(3.0, 3.0, 1.2, 0.0), test::station(6.0, 4.0, 1.0, 100 * kDeg),
                                             test::station(7.5, 2.5, 1.3, 150 * kDeg),
                                             test::station(5.5, 5.5, 1.0, -100 * kDeg)};
  const std::vector<Eigen::Vector3d> centres = {{0.01, 2.0, 1.5}, {0.01, 5.0, 2.0}, {5.0, 0.01, 1.0},
                                                {9.99, 3.0, 1.5}, {4.0, 6.99, 2.2}, {2.75, 2.0, 2.5}};
  std::mt19937_64 rng(5);
  std::normal_distribution<double> centre_noise(0.0, 0.005);  // target centres found to 5 mm
  std::string yaml = "scans:\n";
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const std::string id = std::string(1, static_cast<char>('a' + k));
    ASSERT_TRUE(formats::write_cloud(dir_ / "in" / (id + ".ply"), test::view_from(room, truth[k], 12.0, 0.005, 30 + k)).ok());
    if (k == 3) continue;  // d sees no target
    yaml += "  " + id + ":\n";
    for (std::size_t t = 0; t < centres.size(); ++t) {
      const Eigen::Vector3d c = truth[k].inverse() * centres[t];
      char line[96];
      const double x = c.x() + centre_noise(rng), y = c.y() + centre_noise(rng), z = c.z() + centre_noise(rng);
      std::snprintf(line, sizeof line, "    T%zu: [%.4f, %.4f, %.4f]\n", t, x, y, z);
      yaml += line;
    }
  }
  testing::write_text(dir_ / "targets.yaml", yaml);
  ASSERT_EQ(texgrid("ingest scans " + p("in") + " -o " + p("scans.yaml")).exit_code, 0);

  // The trivial baseline: the targets alone place a, b and c, and leave d out.
  const RunResult only = texgrid("-q register " + p("scans.yaml") + " -o " + p("only.yaml") + " --targets " +
                                 p("targets.yaml") + " --targets-only --allow-partial");
  ASSERT_EQ(only.exit_code, 0) << only.err;
  auto by_targets = formats::read_scan_set(dir_ / "only.yaml");
  ASSERT_TRUE(by_targets) << by_targets.error().message;
  ASSERT_EQ(by_targets->scans.size(), 3u);
  const RunResult reg = texgrid("register " + p("scans.yaml") + " -o " + p("registered.yaml") + " --targets " +
                                p("targets.yaml") + " --strict");
  ASSERT_EQ(reg.exit_code, 0) << reg.err;
  EXPECT_THAT(reg.err, HasSubstr("2 pose priors"));
  auto out = formats::read_scan_set(dir_ / "registered.yaml");
  ASSERT_TRUE(out) << out.error().message;
  ASSERT_EQ(out->scans.size(), 4u);
  EXPECT_LT(test::pose_error(formats::Pose3::Identity(), out->scans[0].T_world_scanner).translation_m, 0.02);  // a: the frame
  const formats::Pose3 to_truth = truth[0];  // the world is a's frame
  for (std::size_t k = 0; k < 4; ++k) {
    const auto e = test::pose_error(truth[k], to_truth * out->scans[k].T_world_scanner);
    EXPECT_LT(e.translation_m, 0.01) << out->scans[k].id;
    EXPECT_LT(e.rotation_rad, 0.1 * kDeg) << out->scans[k].id;
    if (k == 3) continue;
    // Each placed by targets stays within their stated uncertainty (5 cm) of the targets' pose.
    EXPECT_LT(test::pose_error(by_targets->scans[k].T_world_scanner, out->scans[k].T_world_scanner).translation_m, 0.05);
  }
  EXPECT_GT(test::pose_error(truth[3], to_truth).translation_m, 1.0);  // d from the identity: metres off

  // Targets that no scan of known pose has cannot be tied to the given frame.
  auto posed = formats::read_scan_set(dir_ / "scans.yaml");
  ASSERT_TRUE(posed);
  posed->scans[3].pose_known = true;
  ASSERT_TRUE(formats::write_scan_set(dir_ / "posed.yaml", *posed).ok());
  const RunResult untied = texgrid("register " + p("posed.yaml") + " -o " + p("u.yaml") + " --targets " + p("targets.yaml"));
  EXPECT_EQ(untied.exit_code, 2);
  EXPECT_THAT(untied.err, HasSubstr("no scan of known pose has targets"));
}

/// Three scans of known pose sharing six targets, the FIRST pose 1 m / 10 deg off: the targets'
/// frame is that of the two known poses that agree, so b and c keep their poses and a is fitted
/// onto the truth, with a warning naming it. (The baseline rule, the first known scan with
/// targets as the anchor, would move b and c about 1 m.)
TEST_F(CliUnposedTest, TargetsKeepTheFrameOfTheKnownPosesThatAgree) {
  fs::create_directories(dir_ / "in");
  const auto room = test::make_room(0.05F);
  const std::vector<formats::Pose3> truth = {test::station(3.0, 3.0, 1.2, 0.0), test::station(6.0, 4.0, 1.0, 100 * kDeg),
                                             test::station(7.5, 2.5, 1.3, 150 * kDeg)};
  const std::vector<Eigen::Vector3d> centres = {{0.01, 2.0, 1.5}, {0.01, 5.0, 2.0}, {5.0, 0.01, 1.0},
                                                {9.99, 3.0, 1.5}, {4.0, 6.99, 2.2}, {2.75, 2.0, 2.5}};
  std::mt19937_64 rng(7);
  std::normal_distribution<double> centre_noise(0.0, 0.005);
  std::string yaml = "scans:\n";
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const std::string id = std::string(1, static_cast<char>('a' + k));
    ASSERT_TRUE(formats::write_cloud(dir_ / "in" / (id + ".ply"), test::view_from(room, truth[k], 8.0, 0.01, 40 + k)).ok());
    yaml += "  " + id + ":\n";
    for (std::size_t t = 0; t < centres.size(); ++t) {
      const Eigen::Vector3d c = truth[k].inverse() * centres[t];
      char line[96];
      std::snprintf(line, sizeof line, "    T%zu: [%.4f, %.4f, %.4f]\n", t, c.x() + centre_noise(rng),
                    c.y() + centre_noise(rng), c.z() + centre_noise(rng));
      yaml += line;
    }
  }
  testing::write_text(dir_ / "targets.yaml", yaml);
  ASSERT_EQ(texgrid("ingest scans " + p("in") + " -o " + p("scans.yaml")).exit_code, 0);
  auto set = formats::read_scan_set(dir_ / "scans.yaml");
  ASSERT_TRUE(set) << set.error().message;
  const formats::Pose3 wrong = truth[0] * test::station(1.0, 0.0, 0.0, 10 * kDeg);
  for (std::size_t k = 0; k < truth.size(); ++k) {
    set->scans[k].pose_known = true;
    set->scans[k].T_world_scanner = k == 0 ? wrong : truth[k];
  }
  ASSERT_TRUE(formats::write_scan_set(dir_ / "posed.yaml", *set).ok());
  const RunResult reg = texgrid("register " + p("posed.yaml") + " -o " + p("out.yaml") + " --targets " + p("targets.yaml") +
                                " --targets-only");
  ASSERT_EQ(reg.exit_code, 0) << reg.err;
  EXPECT_THAT(reg.err, HasSubstr("scan a: its pose in"));
  EXPECT_THAT(reg.err, HasSubstr("from where the targets put it"));
  auto out = formats::read_scan_set(dir_ / "out.yaml");
  ASSERT_TRUE(out) << out.error().message;
  ASSERT_EQ(out->scans.size(), 3u);
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const auto e = test::pose_error(truth[k], out->scans[k].T_world_scanner);
    EXPECT_LT(e.translation_m, 0.03) << out->scans[k].id;
    EXPECT_LT(e.rotation_rad, 0.5 * kDeg) << out->scans[k].id;
  }
  EXPECT_GT(test::pose_error(truth[0], wrong).translation_m, 0.9);
}

TEST_F(CliUnposedTest, BadFolderInputsAreNamed) {
  fs::create_directories(dir_ / "in");
  const RunResult empty = texgrid("ingest scans " + p("in") + " -o " + p("scans.yaml"));
  EXPECT_EQ(empty.exit_code, 2);
  EXPECT_THAT(empty.err, HasSubstr("no point-cloud files"));
  testing::write_text(dir_ / "in/broken.pcd", "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\n");
  const RunResult broken = texgrid("ingest scans " + p("in") + " -o " + p("scans.yaml"));
  EXPECT_EQ(broken.exit_code, 2);
  EXPECT_THAT(broken.err, HasSubstr("broken.pcd"));
  EXPECT_FALSE(fs::exists(dir_ / "scans.yaml"));
  const RunResult missing = texgrid("ingest scans " + p("nope") + " -o " + p("scans.yaml"));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.err, HasSubstr("not a folder"));
}

}  // namespace
}  // namespace texgrid
