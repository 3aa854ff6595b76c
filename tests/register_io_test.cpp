// RGB-D folders, targets.yaml, and the `texgrid ingest rgbd` / `texgrid register` commands end to end.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include "formats/cloud_io.hpp"
#include "formats/rgbd_frames.hpp"
#include "formats/scan_set.hpp"
#include "formats/targets.hpp"
#include "pipeline/register/rgbd_ingest.hpp"
#include "testing/temp_dir.hpp"
#include "testing/register_fixtures.hpp"
#include "testing/texgrid_cli.hpp"

namespace texgrid {
namespace {
namespace fs = std::filesystem;
using texgrid::testing::slurp;
using texgrid::testing::TempDir;

void write_text(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

/// A 64x48 camera looking at a wall 2 m away (depth in mm), left column invalid, one pixel too far.
void write_frame_folder(const fs::path& dir, bool with_pose) {
  write_text(dir / "camera-intrinsics.txt", "50 0 32\n0 50 24\n0 0 1\n");
  cv::Mat depth(48, 64, CV_16UC1, cv::Scalar(2000));
  depth.col(0).setTo(0);
  depth.at<std::uint16_t>(10, 10) = 60000;
  cv::Mat color(48, 64, CV_8UC3, cv::Scalar(30, 20, 10));  // BGR
  ASSERT_TRUE(cv::imwrite((dir / "frame-000000.depth.png").string(), depth));
  ASSERT_TRUE(cv::imwrite((dir / "frame-000000.color.png").string(), color));
  if (with_pose) write_text(dir / "frame-000000.pose.txt", "1 0 0 0.5\n0 1 0 0\n0 0 1 1\n0 0 0 1\n");
}

TEST(RgbdFrames, FolderReadAndBackProjected) {
  const TempDir dir("register_io_rgbd");
  write_frame_folder(dir, true);
  auto folder = formats::list_rgbd_folder(dir);
  ASSERT_TRUE(folder.ok()) << folder.error().message;
  ASSERT_EQ(folder->frames.size(), 1U);
  EXPECT_DOUBLE_EQ(folder->intrinsics.fx, 50.0);
  auto frame = formats::read_rgbd_frame(folder->frames[0]);
  ASSERT_TRUE(frame.ok()) << frame.error().message;
  ASSERT_TRUE(frame->T_world_camera.has_value());
  EXPECT_NEAR(frame->T_world_camera->translation().x(), 0.5, 1e-12);
  auto scan = pipeline::rgbd_to_cloud(*frame, folder->intrinsics, {});
  ASSERT_TRUE(scan.ok()) << scan.error().message;
  EXPECT_EQ(scan->invalid_pixels, 48U);
  EXPECT_EQ(scan->out_of_range, 1U);
  EXPECT_EQ(scan->cloud.size(), 64U * 48U - 49U);
  EXPECT_EQ(scan->cloud.colors.front(), (formats::Rgb{10, 20, 30}));
  for (const auto& p : scan->cloud.points) EXPECT_FLOAT_EQ(p.z(), 2.0F);
  EXPECT_NEAR(scan->cloud.points.front().x(), (1 - 32) * 2.0 / 50.0, 1e-6);  // pixel (1, 0)
  pipeline::RgbdIngestConfig too_near;
  too_near.max_depth_m = 1.0;
  EXPECT_FALSE(pipeline::rgbd_to_cloud(*frame, folder->intrinsics, too_near).ok());
}

TEST(RgbdFrames, BadFoldersFailNamingTheFile) {
  const TempDir dir("register_io_rgbd_bad");
  auto missing = formats::list_rgbd_folder(dir);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("camera-intrinsics.txt"), std::string::npos);
  write_frame_folder(dir, false);
  write_text(dir / "frame-000000.pose.txt", "1 0 0 0\n0 1 0 0\n0 0 nan 0\n0 0 0 1\n");
  auto folder = formats::list_rgbd_folder(dir);
  ASSERT_TRUE(folder.ok());
  auto frame = formats::read_rgbd_frame(folder->frames[0]);
  ASSERT_FALSE(frame.ok());
  EXPECT_NE(frame.error().message.find("frame-000000.pose.txt"), std::string::npos) << frame.error().message;
  cv::imwrite((dir / "frame-000000.depth.png").string(), cv::Mat(48, 64, CV_8UC1, cv::Scalar(3)));
  fs::remove(dir / "frame-000000.pose.txt");
  frame = formats::read_rgbd_frame(formats::list_rgbd_folder(dir)->frames[0]);
  ASSERT_FALSE(frame.ok());
  EXPECT_NE(frame.error().message.find("16-bit"), std::string::npos) << frame.error().message;
}

TEST(Targets, FileReadAndErrorsNamed) {
  const TempDir dir("register_io_targets");
  write_text(dir / "t.yaml", "scans:\n  a: {T1: [1, 2, 3], T2: [0, 0, 1]}\n  b: {T1: [4, 5, 6]}\n");
  auto t = formats::read_targets(dir / "t.yaml");
  ASSERT_TRUE(t.ok()) << t.error().message;
  EXPECT_EQ(t->scans.at("a").size(), 2U);
  EXPECT_DOUBLE_EQ(t->scans.at("b").at("T1").z(), 6.0);
  write_text(dir / "bad.yaml", "scans:\n  a: {T1: [1, 2]}\n");
  auto bad = formats::read_targets(dir / "bad.yaml");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("T1"), std::string::npos) << bad.error().message;
  write_text(dir / "key.yaml", "scans:\n  a: {? [T1]: [1, 2, 3]}\n");
  auto key = formats::read_targets(dir / "key.yaml");
  ASSERT_FALSE(key.ok());
  EXPECT_NE(key.error().message.find("expected a plain key"), std::string::npos) << key.error().message;
}

/// Exit code of `texgrid ARGS`, its stdout in DIR/out.txt and stderr in DIR/err.txt.
int run(const std::string& args, const fs::path& dir) { return testing::run_texgrid(args, dir / "out.txt", dir / "err.txt"); }

/// Three stations of the synthetic room, the third far away from everything.
void write_scan_set(const fs::path& dir, bool with_lost_scan) {
  const auto room = test::make_room(0.06F);
  formats::ScanSet set;
  const std::vector<formats::Pose3> truth = {test::station(3, 3, 1.2, 0), test::station(4, 3.4, 1.2, 0.3)};
  fs::create_directories(dir / "scans");
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const auto file = fs::path("scans") / ("s" + std::to_string(k) + ".ply");
    ASSERT_TRUE(formats::write_cloud(dir / file, test::view_from(room, truth[k], 6.0, 0.002, k)).ok());
    set.scans.push_back({"s" + std::to_string(k), file, truth[k] * test::station(0.2, -0.1, 0, 0.05 * k)});
  }
  set.scans[0].T_world_scanner = truth[0];
  if (with_lost_scan) set.scans.push_back({"lost", set.scans[1].file, test::station(80, 80, 0, 0)});
  ASSERT_TRUE(formats::write_scan_set(dir / "scans.yaml", set).ok());
}

TEST(RegisterCommand, WritesRegisteredScanSetAndFailsNamingTheLostScan) {
  const TempDir dir("register_io_cli");
  write_scan_set(dir, true);
  EXPECT_EQ(run("register '" + (dir / "scans.yaml").string() + "' -o '" + (dir / "scans.yaml").string() + "'", dir), 2);
  EXPECT_EQ(run("register '" + (dir / "scans.yaml").string() + "' -o '" + (dir / "reg.yaml").string() + "' --voxel 0.1", dir), 3);
  EXPECT_NE(slurp(dir / "err.txt").find("scan lost"), std::string::npos) << slurp(dir / "err.txt");
  EXPECT_FALSE(fs::exists(dir / "reg.yaml"));
  ASSERT_EQ(run("-q register '" + (dir / "scans.yaml").string() + "' -o '" + (dir / "out/reg.yaml").string() +
                    "' --allow-partial --method icp --voxel 0.1",
                dir),
            0)
      << slurp(dir / "err.txt");
  auto reg = formats::read_scan_set(dir / "out/reg.yaml");
  ASSERT_TRUE(reg.ok()) << reg.error().message;
  ASSERT_EQ(reg->scans.size(), 2U);  // "lost" left out
  ASSERT_TRUE(reg->registration.has_value());
  EXPECT_EQ(reg->registration->method, "icp");
  EXPECT_EQ(reg->registration->scans.size(), 2U);
  EXPECT_LT(test::pose_error(test::station(4, 3.4, 1.2, 0.3), reg->scans[1].T_world_scanner).translation_m, 0.02);
  EXPECT_EQ(run("register '" + (dir / "scans.yaml").string() + "' -o x.yaml --method sift", dir), 1);
  EXPECT_EQ(run("register '" + (dir / "scans.yaml").string() + "' -o x.yaml --graph-partners -1", dir), 1);
}

TEST(IngestCommand, RgbdFolderBecomesAScanSet) {
  const TempDir dir("register_io_ingest");
  write_frame_folder(dir, true);
  ASSERT_EQ(run("-q ingest rgbd '" + dir.string() + "' -o '" + (dir / "set/scans.yaml").string() + "'", dir), 0)
      << slurp(dir / "err.txt");
  auto set = formats::read_scan_set(dir / "set/scans.yaml");
  ASSERT_TRUE(set.ok()) << set.error().message;
  ASSERT_EQ(set->scans.size(), 1U);
  EXPECT_NEAR(set->scans[0].T_world_scanner.translation().x(), 0.5, 1e-9);
  auto cloud = formats::read_cloud(set->resolve(set->scans[0]));
  ASSERT_TRUE(cloud.ok());
  EXPECT_EQ(cloud->cloud.size(), 64U * 48U - 49U);
  EXPECT_TRUE(cloud->cloud.has_colors());
  EXPECT_EQ(run("ingest rgbd '" + (dir / "nope").string() + "' -o '" + (dir / "x.yaml").string() + "'", dir), 2);
}

}  // namespace
}  // namespace texgrid
