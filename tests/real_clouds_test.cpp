// Real PCD files recorded by others (testing::real_data()), read by texgrid and by PCL: the same
// points, bounds and colors. Our writers' output is read back by PCL as well.
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>

#include <filesystem>

#include "formats/cloud_io.hpp"
#include "formats/pcd.hpp"
#include "formats/ply.hpp"
#include "testing/data_paths.hpp"

namespace texgrid::formats {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> real_pcds(const std::string& folder) {
  std::vector<fs::path> files;
  const fs::path dir = texgrid::testing::real_data(folder);
  if (!fs::is_directory(dir)) return files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".pcd") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

/// Our cloud holds PCL's finite points in PCL's order, with the same colors; `tol` 0 for binary.
template <class PointT>
void expect_matches_pcl(const CloudRead& ours, const pcl::PointCloud<PointT>& theirs, float tol) {
  std::size_t k = 0;
  for (const auto& p : theirs.points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    ASSERT_LT(k, ours.cloud.size());
    const Eigen::Vector3f& q = ours.cloud.points[k];
    ASSERT_NEAR(q.x(), p.x, tol) << "point " << k;
    ASSERT_NEAR(q.y(), p.y, tol) << "point " << k;
    ASSERT_NEAR(q.z(), p.z, tol) << "point " << k;
    if constexpr (std::is_same_v<PointT, pcl::PointXYZRGBA>) {
      ASSERT_EQ(ours.cloud.colors[k], (Rgb{p.r, p.g, p.b})) << "color " << k;
    }
    ++k;
  }
  EXPECT_EQ(k, ours.cloud.size());
  EXPECT_EQ(ours.info.dropped_nonfinite, theirs.size() - k);
  EXPECT_EQ(ours.info.width, theirs.width);
  EXPECT_EQ(ours.info.height, theirs.height);
}

void check_folder(const std::string& folder, bool rgba, std::size_t min_points) {
  const auto files = real_pcds(folder);
  if (files.empty()) GTEST_SKIP() << "no real data in " << texgrid::testing::real_data(folder);
  for (const auto& path : files) {
    SCOPED_TRACE(path.string());
    auto ours = read_pcd(path);
    ASSERT_TRUE(ours.ok()) << ours.error().message;
    EXPECT_GE(ours->cloud.size(), min_points);
    EXPECT_EQ(ours->cloud.has_colors(), rgba);
    const float tol = ours->info.format == "pcd ascii" ? 1e-6f : 0.f;
    if (rgba) {
      pcl::PointCloud<pcl::PointXYZRGBA> theirs;
      ASSERT_EQ(pcl::io::loadPCDFile(path.string(), theirs), 0);
      expect_matches_pcl(*ours, theirs, tol);
    } else {
      pcl::PointCloud<pcl::PointXYZ> theirs;
      ASSERT_EQ(pcl::io::loadPCDFile(path.string(), theirs), 0);
      expect_matches_pcl(*ours, theirs, tol);
    }
  }
}

TEST(RealClouds, KinectFramesOrganizedCompressedRgba) { check_folder("pcl_kinect_frames", true, 100000); }
TEST(RealClouds, RoomScansCompressedXyz) { check_folder("pcl_room_scans", false, 100000); }
TEST(RealClouds, MrptKinectViewsAsciiRgba) { check_folder("mrpt_pbmap_kinect4", true, 10000); }

TEST(RealClouds, PclReadsWhatWeWrite) {
  const auto files = real_pcds("pcl_kinect_frames");
  if (files.empty()) GTEST_SKIP() << "no real data";
  auto ours = read_pcd(files.front());
  ASSERT_TRUE(ours.ok()) << ours.error().message;
  const auto dir = fs::path(::testing::TempDir());
  for (const char* name : {"real_roundtrip.ply", "real_roundtrip.pcd"}) {
    const auto path = dir / name;
    ASSERT_TRUE(write_cloud(path, ours->cloud).ok());
    pcl::PointCloud<pcl::PointXYZRGBA> theirs;
    const int rc = fs::path(name).extension() == ".ply" ? pcl::io::loadPLYFile(path.string(), theirs)
                                                        : pcl::io::loadPCDFile(path.string(), theirs);
    ASSERT_EQ(rc, 0) << name;
    CloudRead expected = *ours;
    expected.info.width = expected.cloud.size();
    expected.info.height = 1;
    expected.info.dropped_nonfinite = 0;
    expect_matches_pcl(expected, theirs, 0.f);
    fs::remove(path);
  }
}

}  // namespace
}  // namespace texgrid::formats
