// E57 reader and writer: round trips (floats, scaled integers at odd bit widths across packets,
// poses, grids, georeferenced origins), the encodings and states the writer does not produce
// (spherical coordinates, invalid states, color limits, constant fields, empty packets), and bad
// input: checksums, truncation, XML errors, counts beyond the file, broken packets.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "testing/cloud_test_util.hpp"
#include "testing/e57_bytes.hpp"
#include "formats/crc32c.hpp"
#include "formats/e57.hpp"
#include "testing/temp_dir.hpp"

namespace texgrid::formats {
namespace {

using testing::E57Bytes;
using testing::expect_error_mentions;
using testing::replaced;

std::string e57_of(const std::vector<E57WriteScan>& scans, const E57WriteOptions& options = {}) {
  std::ostringstream out;
  EXPECT_TRUE(write_e57(out, scans, options).ok());
  return out.str();
}

std::string e57_of(const ColorCloud& cloud, const E57WriteOptions& options = {}) {
  return e57_of({E57WriteScan{"test", &cloud}}, options);
}

Result<CloudRead> read(const std::string& bytes) {
  std::istringstream in(bytes);
  return read_e57(in, "t.e57");
}

/// A 2 m cube of n^3 points with colors and intensity, deterministic.
ColorCloud cube(int n) {
  ColorCloud c;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        c.points.emplace_back(2.f * i / n - 1.f, 2.f * j / n - 1.f, 2.f * k / n - 1.f);
        c.colors.push_back({std::uint8_t(i * 7), std::uint8_t(j * 11), std::uint8_t(k * 13)});
        c.intensity.push_back(float(i + j + k));
      }
  return c;
}

TEST(Crc32c, KnownVectors) {
  const std::string s = "123456789";
  EXPECT_EQ(crc32c(reinterpret_cast<const unsigned char*>(s.data()), s.size()), 0xE3069283u);
  const std::string zeros(32, '\0');
  EXPECT_EQ(crc32c(reinterpret_cast<const unsigned char*>(zeros.data()), zeros.size()), 0x8A9136AAu);
}

TEST(E57, RoundTripFloatsColorIntensity) {
  const ColorCloud cloud = testing::small_cloud(true, false, true);
  const std::string bytes = e57_of(cloud);
  EXPECT_EQ(bytes.size() % 1024, 0u);
  auto r = read(bytes);
  ASSERT_TRUE(r.ok()) << r.error().message;
  testing::expect_same_cloud(cloud, r->cloud);
  EXPECT_EQ(r->info.declared_points, 4u);
  EXPECT_EQ(r->info.format, "e57");
}

TEST(E57, ScaledIntegersAtOddWidthsSpanPackets) {
  const ColorCloud cloud = cube(12);  // 1728 points
  E57WriteOptions o;
  o.integer_step_m = 1e-4;  // 2 m / 0.1 mm: 15-bit coordinates
  o.packet_records = 101;   // records of every stream cross packet boundaries
  std::istringstream in(e57_of(cloud, o));
  auto r = read_e57_scan(in, "t.e57", 0);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->read.cloud.size(), cloud.size());
  for (int a = 0; a < 3; ++a) EXPECT_NE(r->scan.encodings[a].find("scaled integer"), std::string::npos) << r->scan.encodings[a];
  EXPECT_NE(r->scan.encodings[0].find("15 bits"), std::string::npos) << r->scan.encodings[0];
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    EXPECT_LE((r->read.cloud.points[i] - cloud.points[i]).cwiseAbs().maxCoeff(), 0.5e-4 + 1e-6) << i;
    EXPECT_EQ(r->read.cloud.colors[i], cloud.colors[i]) << i;
    EXPECT_EQ(r->read.cloud.intensity[i], cloud.intensity[i]) << i;
  }
}

TEST(E57, ScansWithPosesAndGrid) {
  const ColorCloud a = cube(3), b = testing::small_cloud(false);
  Pose3 Ta = Pose3::Identity(), Tb = Pose3::Identity();
  Ta.translation() = Eigen::Vector3d(1, 2, 3);
  Tb.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  std::vector<std::uint32_t> grid(a.size());
  for (std::uint32_t i = 0; i < grid.size(); ++i) grid[i] = (i * 7) % 27;  // a permutation of the 3 x 9 cells
  const std::string bytes = e57_of({{"a", &a, Ta, 3, 9, &grid}, {"b", &b, Tb}});
  std::istringstream in(bytes);
  auto info = read_e57_info(in, "t.e57");
  ASSERT_TRUE(info.ok()) << info.error().message;
  ASSERT_EQ(info->scans.size(), 2u);
  EXPECT_EQ(info->scans[0].name, "a");
  EXPECT_EQ(info->scans[0].rows, 3u);
  EXPECT_EQ(info->scans[0].columns, 9u);
  EXPECT_TRUE(info->scans[0].has_color);
  EXPECT_FALSE(info->scans[1].has_color);
  EXPECT_TRUE(info->scans[1].T_file_scan.isApprox(Tb, 1e-12));
  std::istringstream in0(bytes);
  auto s0 = read_e57_scan(in0, "t.e57", 0);
  ASSERT_TRUE(s0.ok()) << s0.error().message;
  EXPECT_EQ(s0->read.grid, grid);
  EXPECT_EQ(s0->read.info.width, 9u);
  EXPECT_EQ(s0->read.info.height, 3u);
  testing::expect_same_cloud(a, s0->read.cloud);  // the scan's own frame
  auto all = read(bytes);
  ASSERT_TRUE(all.ok()) << all.error().message;
  ASSERT_EQ(all->cloud.size(), a.size() + b.size());
  EXPECT_FALSE(all->cloud.has_colors());  // not every scan has color: merged without
  EXPECT_TRUE(all->grid.empty());
  EXPECT_TRUE(all->cloud.points[0].isApprox((Ta * a.points[0].cast<double>()).cast<float>()));
  EXPECT_TRUE(all->cloud.points[a.size() + 1].isApprox((Tb * b.points[1].cast<double>()).cast<float>(), 1e-6f));
  std::istringstream in2(bytes);
  auto missing = read_e57_scan(in2, "t.e57", 2);
  ASSERT_FALSE(missing.ok());
  expect_error_mentions(missing.error().message, {"t.e57", "no scan 2", "2 scans"});
}

TEST(E57, GeoreferencedOriginIsKept) {
  ColorCloud cloud = cube(4);
  cloud.origin = Eigen::Vector3d(637300.0, 851200.0, 500.0);
  auto r = read(e57_of(cloud));
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->cloud.origin, cloud.origin);
  testing::expect_same_cloud(cloud, r->cloud);
}

TEST(E57, SphericalCoordinatesAndInvalidStates) {
  ColorCloud polar;  // (range, azimuth, elevation) stored in the x, y, z fields, then renamed
  polar.points = {{2.f, 0.f, 0.f}, {1.f, float(M_PI / 2), 0.f}, {3.f, 0.f, float(M_PI / 2)}, {5.f, 1.f, 1.f}};
  std::vector<std::uint32_t> state = {0, 0, 0, 2};  // columnIndex renamed to sphericalInvalidState
  E57Bytes e(e57_of({{"s", &polar, Pose3::Identity(), 1, 4, &state}}));
  std::string xml = e.xml();
  for (const auto& [from, to] : {std::pair{"cartesianX", "sphericalRange"}, {"cartesianY", "sphericalAzimuth"},
                                 {"cartesianZ", "sphericalElevation"}, {"<columnIndex", "<sphericalInvalidState"},
                                 {"</columnIndex", "</sphericalInvalidState"}})
    xml = replaced(xml, from, to);
  e.set_xml(xml);
  auto r = read(e.file());
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->cloud.size(), 3u);
  EXPECT_EQ(r->info.dropped_invalid, 1u);
  EXPECT_TRUE(r->cloud.points[0].isApprox(Eigen::Vector3f(2, 0, 0)));
  EXPECT_LT((r->cloud.points[1] - Eigen::Vector3f(0, 1, 0)).norm(), 1e-6f);
  EXPECT_LT((r->cloud.points[2] - Eigen::Vector3f(0, 0, 3)).norm(), 1e-6f);
  EXPECT_TRUE(r->grid.empty());  // rowIndex alone is no grid; it is a constant (0-bit) field here
}

TEST(E57, ColorLimitsNormalizeTo8Bits) {
  ColorCloud c = testing::small_cloud(true);
  E57Bytes e(e57_of(c));
  std::string xml = e.xml();
  for (const char* channel : {"Red", "Green", "Blue"})
    xml = replaced(xml, fmt::format("<color{}Maximum type=\"Integer\">255<", channel),
                   fmt::format("<color{}Maximum type=\"Integer\">1023<", channel));  // 10-bit limits, 8-bit packing
  e.set_xml(xml);
  auto r = read(e.file());
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->cloud.colors[0], (Rgb{64, 0, 0}));  // 255 of 1023
  EXPECT_EQ(r->cloud.colors[3], (Rgb{3, 8, 14}));  // 12, 34, 56 of 1023
}

TEST(E57, EmptyAndIndexPacketsAreSkipped) {
  const ColorCloud c = cube(5);
  E57Bytes e(e57_of(c));
  const std::uint64_t section = 48, data = E57Bytes::logical_of(e.get_u64(section + 16));
  e.insert(data, std::string("\x02\x00\x07\x00\x00\x00\x00\x00", 8));  // an empty packet of 8 bytes first
  e.put_u64(section + 8, e.get_u64(section + 8) + 8);
  auto r = read(e.file());
  ASSERT_TRUE(r.ok()) << r.error().message;
  testing::expect_same_cloud(c, r->cloud);
}

TEST(E57, BadChecksumNamesThePage) {
  std::string bytes = e57_of(cube(20));  // 8000 points: many pages
  bytes[3 * 1024 + 100] ^= 0x40;
  auto r = read(bytes);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kBadInput);
  expect_error_mentions(r.error().message, {"t.e57", "CRC-32C", "byte offset 3072"});
}

TEST(E57, TruncatedAndForeignFilesAreRefused) {
  const std::string bytes = e57_of(cube(8));
  auto cut = read(bytes.substr(0, bytes.size() - 1024));
  ASSERT_FALSE(cut.ok());
  expect_error_mentions(cut.error().message, {"t.e57", "byte offset 16", "truncated"});
  auto half = read(bytes.substr(0, bytes.size() - 10));
  ASSERT_FALSE(half.ok());
  auto foreign = read(std::string(2048, 'x'));
  ASSERT_FALSE(foreign.ok());
  expect_error_mentions(foreign.error().message, {"not an E57 file"});
  auto tiny = read("ASTM-E57");
  ASSERT_FALSE(tiny.ok());
  expect_error_mentions(tiny.error().message, {"48-byte"});
}

TEST(E57, XmlErrorsNameTheLine) {
  E57Bytes e(e57_of(cube(3)));
  e.set_xml(replaced(e.xml(), "</data3D>", "</data3X>"));
  auto r = read(e.file());
  ASSERT_FALSE(r.ok());
  expect_error_mentions(r.error().message, {"t.e57", "XML line"});
  E57Bytes f(e57_of(cube(3)));
  f.set_xml(replaced(f.xml(), "precision=\"single\"", "precision=\"half\""));
  auto p = read(f.file());
  ASSERT_FALSE(p.ok());
  expect_error_mentions(p.error().message, {"XML line", "cartesianX", "half"});
}

TEST(E57, CountBeyondTheFileIsRefusedBeforeAllocation) {
  E57Bytes e(e57_of(cube(3)));
  e.set_xml(replaced(e.xml(), "recordCount=\"27\"", "recordCount=\"1000000000000\""));
  auto r = read(e.file());
  ASSERT_FALSE(r.ok());
  expect_error_mentions(r.error().message, {"t.e57", "scan 0", "recordCount 1000000000000", "byte offset 48"});
  E57Bytes f(e57_of(cube(3)));
  f.set_xml(replaced(f.xml(), "recordCount=\"27\"", "recordCount=\"29\""));  // fits the section's size, not its packets
  auto g = read(f.file());
  ASSERT_FALSE(g.ok());
  expect_error_mentions(g.error().message, {"ends after 27 of 29 records"});
}

TEST(E57, BrokenPacketsAreErrors) {
  E57Bytes e(e57_of(cube(3)));
  const std::uint64_t data = E57Bytes::logical_of(e.get_u64(48 + 16));
  e.logical()[data] = 7;  // packet type
  auto r = read(e.file());
  ASSERT_FALSE(r.ok());
  expect_error_mentions(r.error().message, {"unknown packet type 7"});
  E57Bytes f(e57_of(cube(3)));
  f.logical()[data + 4] = 2;  // bytestream count
  auto s = read(f.file());
  ASSERT_FALSE(s.ok());
  expect_error_mentions(s.error().message, {"2 bytestreams", "7 fields"});
  E57Bytes g(e57_of(cube(3)));
  g.logical()[48] = 0;  // section id: a blob, not a compressed vector
  auto t = read(g.file());
  ASSERT_FALSE(t.ok());
  expect_error_mentions(t.error().message, {"section id 0"});
}

TEST(E57, ZeroPointsAndNoScans) {
  const ColorCloud empty;
  auto r = read(e57_of(empty));
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_TRUE(r->cloud.empty());
  auto none = read(e57_of(std::vector<E57WriteScan>{}));
  ASSERT_TRUE(none.ok()) << none.error().message;
  EXPECT_TRUE(none->cloud.empty());
}

TEST(E57, WritesAtomicallyThroughThePath) {
  texgrid::testing::TempDir dir("e57");
  const ColorCloud c = cube(4);
  ASSERT_TRUE(write_e57(dir / "c.e57", c).ok());
  auto r = read_e57(dir / "c.e57");
  ASSERT_TRUE(r.ok()) << r.error().message;
  testing::expect_same_cloud(c, r->cloud);
  auto missing = read_e57(dir / "none.e57");
  ASSERT_FALSE(missing.ok());
  expect_error_mentions(missing.error().message, {"none.e57", "no such file"});
}

}  // namespace
}  // namespace texgrid::formats
