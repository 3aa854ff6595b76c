// list_scan_folder (`ingest scans`): every readable file one scan, E57 scans one each with their
// poses, ids from the file names, broken files named.
#include "formats/scan_folder.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "formats/e57.hpp"
#include "testing/poses_fixtures.hpp"
#include "testing/cloud_test_util.hpp"

namespace texgrid::formats {
namespace {

using ::testing::HasSubstr;

TEST(ScanFolder, EveryFormatOneScanPosesOnlyFromTheFiles) {
  texgrid::testing::TempDir dir;
  const ColorCloud c = testing::small_cloud();
  std::filesystem::create_directories(dir / "in");
  for (const char* name : {"b room.ply", "a.pcd", "c.xyz", "d.LAS"}) ASSERT_TRUE(write_cloud(dir / "in" / name, c).ok()) << name;
  Pose3 T = Pose3::Identity();
  T.translation() = Eigen::Vector3d(3, 4, 5);
  ASSERT_TRUE(write_e57(dir / "in/site.e57", {{"north", &c, T}, {"", &c}}).ok());
  texgrid::testing::write_text(dir / "in/notes.md", "not a cloud\n");
  texgrid::testing::write_text(dir / "in/LICENSE.txt", "Copyright someone\n");  // text, but not points
  auto folder = list_scan_folder(dir / "in", dir.path());
  ASSERT_TRUE(folder) << folder.error().message;
  ASSERT_EQ(folder->files.size(), 5u);
  ASSERT_EQ(folder->skipped.size(), 2u);
  EXPECT_EQ(folder->skipped[0].first.filename(), "LICENSE.txt");
  EXPECT_THAT(folder->skipped[0].second, HasSubstr("LICENSE.txt: line 1"));
  const auto& scans = folder->set.scans;
  ASSERT_EQ(scans.size(), 6u);  // name order; the E57 file gives two
  EXPECT_EQ(scans[0].id, "a");
  EXPECT_EQ(scans[1].id, "b_room");
  EXPECT_EQ(scans[2].id, "c");
  EXPECT_EQ(scans[3].id, "d");
  EXPECT_EQ(scans[4].id, "site_north");
  EXPECT_EQ(scans[5].id, "site_01");
  for (std::size_t k = 0; k < 4; ++k) EXPECT_FALSE(scans[k].pose_known) << scans[k].id;
  EXPECT_EQ(scans[0].file, std::filesystem::path("in/a.pcd"));
  EXPECT_EQ(scans[4].scan, std::optional<std::size_t>(0));
  EXPECT_TRUE(scans[4].pose_known);
  EXPECT_TRUE(scans[4].T_world_scanner.translation().isApprox(Eigen::Vector3d(3, 4, 5)));
  EXPECT_TRUE(scans[5].pose_known);  // texgrid's writer gives every scan a pose (here identity)
  EXPECT_TRUE(scans[5].T_world_scanner.isApprox(Pose3::Identity()));
  // What it lists is a scans.yaml that reads back as it was.
  ASSERT_TRUE(write_scan_set(dir / "scans.yaml", folder->set).ok());
  auto set = read_scan_set(dir / "scans.yaml");
  ASSERT_TRUE(set) << set.error().message;
  ASSERT_EQ(set->scans.size(), 6u);
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_EQ(set->scans[k].id, scans[k].id);
    EXPECT_EQ(set->scans[k].pose_known, scans[k].pose_known) << scans[k].id;
    EXPECT_TRUE(set->scans[k].T_world_scanner.isApprox(scans[k].T_world_scanner)) << scans[k].id;
  }
  auto cloud = read_scan_cloud(*set, set->scans[1]);
  ASSERT_TRUE(cloud) << cloud.error().message;
  EXPECT_EQ(cloud->cloud.size(), c.size());
}

TEST(ScanFolder, SameStemsGetUniqueIds) {
  texgrid::testing::TempDir dir;
  const ColorCloud c = testing::small_cloud();
  ASSERT_TRUE(write_cloud(dir / "s.ply", c).ok());
  ASSERT_TRUE(write_cloud(dir / "s.pcd", c).ok());
  auto folder = list_scan_folder(dir.path(), dir.path());
  ASSERT_TRUE(folder) << folder.error().message;
  ASSERT_EQ(folder->set.scans.size(), 2u);
  EXPECT_EQ(folder->set.scans[0].id, "s");
  EXPECT_EQ(folder->set.scans[1].id, "s_2");
}

TEST(ScanFolder, BadInputsNameTheFile) {
  texgrid::testing::TempDir dir;
  auto none = list_scan_folder(dir.path(), dir.path());
  ASSERT_FALSE(none);
  EXPECT_THAT(none.error().message, HasSubstr("no point-cloud files"));
  auto missing = list_scan_folder(dir / "nope", dir.path());
  ASSERT_FALSE(missing);
  EXPECT_THAT(missing.error().message, HasSubstr("not a folder"));
  ASSERT_TRUE(write_cloud(dir / "good.ply", testing::small_cloud()).ok());
  texgrid::testing::write_text(dir / "broken.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nend_header\n1\n");
  auto broken = list_scan_folder(dir.path(), dir.path());
  ASSERT_FALSE(broken);
  EXPECT_EQ(broken.error().code, ErrorCode::kBadInput);
  EXPECT_THAT(broken.error().message, HasSubstr("broken.ply"));
}

}  // namespace
}  // namespace texgrid::formats
