// PTX reader: several scans with and without color, the registration transform (row-vector
// convention), the column-major grid, no-return cells, and errors that name the line.
#include <gtest/gtest.h>

#include <sstream>

#include "testing/cloud_test_util.hpp"
#include "formats/ptx.hpp"

namespace texgrid::formats {
namespace {

using testing::expect_error_mentions;

// Scan 1: 2 columns x 2 rows, rotated 90 degrees about z and moved by (10, 20, 30), with color;
// scan 2: 1 x 2, identity, with color, one cell without return.
const char* const kTwoScans =
    "2\n2\n10 20 30\n0 1 0\n-1 0 0\n0 0 1\n"
    "0 1 0 0\n-1 0 0 0\n0 0 1 0\n10 20 30 1\n"
    "1 0 0 0.5 255 0 0\n0 0 0 0.5 0 0 0\n2 0 0 0.25 0 255 0\n0 3 0 1 0 0 255\n"
    "1\n2\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n"
    "5 5 5 0.1 1 2 3\n0 0 0 0 0 0 0\n";

TEST(Ptx, ScansStreamInTheirOwnFrames) {
  std::istringstream in(kTwoScans);
  std::vector<PtxScan> scans;
  const Status st = read_ptx_scans(in, "t.ptx", [&](PtxScan&& s) {
    scans.push_back(std::move(s));
    return Status{};
  });
  ASSERT_TRUE(st.ok()) << st.error().message;
  ASSERT_EQ(scans.size(), 2u);
  const auto& a = scans[0];
  EXPECT_EQ(a.info.columns, 2u);
  EXPECT_EQ(a.info.rows, 2u);
  EXPECT_TRUE(a.info.has_color);
  EXPECT_EQ(a.read.cloud.size(), 3u);
  EXPECT_EQ(a.read.info.dropped_invalid, 1u);
  EXPECT_EQ(a.read.grid, (std::vector<std::uint32_t>{0, 1, 3}));  // cells (row 0, col 0), (0, 1), (1, 1)
  EXPECT_EQ(a.read.cloud.colors[2], (Rgb{0, 0, 255}));
  EXPECT_EQ(a.read.cloud.intensity[1], 0.25f);
  EXPECT_TRUE(a.info.T_world_scan.translation().isApprox(Eigen::Vector3d(10, 20, 30)));
  // the first transform row is the image of the scanner's x axis: +y of the world
  EXPECT_TRUE((a.info.T_world_scan.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_EQ(scans[1].read.cloud.size(), 1u);
}

TEST(Ptx, ReadCloudAppliesTheTransforms) {
  std::istringstream in(kTwoScans);
  auto r = read_ptx(in, "t.ptx");
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->cloud.size(), 4u);
  EXPECT_EQ(r->info.dropped_invalid, 2u);
  EXPECT_EQ(r->info.declared_points, 6u);
  EXPECT_TRUE(r->grid.empty());  // two scans: no single grid
  EXPECT_TRUE(r->cloud.points[0].isApprox(Eigen::Vector3f(10, 21, 30)));  // (1, 0, 0) rotated onto +y, moved
  EXPECT_TRUE(r->cloud.points[2].isApprox(Eigen::Vector3f(7, 20, 30)));   // (0, 3, 0) onto -x
  EXPECT_TRUE(r->cloud.points[3].isApprox(Eigen::Vector3f(5, 5, 5)));
}

TEST(Ptx, GeoreferencedPointsGetALocalOrigin) {
  std::istringstream in("1\n2\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n"
                        "637012.24 849028.31 431.66 0.5\n637012.29 849028.36 431.71 0.5\n");
  auto r = read_ptx(in, "t.ptx");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->cloud.origin, Eigen::Vector3d(637000, 849000, 400));
  EXPECT_NEAR(r->cloud.points[1].x() - r->cloud.points[0].x(), 0.05, 1e-5);
  EXPECT_FALSE(r->cloud.has_colors());
}

TEST(Ptx, ErrorsNameTheLine) {
  const auto error_of = [](const std::string& text) {
    std::istringstream in(text);
    auto r = read_ptx(in, "t.ptx");
    return r.ok() ? std::string() : r.error().message;
  };
  const std::string header = "1\n2\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n";
  expect_error_mentions(error_of(header + "1 2 3 0.5\n"), {"t.ptx", "line 12", "file ends"});
  expect_error_mentions(error_of(header + "1 2 3 0.5\n1 2\n"), {"line 12", "2 values"});
  expect_error_mentions(error_of(header + "1 2 3 0.5\n1 2 3 0.5 1 2 3\n"), {"line 12", "7 values", "first point had 4"});
  expect_error_mentions(error_of(header + "1 2 x 0.5\n"), {"line 11", "'x'"});
  expect_error_mentions(error_of("1\n2\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n2 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n"),
                        {"not orthonormal"});
  expect_error_mentions(error_of("-4\n2\n"), {"line 1", "-4 columns"});
  expect_error_mentions(error_of("100000\n100000\n"), {"line 1"});
  expect_error_mentions(error_of("2\n"), {"line 2", "row count"});
}

}  // namespace
}  // namespace texgrid::formats
