// The shared E57, LAS and PTX files (other projects' test data, ../shared/data/real/scanner_formats)
// read with the counts, fields and color their headers declare, or are refused with an error naming
// the file and the place. Where web-e57 (the cry-inc e57 reader as WebAssembly, third_party/npm) and
// node are installed, every shared E57 file and one texgrid writes are also read by it and compared
// point by point. Tests skip without the shared data (or without node and web-e57).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "testing/data_paths.hpp"
#include "testing/cloud_test_util.hpp"
#include "formats/cloud_io.hpp"
#include "formats/e57.hpp"
#include "formats/las.hpp"
#include "formats/ptx.hpp"
#include "formats/xyz.hpp"
#include "testing/temp_dir.hpp"

namespace texgrid::formats {
namespace {

namespace fs = std::filesystem;
using testing::expect_error_mentions;

const fs::path kData = texgrid::testing::real_data("scanner_formats");
const fs::path kWebE57 = fs::path(TEXGRID_SOURCE_DIR) / "third_party" / "npm" / "node_modules" / "web-e57";

#define REQUIRE_DATA()                                                                   \
  if (!fs::exists(kData)) GTEST_SKIP() << "no shared scanner data at " << kData.string()

struct Expected {
  const char* file;
  std::size_t points, invalid;
  bool color, intensity;
};

TEST(ScannerFormatsReal, E57FilesReadWithTheirDeclaredCounts) {
  REQUIRE_DATA();
  const Expected files[] = {{"ColouredCubeFloat.e57", 7680, 0, true, false}, {"bunnyInt19.e57", 30571, 0, false, false},
                            {"tinyCartesianFloatRgb.e57", 2090, 0, true, false}, {"tiny_spherical.e57", 180, 180, false, false},
                            {"tiny_pc_and_images.e57", 2, 0, false, false}, {"scaled_integer_intensity.e57", 2, 0, false, true},
                            {"A_B.e57", 6, 0, true, true}, {"ZeroPoints.e57", 0, 0, false, false}, {"empty.e57", 0, 0, false, false}};
  for (const auto& e : files) {
    auto r = read_cloud(kData / "e57" / e.file);
    ASSERT_TRUE(r.ok()) << e.file << ": " << r.error().message;
    EXPECT_EQ(r->cloud.size(), e.points) << e.file;
    EXPECT_EQ(r->info.declared_points, e.points + e.invalid) << e.file;  // the XML's recordCounts
    EXPECT_EQ(r->info.dropped_invalid, e.invalid) << e.file;
    EXPECT_EQ(r->cloud.has_colors(), e.color) << e.file;
    EXPECT_EQ(r->cloud.has_intensity(), e.intensity) << e.file;
    EXPECT_TRUE(r->cloud.valid()) << e.file;
  }
}

TEST(ScannerFormatsReal, E57HeadersScansAndImages) {
  REQUIRE_DATA();
  auto bunny = read_e57_info(kData / "e57" / "bunnyInt19.e57");
  ASSERT_TRUE(bunny.ok()) << bunny.error().message;
  ASSERT_EQ(bunny->scans.size(), 1u);
  EXPECT_EQ(bunny->scans[0].encodings[0], "scaled integer 19 bits x 1e-06");
  EXPECT_EQ(bunny->scans[0].fields.back(), "cartesianInvalidState");
  auto bunny_points = read_cloud(kData / "e57" / "bunnyInt19.e57");
  ASSERT_TRUE(bunny_points.ok());
  const auto b = compute_bounds(bunny_points->cloud);  // the file's own cartesianBounds
  EXPECT_NEAR(b.min.x(), -0.094689, 1e-6);
  EXPECT_NEAR(b.max.y(), 0.187321, 1e-6);
  auto ab = read_e57_info(kData / "e57" / "A_B.e57");
  ASSERT_TRUE(ab.ok());
  ASSERT_EQ(ab->scans.size(), 2u);
  EXPECT_EQ(ab->scans[1].name, "A4 - Cloud");
  EXPECT_EQ(ab->scans[1].declared_points, 4u);
  ASSERT_TRUE(ab->scans[1].intensity_limits);
  EXPECT_NEAR((*ab->scans[1].intensity_limits)[1], 257.896, 1e-3);
  auto images = read_e57_info(kData / "e57" / "tiny_pc_and_images.e57");
  ASSERT_TRUE(images.ok());
  ASSERT_EQ(images->images.size(), 4u);
  EXPECT_EQ(images->images[0].representation, "visualReference");
  EXPECT_EQ(images->images[0].image_type, "jpeg");
  EXPECT_EQ(images->images[1].representation, "spherical");
  EXPECT_TRUE(images->images[1].has_pose);
  EXPECT_TRUE(images->images[1].T_file_sensor.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_EQ(images->images[2].representation, "pinhole");
  EXPECT_DOUBLE_EQ(images->images[2].focal_length_m, 123.0);
  EXPECT_EQ(images->images[3].representation, "cylindrical");
  EXPECT_EQ(images->images[3].width, 100u);
  auto intensity = read_cloud(kData / "e57" / "scaled_integer_intensity.e57");
  ASSERT_TRUE(intensity.ok());
  for (float v : intensity->cloud.intensity) EXPECT_TRUE(v >= -66.6f - 1e-3f && v <= 66.6f + 1e-3f) << v;
}

TEST(ScannerFormatsReal, BadE57IsRefusedNamingTheByteOffset) {
  REQUIRE_DATA();
  auto r = read_cloud(kData / "e57" / "bad-crc.e57");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kBadInput);
  expect_error_mentions(r.error().message, {"bad-crc.e57", "CRC-32C", "byte offset 0"});
}

TEST(ScannerFormatsReal, LasFilesReadWithTheirDeclaredCounts) {
  REQUIRE_DATA();
  const Expected files[] = {{"1.0_0.las", 1, 0, false, true}, {"1.1_1.las", 1, 0, false, true}, {"1.2_2.las", 1, 0, true, true},
                            {"1.2_3.las", 1, 0, true, true}, {"autzen-point-format-3.las", 106, 0, true, true},
                            {"no-points.las", 0, 0, true, true}, {"simple.las", 1065, 0, true, true},
                            {"simple1_4.las", 22600, 0, true, true}, {"test1_4.las", 1000, 0, false, true}};
  for (const auto& e : files) {
    auto r = read_cloud(kData / "las" / e.file);
    ASSERT_TRUE(r.ok()) << e.file << ": " << r.error().message;
    EXPECT_EQ(r->cloud.size(), e.points) << e.file;
    EXPECT_EQ(r->info.declared_points, e.points) << e.file;
    if (e.points > 0) {
      EXPECT_EQ(r->cloud.has_colors(), e.color) << e.file;
    }
    auto info = read_las_info(kData / "las" / e.file);
    ASSERT_TRUE(info.ok());
    EXPECT_EQ(info->has_color, e.color) << e.file;
    const auto bounds = compute_bounds(r->cloud);  // the header's bounds hold every point
    if (!bounds.empty) {
      EXPECT_TRUE(((r->cloud.origin + bounds.min.cast<double>()).array() >= info->min.array() - 0.01).all()) << e.file;
      EXPECT_TRUE(((r->cloud.origin + bounds.max.cast<double>()).array() <= info->max.array() + 0.01).all()) << e.file;
    }
  }
  auto v14 = read_las_info(kData / "las" / "simple1_4.las");
  ASSERT_TRUE(v14.ok());
  EXPECT_EQ(v14->point_format, 7);
  EXPECT_EQ(v14->evlr_count, 1u);
  EXPECT_EQ(v14->crs, "GeoTIFF+WKT");  // GeoKeys among the VLRs, a WKT in the EVLR
}

TEST(ScannerFormatsReal, LazIsRefused) {
  REQUIRE_DATA();
  auto r = read_cloud(kData / "las" / "simple.laz");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kBadInput);
  expect_error_mentions(r.error().message, {"simple.laz", "LAZ", "laszip", "pdal translate"});
}

TEST(ScannerFormatsReal, PtxFilesAndTheirAgreementWithLas) {
  REQUIRE_DATA();
  auto color = read_cloud(kData / "ptx" / "1.2-with-color.ptx");
  ASSERT_TRUE(color.ok()) << color.error().message;
  EXPECT_EQ(color->cloud.size(), 1065u);
  EXPECT_EQ(color->info.width, 15u);
  EXPECT_EQ(color->info.height, 71u);
  auto plain = read_cloud(kData / "ptx" / "no-color.ptx");
  ASSERT_TRUE(plain.ok());
  EXPECT_EQ(plain->cloud.size(), 15u);
  EXPECT_FALSE(plain->cloud.has_colors());
  auto moved = read_cloud(kData / "ptx" / "complex-transform.ptx");
  ASSERT_TRUE(moved.ok());
  EXPECT_EQ(moved->cloud.size(), 4u);
  EXPECT_EQ(moved->info.dropped_invalid, 8u);
  // PDAL wrote simple.las and 1.2-with-color.ptx from the same points: two readers, one answer
  auto las = read_cloud(kData / "las" / "simple.las");
  ASSERT_TRUE(las.ok());
  ASSERT_EQ(las->cloud.size(), color->cloud.size());
  for (std::size_t i = 0; i < las->cloud.size(); ++i) {
    const Eigen::Vector3d a = las->cloud.origin + las->cloud.points[i].cast<double>();
    const Eigen::Vector3d p = color->cloud.origin + color->cloud.points[i].cast<double>();
    ASSERT_LT((a - p).cwiseAbs().maxCoeff(), 0.005) << "point " << i;
    ASSERT_EQ(las->cloud.colors[i], color->cloud.colors[i]) << "point " << i;
  }
}

/// web-e57's reading of `file` as XYZ, or nullopt when node or web-e57 is missing.
std::optional<CloudRead> web_e57(const fs::path& file, const fs::path& dir) {
  if (!fs::exists(kWebE57 / "e57_bg.wasm") || std::system("node --version > /dev/null 2>&1") != 0) return std::nullopt;
  const fs::path xyz = dir / (file.stem().string() + ".xyz");
  const std::string cmd = "node --experimental-wasm-modules --no-warnings '" + (fs::path(TEXGRID_SOURCE_DIR) / "tests/tools/e57_to_xyz.mjs").string() +
                          "' '" + kWebE57.string() + "' '" + file.string() + "' '" + xyz.string() + "'";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  if (fs::file_size(xyz) == 0) return CloudRead{};
  auto r = read_xyz(xyz);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return r.ok() ? std::optional<CloudRead>(std::move(r).value()) : std::nullopt;
}

void expect_agreement(const CloudRead& ours, const CloudRead& theirs, const std::string& what) {
  ASSERT_EQ(ours.cloud.size(), theirs.cloud.size()) << what;
  for (std::size_t i = 0; i < ours.cloud.size(); ++i) {
    const Eigen::Vector3d a = ours.cloud.origin + ours.cloud.points[i].cast<double>();
    const Eigen::Vector3d b = theirs.cloud.origin + theirs.cloud.points[i].cast<double>();
    ASSERT_LE((a - b).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, b.cwiseAbs().maxCoeff())) << what << " point " << i;
    if (ours.cloud.has_colors() && theirs.cloud.has_colors()) {
      ASSERT_EQ(ours.cloud.colors[i], theirs.cloud.colors[i]) << what << " point " << i;
    }
  }
}

TEST(ScannerFormatsReal, AnIndependentReaderAgreesOnEverySharedE57) {
  REQUIRE_DATA();
  texgrid::testing::TempDir dir("web_e57");
  for (const char* f : {"ColouredCubeFloat.e57", "bunnyInt19.e57", "tinyCartesianFloatRgb.e57", "tiny_spherical.e57",
                        "tiny_pc_and_images.e57", "scaled_integer_intensity.e57", "A_B.e57"}) {
    const auto theirs = web_e57(kData / "e57" / f, dir);
    if (!theirs) GTEST_SKIP() << "node or web-e57 (scripts/install_deps.sh) not installed";
    auto ours = read_cloud(kData / "e57" / f);
    ASSERT_TRUE(ours.ok()) << ours.error().message;
    expect_agreement(*ours, *theirs, f);
  }
}

TEST(ScannerFormatsReal, AnIndependentReaderReadsWhatTexgridWrites) {
  texgrid::testing::TempDir dir("web_e57_ours");
  ColorCloud a = testing::small_cloud(true), b;
  a.origin = Eigen::Vector3d(470700, 4602900, 100);  // georeferenced: the origin goes into the pose
  for (int i = 0; i < 3000; ++i) b.points.emplace_back(0.001f * i, std::sin(0.01f * i), 0.5f);
  b.colors.assign(b.size(), Rgb{9, 99, 199});
  Pose3 T = Pose3::Identity();
  T.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(470710, 4602890, 101);
  E57WriteOptions o;
  o.integer_step_m = 1e-4;
  o.packet_records = 333;
  ASSERT_TRUE(write_e57(dir / "ours.e57", {{"a", &a}, {"b", &b, T}}, o).ok());
  const auto theirs = web_e57(dir / "ours.e57", dir);
  if (!theirs) GTEST_SKIP() << "node or web-e57 (scripts/install_deps.sh) not installed";
  auto ours = read_cloud(dir / "ours.e57");
  ASSERT_TRUE(ours.ok()) << ours.error().message;
  expect_agreement(*ours, *theirs, "ours.e57");
}

}  // namespace
}  // namespace texgrid::formats
