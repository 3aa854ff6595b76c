#include "formats/scan_set.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "formats/e57.hpp"
#include "testing/poses_fixtures.hpp"

namespace texgrid::formats {
namespace {

using ::testing::HasSubstr;

class ScanSetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    testing::write_text(dir_ / "scans/scan_00.ply", "ply\n");
    testing::write_text(dir_ / "scans/scan_01.ply", "ply\n");
  }
  Result<ScanSet> load(const std::string& yaml) {
    testing::write_text(dir_ / "scans.yaml", yaml);
    return read_scan_set(dir_ / "scans.yaml");
  }
  testing::TempDir dir_;
};

const char* kGood = R"(frame: world
scans:
  - id: scan_00
    file: scans/scan_00.ply
    pose: {translation: [1.5, -2, 0.25], rotation: [1, 0, 0, 0]}
  - id: scan_01
    file: scans/scan_01.ply
    pose: {translation: [0, 0, 0], rotation: [0.7071068, 0, 0, 0.7071068]}   # 90 deg about z
)";

TEST_F(ScanSetTest, ReadsTheDesignSchema) {
  auto set = load(kGood);
  ASSERT_TRUE(set) << set.error().message;
  EXPECT_EQ(set->frame, "world");
  ASSERT_EQ(set->scans.size(), 2u);
  EXPECT_EQ(set->scans[0].id, "scan_00");
  EXPECT_EQ(set->scans[0].file, std::filesystem::path("scans/scan_00.ply"));
  EXPECT_TRUE(std::filesystem::exists(set->resolve(set->scans[1])));
  EXPECT_TRUE(set->scans[0].T_world_scanner.translation().isApprox(Eigen::Vector3d(1.5, -2, 0.25)));
  const Eigen::Vector3d x = set->scans[1].T_world_scanner.linear() * Eigen::Vector3d::UnitX();
  EXPECT_TRUE(x.isApprox(Eigen::Vector3d::UnitY(), 1e-6)) << x.transpose();
  EXPECT_FALSE(set->registration.has_value());
}

TEST_F(ScanSetTest, RoundTripWithRegistrationBlock) {
  auto set = load(kGood);
  ASSERT_TRUE(set);
  RegistrationBlock reg;
  reg.method = "gicp";
  reg.scans = {{"scan_00", 1.0, 0.0, 0, true}, {"scan_01", 0.93, 0.0123, 17, true}};
  reg.pairs = {{"scan_01", "scan_00", 0.93, 0.0123, 0.61, 17, false}};
  set->registration = reg;
  set->scans[1].T_world_scanner.translation() = Eigen::Vector3d(0.1, 0.2, 0.3);
  ASSERT_TRUE(write_scan_set(dir_ / "registered.yaml", *set));

  // plain YAML any tool can read: the design's field names, the quaternion [qw, qx, qy, qz]
  const YAML::Node root = YAML::LoadFile((dir_ / "registered.yaml").string());
  EXPECT_EQ(root["scans"][1]["pose"]["rotation"].size(), 4u);
  EXPECT_NEAR(root["scans"][1]["pose"]["rotation"][0].as<double>(), 0.7071068, 1e-6);
  EXPECT_EQ(root["registration"]["method"].as<std::string>(), "gicp");
  EXPECT_EQ(root["scans"][0]["pose"]["translation"][0].Scalar(), "1.5");

  auto again = read_scan_set(dir_ / "registered.yaml");
  ASSERT_TRUE(again) << again.error().message;
  ASSERT_EQ(again->scans.size(), 2u);
  EXPECT_TRUE(again->scans[1].T_world_scanner.isApprox(set->scans[1].T_world_scanner, 1e-12));
  ASSERT_TRUE(again->registration.has_value());
  EXPECT_EQ(again->registration->method, "gicp");
  ASSERT_EQ(again->registration->scans.size(), 2u);
  EXPECT_DOUBLE_EQ(again->registration->scans[1].rmse_m, 0.0123);
  EXPECT_EQ(again->registration->scans[1].iterations, 17);
  ASSERT_EQ(again->registration->pairs.size(), 1u);
  EXPECT_EQ(again->registration->pairs[0].source, "scan_01");
  EXPECT_DOUBLE_EQ(again->registration->pairs[0].overlap, 0.61);
  EXPECT_FALSE(again->registration->pairs[0].converged);
}

TEST_F(ScanSetTest, WriteLeavesNoTempFilesAndRefusesDuplicates) {
  auto set = load(kGood);
  ASSERT_TRUE(set);
  ASSERT_TRUE(write_scan_set(dir_ / "out.yaml", *set));
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir_.path())) files += e.is_regular_file();
  EXPECT_EQ(files, 2);  // scans.yaml + out.yaml, no temp file left
  EXPECT_FALSE(write_scan_set(dir_ / "no_such_folder/out.yaml", *set));
  set->scans[1].id = "scan_00";
  auto st = write_scan_set(dir_ / "dup.yaml", *set);
  ASSERT_FALSE(st);
  EXPECT_THAT(st.error().message, HasSubstr("duplicate scan id 'scan_00'"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "dup.yaml"));
}

struct BadCase {
  std::string from, to;  // replace `from` in kGood by `to`
  std::string expect;
};

class ScanSetBad : public ScanSetTest, public ::testing::WithParamInterface<BadCase> {};

TEST_P(ScanSetBad, IsAnErrorNamingTheFileAndPlace) {
  std::string yaml = kGood;
  const auto at = yaml.find(GetParam().from);
  ASSERT_NE(at, std::string::npos);
  yaml.replace(at, GetParam().from.size(), GetParam().to);
  auto set = load(yaml);
  ASSERT_FALSE(set) << yaml;
  EXPECT_EQ(set.error().code, ErrorCode::kBadInput);
  EXPECT_THAT(set.error().message, HasSubstr("scans.yaml"));
  EXPECT_THAT(set.error().message, HasSubstr(GetParam().expect));
}

INSTANTIATE_TEST_SUITE_P(
    Inputs, ScanSetBad,
    ::testing::Values(
        BadCase{"scans/scan_01.ply", "scans/missing.ply", "scan 'scan_01' (line 7): scan file 'scans/missing.ply' not found"},
        BadCase{"[0.7071068, 0, 0, 0.7071068]", "[0.5, 0, 0, 0.5]", "scan 'scan_01' (line 8): pose rotation [qw, qx, qy, qz] has norm 0.707"},
        BadCase{"id: scan_01", "id: scan_00", "scans[1] (line 6): duplicate scan id 'scan_00'"},
        BadCase{"    file: scans/scan_00.ply\n", "", "scan 'scan_00' (line 3): missing field 'file'"},
        BadCase{"id: scan_01", "name: scan_01", "scans[1] (line 6): missing field 'id'"},
        BadCase{"pose: {translation: [1.5, -2, 0.25], rotation: [1, 0, 0, 0]}", "pos: {}", "scan 'scan_00' (line 5): unknown field 'pos'"},
        BadCase{"[1.5, -2, 0.25]", "[1.5, -2]", "field 'translation' must be a list of 3 numbers"},
        BadCase{"[1.5, -2, 0.25]", "[1.5, abc, 0.25]", "field 'translation'[1]: 'abc' is not a number"},
        BadCase{"rotation: [1, 0, 0, 0]", "rotation: [1, 0, 0, .nan]", "field 'rotation'[3] is not finite"},
        BadCase{"scans:\n", "scanz:\n", "missing field 'scans'"},
        BadCase{"rotation: [1, 0, 0, 0]}", "rotation: [1, 0, 0, 0]", "line 6, column"}));

TEST_F(ScanSetTest, RegistrationBlockIsValidated) {
  auto set = load(std::string(kGood) + "registration:\n  method: icp\n  scans:\n    - {id: scan_07, fitness: 1, rmse_m: 0, iterations: 1, converged: true}\n");
  ASSERT_FALSE(set);
  EXPECT_THAT(set.error().message, HasSubstr("scan id 'scan_07' is not in scans"));
  auto set2 = load(std::string(kGood) + "registration:\n  method: icp\n  scans:\n    - {id: scan_00, fitness: 1, iterations: 1, converged: true}\n");
  ASSERT_FALSE(set2);
  EXPECT_THAT(set2.error().message, HasSubstr("missing field 'rmse_m'"));
  auto set3 = load(std::string(kGood) + "registration:\n  method: icp\n  scans:\n    - {id: scan_00, fitness: 1, rmse_m: 0, iterations: 1, converged: maybe}\n");
  ASSERT_FALSE(set3);
  EXPECT_THAT(set3.error().message, HasSubstr("'converged': cannot read 'maybe'"));
}

TEST(ScanSet, MissingOrEmptyFile) {
  auto missing = read_scan_set("/nonexistent/scans.yaml");
  ASSERT_FALSE(missing);
  EXPECT_THAT(missing.error().message, HasSubstr("/nonexistent/scans.yaml: no such file"));
  testing::TempDir dir;
  testing::write_text(dir / "scans.yaml", "");
  auto empty = read_scan_set(dir / "scans.yaml");
  ASSERT_FALSE(empty);
  EXPECT_THAT(empty.error().message, HasSubstr("scans.yaml"));
}

/// One scan of a two-scan E57 file: the E57 pose is the default, the cloud comes in the scan's
/// frame, and an origin (georeferenced file) is folded into the pose read_scan_cloud returns.
TEST_F(ScanSetTest, AScanInsideAnE57File) {
  ColorCloud a, b;
  a.points = {{1, 0, 0}, {0, 1, 0}};
  b.points = {{0, 0, 1}};
  b.origin = Eigen::Vector3d(500000, 0, 0);
  Pose3 Tb = Pose3::Identity();
  Tb.translation() = Eigen::Vector3d(3, 4, 5);
  ASSERT_TRUE(write_e57(dir_ / "site.e57", {{"a", &a}, {"b", &b, Tb}}).ok());
  auto set = load("origin: [500000, 0, 0]\nscans:\n  - {id: b, file: site.e57, scan: 1}\n"
                  "  - {id: a, file: site.e57, scan: 0, pose: {translation: [0, 0, 9], rotation: [1, 0, 0, 0]}}\n");
  ASSERT_TRUE(set) << set.error().message;
  EXPECT_EQ(set->origin, Eigen::Vector3d(500000, 0, 0));
  ASSERT_EQ(set->scans[0].scan, std::optional<std::size_t>(1));
  // the E57 pose (the writer folded b's origin into it), moved by the set's origin into the world frame
  EXPECT_TRUE(set->scans[0].T_world_scanner.translation().isApprox(Eigen::Vector3d(3, 4, 5)));
  EXPECT_TRUE(set->scans[1].T_world_scanner.translation().isApprox(Eigen::Vector3d(0, 0, 9)));  // the entry's own pose
  auto cloud = read_scan_cloud(*set, set->scans[0]);
  ASSERT_TRUE(cloud) << cloud.error().message;
  ASSERT_EQ(cloud->cloud.size(), 1u);
  EXPECT_TRUE((cloud->T_world_cloud * cloud->cloud.points[0].cast<double>()).isApprox(Eigen::Vector3d(3, 4, 6)));
  auto cloud_a = read_scan_cloud(*set, set->scans[1]);
  ASSERT_TRUE(cloud_a);
  EXPECT_EQ(cloud_a->cloud.size(), 2u);
  ASSERT_TRUE(write_scan_set(dir_ / "again.yaml", *set));
  auto again = read_scan_set(dir_ / "again.yaml");
  ASSERT_TRUE(again) << again.error().message;
  EXPECT_EQ(again->scans[0].scan, std::optional<std::size_t>(1));
  EXPECT_EQ(again->origin, set->origin);
  EXPECT_TRUE(again->scans[1].T_world_scanner.isApprox(set->scans[1].T_world_scanner));
}

TEST_F(ScanSetTest, ScanIndexIsValidated) {
  ColorCloud a;
  a.points = {{1, 0, 0}};
  ASSERT_TRUE(write_e57(dir_ / "site.e57", a).ok());
  auto out_of_range = load("scans:\n  - {id: x, file: site.e57, scan: 3}\n");
  ASSERT_FALSE(out_of_range);
  EXPECT_THAT(out_of_range.error().message, HasSubstr("scan 3 does not exist"));
  EXPECT_THAT(out_of_range.error().message, HasSubstr("holds 1 scans"));
  auto negative = load("scans:\n  - {id: x, file: site.e57, scan: -1}\n");
  ASSERT_FALSE(negative);
  EXPECT_THAT(negative.error().message, HasSubstr("'scan' must be 0 or more"));
  auto not_e57 = load("scans:\n  - {id: x, file: scans/scan_00.ply, scan: 0}\n");
  ASSERT_FALSE(not_e57);
  EXPECT_THAT(not_e57.error().message, HasSubstr("selects a scan of an .e57 file"));
  auto no_pose = load("scans:\n  - {id: x, file: site.e57}\n");  // a whole file without a pose: unknown
  ASSERT_TRUE(no_pose) << no_pose.error().message;
  EXPECT_FALSE(no_pose->scans[0].pose_known);
  auto e57_pose = load("scans:\n  - {id: x, file: site.e57, scan: 0}\n");  // the E57 scan's pose
  ASSERT_TRUE(e57_pose) << e57_pose.error().message;
  EXPECT_TRUE(e57_pose->scans[0].pose_known);
  auto not_e57_pose = load("scans:\n  - {id: x, file: site.e57, scan: 0, pose: ~}\n");  // explicitly unknown
  ASSERT_TRUE(not_e57_pose) << not_e57_pose.error().message;
  EXPECT_FALSE(not_e57_pose->scans[0].pose_known);
  ASSERT_TRUE(write_scan_set(dir_ / "again.yaml", *not_e57_pose));
  auto again = read_scan_set(dir_ / "again.yaml");
  ASSERT_TRUE(again) << again.error().message;
  EXPECT_FALSE(again->scans[0].pose_known);  // written as `pose: ~`, not dropped back to the E57 pose
  EXPECT_EQ(again->scans[0].scan, std::optional<std::size_t>(0));
}

/// A scans.yaml may mix scans with and without poses: the unknown ones stay unknown through a
/// write and a read, and commands that need every pose say which one lacks it.
TEST_F(ScanSetTest, ScansWithoutAPoseRoundTrip) {
  auto set = load("scans:\n  - {id: a, file: scans/scan_00.ply, pose: {translation: [1, 2, 3], rotation: [1, 0, 0, 0]}}\n"
                  "  - {id: b, file: scans/scan_01.ply}\n");
  ASSERT_TRUE(set) << set.error().message;
  EXPECT_TRUE(set->scans[0].pose_known);
  EXPECT_FALSE(set->scans[1].pose_known);
  EXPECT_TRUE(set->scans[1].T_world_scanner.isApprox(Pose3::Identity()));
  auto st = require_known_poses(*set, dir_ / "scans.yaml");
  ASSERT_FALSE(st);
  EXPECT_EQ(st.error().code, ErrorCode::kBadInput);
  EXPECT_THAT(st.error().message, HasSubstr("scan 'b' has no pose"));
  ASSERT_TRUE(write_scan_set(dir_ / "out.yaml", *set));
  const YAML::Node root = YAML::LoadFile((dir_ / "out.yaml").string());
  EXPECT_TRUE(root["scans"][0]["pose"].IsDefined());
  EXPECT_FALSE(root["scans"][1]["pose"].IsDefined());
  auto again = read_scan_set(dir_ / "out.yaml");
  ASSERT_TRUE(again) << again.error().message;
  EXPECT_TRUE(again->scans[0].pose_known);
  EXPECT_FALSE(again->scans[1].pose_known);
  EXPECT_TRUE(again->scans[0].T_world_scanner.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  auto typo = load("scans:\n  - {id: a, file: scans/scan_00.ply, pse: {translation: [1, 2, 3], rotation: [1, 0, 0, 0]}}\n");
  ASSERT_FALSE(typo);
  EXPECT_THAT(typo.error().message, HasSubstr("(line 2"));
  EXPECT_THAT(typo.error().message, HasSubstr("unknown field 'pse'"));
}

}  // namespace
}  // namespace texgrid::formats
