#include "formats/cloud_io.hpp"

#include <gtest/gtest.h>

#include "testing/cloud_test_util.hpp"

namespace texgrid::formats {
namespace {

std::filesystem::path temp(const std::string& name) { return std::filesystem::path(::testing::TempDir()) / name; }

TEST(CloudIo, EveryExtensionRoundTripsThroughTheFileSystem) {
  const ColorCloud c = testing::small_cloud();
  for (const char* name : {"a.ply", "b.PCD", "c.xyz", "d.txt", "e.pts", "f.Csv"}) {
    const auto path = temp(std::string("cloud_io_") + name);
    ASSERT_TRUE(write_cloud(path, c).ok()) << name;
    auto r = read_cloud(path);
    ASSERT_TRUE(r.ok()) << r.error().message;
    testing::expect_same_cloud(c, r->cloud);
    EXPECT_FALSE(r->info.format.empty());
    std::filesystem::remove(path);
  }
}

TEST(CloudIo, UnknownExtensionAndMissingFile) {
  auto r = read_cloud("scan.rcp");  // ReCap: no reader
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("scan.rcp: unknown point-cloud extension '.rcp'"), std::string::npos);
  EXPECT_NE(r.error().message.find(".e57 .las .ptx"), std::string::npos);
  auto las = read_cloud("/nonexistent/scan.LAS");  // scanner formats dispatch by extension too
  ASSERT_FALSE(las.ok());
  EXPECT_EQ(las.error().message, "/nonexistent/scan.LAS: no such file");
  EXPECT_FALSE(write_cloud(temp("x.obj"), testing::small_cloud()).ok());
  auto missing = read_cloud("/nonexistent/scan.ply");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().message, "/nonexistent/scan.ply: no such file");
  EXPECT_EQ(missing.error().code, ErrorCode::kBadInput);
}

TEST(CloudIo, ProgressReachesOne) {
  const auto path = temp("cloud_io_progress.pcd");
  double last = -1;
  ASSERT_TRUE(write_cloud(path, testing::small_cloud(), [&](double f) { last = f; }).ok());
  EXPECT_EQ(last, 1.0);
  last = -1;
  ASSERT_TRUE(read_cloud(path, [&](double f) { last = f; }).ok());
  EXPECT_EQ(last, 1.0);
}

}  // namespace
}  // namespace texgrid::formats
