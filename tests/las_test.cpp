// LAS reader and writer: round trips (format 7 with color, 6 without), the georeferencing offset
// kept through the local origin, hand-made LAS 1.2 records (format 3, 16-bit color, extra bytes,
// a VLR), 8-bit values in 16-bit fields, and bad input: LAZ, truncated points, broken VLRs.
#include <gtest/gtest.h>

#include <sstream>

#include "testing/cloud_test_util.hpp"
#include "formats/las.hpp"
#include "testing/temp_dir.hpp"

namespace texgrid::formats {
namespace {

using testing::bytes_of;
using testing::expect_error_mentions;

std::string las_of(const ColorCloud& cloud) {
  std::ostringstream out;
  EXPECT_TRUE(write_las(out, cloud).ok());
  return out.str();
}

Result<CloudRead> read(const std::string& bytes) {
  std::istringstream in(bytes);
  return read_las(in, "t.las");
}

/// A LAS 1.2 file, point format 3 plus `extra` bytes per record, one VLR, points (X, Y, Z) as
/// integers at scale 0.01 and offset (1000, 2000, 0), colors as given (16-bit fields).
std::string las12(const std::vector<std::array<std::int32_t, 3>>& xyz, const std::vector<std::array<std::uint16_t, 3>>& rgb,
                  std::size_t extra = 0, int format_byte = 3) {
  const std::size_t record = 34 + extra, vlr = 54 + 10;
  std::string h(227, '\0');
  h.replace(0, 4, "LASF");
  h[24] = 1;
  h[25] = 2;
  h.replace(94, 2, bytes_of<std::uint16_t>(227));
  h.replace(96, 4, bytes_of<std::uint32_t>(std::uint32_t(227 + vlr)));
  h.replace(100, 4, bytes_of<std::uint32_t>(1));
  h[104] = static_cast<char>(format_byte);
  h.replace(105, 2, bytes_of<std::uint16_t>(std::uint16_t(record)));
  h.replace(107, 4, bytes_of<std::uint32_t>(std::uint32_t(xyz.size())));
  for (int a = 0; a < 3; ++a) {
    const double offset = a == 0 ? 1000.0 : a == 1 ? 2000.0 : 0.0;
    double lo = 1e300, hi = -1e300;
    for (const auto& p : xyz) lo = std::min(lo, p[a] * 0.01 + offset), hi = std::max(hi, p[a] * 0.01 + offset);
    h.replace(131 + 8 * a, 8, bytes_of(0.01));
    h.replace(155 + 8 * a, 8, bytes_of(offset));
    h.replace(179 + 16 * a, 8, bytes_of(hi));
    h.replace(187 + 16 * a, 8, bytes_of(lo));
  }
  std::string v(54, '\0');
  v.replace(2, 15, "LASF_Projection");
  v.replace(18, 2, bytes_of<std::uint16_t>(34735));
  v.replace(20, 2, bytes_of<std::uint16_t>(10));
  h += v + std::string(10, '\x01');
  for (std::size_t i = 0; i < xyz.size(); ++i) {
    std::string r(record, '\0');
    for (int a = 0; a < 3; ++a) r.replace(4 * a, 4, bytes_of(xyz[i][a]));
    r.replace(12, 2, bytes_of<std::uint16_t>(std::uint16_t(100 + i)));
    for (int k = 0; k < 3; ++k) r.replace(28 + 2 * k, 2, bytes_of(rgb[i][k]));
    h += r;
  }
  return h;
}

TEST(Las, RoundTripFormat7And6) {
  ColorCloud c = testing::small_cloud(true, false, true);
  c.intensity = {0.f, 1.f, 100.f, 65535.f};
  auto r = read(las_of(c));
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->info.format, "las 1.4 point format 7");
  ASSERT_EQ(r->cloud.size(), c.size());
  // the 12 km extent puts the reading's origin at the bounds' centre: compare file coordinates
  EXPECT_EQ(r->cloud.origin, Eigen::Vector3d(0, 0, 6200));
  for (std::size_t i = 0; i < c.size(); ++i) {
    const Eigen::Vector3d file = r->cloud.origin + r->cloud.points[i].cast<double>();
    EXPECT_LE((file - c.points[i].cast<double>()).cwiseAbs().maxCoeff(), 1e-3) << i;  // 0.1 mm steps, float noise at 12 km
    EXPECT_EQ(r->cloud.colors[i], c.colors[i]) << i;
    EXPECT_EQ(r->cloud.intensity[i], c.intensity[i]) << i;
  }
  const ColorCloud plain = testing::small_cloud(false);
  auto p = read(las_of(plain));
  ASSERT_TRUE(p.ok()) << p.error().message;
  EXPECT_EQ(p->info.format, "las 1.4 point format 6");
  EXPECT_FALSE(p->cloud.has_colors());
}

TEST(Las, GeoreferencedOffsetIsKept) {
  ColorCloud c;
  c.origin = Eigen::Vector3d(630000.0, 4830000.0, 100.0);
  for (int i = 0; i < 50; ++i) c.points.emplace_back(0.05f * i, -0.05f * i, 0.01f * i);  // 5 cm steps kept exactly
  const std::string bytes = las_of(c);
  std::istringstream in(bytes);
  auto info = read_las_info(in, "t.las");
  ASSERT_TRUE(info.ok()) << info.error().message;
  EXPECT_EQ(info->offset, c.origin);
  EXPECT_DOUBLE_EQ(info->scale.x(), 1e-4);
  EXPECT_DOUBLE_EQ(info->min.x(), 630000.0);
  auto r = read(bytes);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->cloud.origin, c.origin);
  for (std::size_t i = 0; i < c.size(); ++i) EXPECT_LE((r->cloud.points[i] - c.points[i]).norm(), 1e-6f) << i;
}

TEST(Las, HandMadeFormat3WithExtraBytesAndVlr) {
  const std::string bytes = las12({{0, 0, 0}, {150, -250, 1234}}, {{65535, 0, 32768}, {257, 514, 65280}}, 5);
  std::istringstream in(bytes);
  auto info = read_las_info(in, "t.las");
  ASSERT_TRUE(info.ok()) << info.error().message;
  EXPECT_EQ(info->crs, "GeoTIFF");
  EXPECT_EQ(info->extra_bytes, 5u);
  EXPECT_EQ(info->vlr_count, 1u);
  auto r = read(bytes);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->cloud.size(), 2u);
  EXPECT_EQ(r->cloud.origin, Eigen::Vector3d(1000, 2000, 0));  // the header's bounds lie within 1 km of its offset
  EXPECT_TRUE((r->cloud.origin.cast<float>() + r->cloud.points[1]).isApprox(Eigen::Vector3f(1001.5f, 1997.5f, 12.34f)));
  EXPECT_EQ(r->cloud.colors[0], (Rgb{255, 0, 128}));  // 16-bit values scaled
  EXPECT_EQ(r->cloud.colors[1], (Rgb{1, 2, 254}));
  EXPECT_EQ(r->cloud.intensity[1], 101.f);
  auto eight = read(las12({{0, 0, 0}}, {{200, 17, 3}}));
  ASSERT_TRUE(eight.ok()) << eight.error().message;
  EXPECT_EQ(eight->cloud.colors[0], (Rgb{200, 17, 3}));  // 8-bit values in 16-bit fields stay
}

TEST(Las, LazIsRefusedWithHowToDecompress) {
  auto r = read(las12({{0, 0, 0}}, {{1, 2, 3}}, 0, 3 | 0x80));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kBadInput);
  expect_error_mentions(r.error().message, {"t.las", "LAZ", "laszip", "pdal translate"});
}

TEST(Las, BadInputNamesTheByteOffset) {
  const std::string good = las12({{0, 0, 0}, {1, 1, 1}}, {{1, 2, 3}, {4, 5, 6}});
  auto cut = read(good.substr(0, good.size() - 3));
  ASSERT_FALSE(cut.ok());
  expect_error_mentions(cut.error().message, {"t.las", "truncated", "2 points", "byte offset 291"});
  std::string huge = good;
  huge.replace(107, 4, bytes_of<std::uint32_t>(4000000000u));
  auto h = read(huge);
  ASSERT_FALSE(h.ok());
  expect_error_mentions(h.error().message, {"4000000000 points"});
  std::string vlr = good;
  vlr.replace(227 + 20, 2, bytes_of<std::uint16_t>(5000));
  auto v = read(vlr);
  ASSERT_FALSE(v.ok());
  expect_error_mentions(v.error().message, {"VLR 0", "point data"});
  auto sig = read(std::string(400, 'L'));
  ASSERT_FALSE(sig.ok());
  expect_error_mentions(sig.error().message, {"not a LAS file"});
  std::string fmt11 = good;
  fmt11[104] = 11;
  auto f = read(fmt11);
  ASSERT_FALSE(f.ok());
  expect_error_mentions(f.error().message, {"byte offset 104", "format 11"});
  auto tiny = read("LASF");
  ASSERT_FALSE(tiny.ok());
  expect_error_mentions(tiny.error().message, {"too short"});
}

TEST(Las, NonFinitePointsCannotBeWritten) {
  ColorCloud c = testing::small_cloud(false);
  c.points[2].x() = std::nanf("");
  std::ostringstream out;
  const Status st = write_las(out, c);
  ASSERT_FALSE(st.ok());
  expect_error_mentions(st.error().message, {"point 2"});
}

}  // namespace
}  // namespace texgrid::formats
