#include "formats/ply.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "testing/cloud_test_util.hpp"

namespace texgrid::formats {
namespace {

using testing::bytes_of;
using testing::expect_error_mentions;
using testing::expect_same_cloud;
using testing::small_cloud;

std::string to_ply(const ColorCloud& c, PlyEncoding e) {
  std::ostringstream out;
  EXPECT_TRUE(write_ply(out, c, {e}).ok());
  return out.str();
}

Result<CloudRead> from_string(const std::string& text) {
  std::istringstream in(text);
  return read_ply(in, "t.ply");
}

std::string error_of(const std::string& text) {
  auto r = from_string(text);
  EXPECT_FALSE(r.ok()) << "expected an error";
  return r.ok() ? "" : r.error().message;
}

class PlyRoundTrip : public ::testing::TestWithParam<PlyEncoding> {};

TEST_P(PlyRoundTrip, KeepsEveryAttributeExactly) {
  for (bool attributes : {false, true}) {
    const ColorCloud c = small_cloud(attributes, attributes, attributes);
    auto r = from_string(to_ply(c, GetParam()));
    ASSERT_TRUE(r.ok()) << r.error().message;
    expect_same_cloud(c, r->cloud);
    EXPECT_EQ(r->info.declared_points, 4u);
  }
}

INSTANTIATE_TEST_SUITE_P(Encodings, PlyRoundTrip,
                         ::testing::Values(PlyEncoding::kAscii, PlyEncoding::kBinaryLittleEndian,
                                           PlyEncoding::kBinaryBigEndian));

TEST(Ply, GoldenFilesAreByteExact) {
  const std::pair<const char*, PlyEncoding> cases[] = {{"small_binary.ply", PlyEncoding::kBinaryLittleEndian},
                                                       {"small_ascii.ply", PlyEncoding::kAscii}};
  for (const auto& [name, encoding] : cases) {
    const std::string written = to_ply(small_cloud(), encoding);
    if (std::getenv("TEXGRID_WRITE_GOLDEN")) std::ofstream(testing::golden_path(name), std::ios::binary) << written;
    EXPECT_EQ(written, testing::file_bytes(testing::golden_path(name))) << name;
  }
}

TEST(Ply, PathOverloadWritesAtomicallyAndReads) {
  const auto path = std::filesystem::path(::testing::TempDir()) / "ply_test_roundtrip.ply";
  ASSERT_TRUE(write_ply(path, small_cloud()).ok());
  auto r = read_ply(path);
  ASSERT_TRUE(r.ok()) << r.error().message;
  expect_same_cloud(small_cloud(), r->cloud);
  EXPECT_EQ(r->info.format, "ply binary_little_endian");
}

TEST(Ply, ReadsDoublesDiffuseColorsExtrasAndSkipsFaces) {
  std::string body;
  for (int i = 0; i < 2; ++i)
    body += bytes_of<double>(i + 0.5) + bytes_of<double>(-i) + bytes_of<double>(2.0 * i) + bytes_of<std::uint8_t>(7) +
            bytes_of<std::uint8_t>(10 + i) + bytes_of<std::uint8_t>(20) + bytes_of<std::uint8_t>(30) +
            bytes_of<float>(0.25f);
  const std::string faces = bytes_of<std::uint8_t>(3) + bytes_of<int>(0) + bytes_of<int>(1) + bytes_of<int>(0);
  const std::string text =
      "ply\nformat binary_little_endian 1.0\ncomment x\nelement face 1\nproperty list uchar int vertex_indices\n"
      "element vertex 2\nproperty double x\nproperty double y\nproperty double z\nproperty uchar alpha\n"
      "property uchar diffuse_red\nproperty uchar diffuse_green\nproperty uchar diffuse_blue\n"
      "property float scalar_intensity\nend_header\n" + faces + body;
  auto r = from_string(text);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->cloud.size(), 2u);
  EXPECT_EQ(r->cloud.points[1], Eigen::Vector3f(1.5f, -1.f, 2.f));
  EXPECT_EQ(r->cloud.colors[1], (Rgb{11, 20, 30}));
  EXPECT_EQ(r->cloud.intensity[0], 0.25f);
  EXPECT_EQ(r->info.fields.size(), 8u);
}

TEST(Ply, ReadsBigEndianShortsAndFloatColors) {
  const std::string text = "ply\nformat binary_big_endian 1.0\nelement vertex 1\nproperty short x\nproperty int16 y\n"
                           "property ushort z\nproperty float red\nproperty float32 green\nproperty double blue\n"
                           "end_header\n" + bytes_of<std::int16_t>(-3, true) + bytes_of<std::int16_t>(4, true) +
                           bytes_of<std::uint16_t>(65535, true) + bytes_of<float>(1.f, true) +
                           bytes_of<float>(0.5f, true) + bytes_of<double>(2.0, true);
  auto r = from_string(text);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->cloud.points[0], Eigen::Vector3f(-3.f, 4.f, 65535.f));
  EXPECT_EQ(r->cloud.colors[0], (Rgb{255, 128, 255}));  // float colors scale by 255, clamped
}

TEST(Ply, AsciiWithListsInsideVertexAndAfterIt) {
  const std::string text = "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty list uchar int ids\n"
                           "property float y\nproperty float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
                           "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                           "1 2 7 8 2 3 0 0 1\n4 0 5 6 1 0 0\n3 0 1 1\n";
  auto r = from_string(text);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->cloud.size(), 2u);
  EXPECT_EQ(r->cloud.points[0], Eigen::Vector3f(1.f, 2.f, 3.f));
  EXPECT_EQ(r->cloud.points[1], Eigen::Vector3f(4.f, 5.f, 6.f));
  EXPECT_EQ(r->cloud.normals[1], Eigen::Vector3f(1.f, 0.f, 0.f));
}

TEST(Ply, NonFinitePointsAreDroppedAndCounted) {
  auto r = from_string("ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                       "end_header\n1 2 3\nnan 0 0\n0 inf 0\n4 5 6\n");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->cloud.size(), 2u);
  EXPECT_EQ(r->info.dropped_nonfinite, 2u);
  EXPECT_EQ(r->info.declared_points, 4u);
}

const std::string kXyzHeader = "element vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n";

TEST(PlyBadInput, TruncatedBinaryBodyNamesRecordPropertyAndOffset) {
  std::string text = "ply\nformat binary_little_endian 1.0\n" + kXyzHeader;
  const std::size_t header = text.size();
  text += bytes_of(1.f) + bytes_of(2.f) + bytes_of(3.f) + bytes_of(4.f) + bytes_of(5.f);  // 2nd point lacks z
  // a non-seekable view of the stream would find this while reading; a file is caught up front
  const auto msg = error_of(text);
  expect_error_mentions(msg, {"t.ply", "truncated body", "2 vertices", "20 bytes", std::to_string(header).c_str()});
}

TEST(PlyBadInput, TruncatedBodyFoundWhileReading) {
  std::string text = "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\nproperty list uchar "
                     "float l\nproperty float y\nproperty float z\nend_header\n";
  text += bytes_of(1.f) + bytes_of<std::uint8_t>(3) + bytes_of(0.f) + bytes_of(0.f) + bytes_of(0.f) + bytes_of(2.f) +
          bytes_of(3.f) + bytes_of(4.f) +
          bytes_of<std::uint8_t>(2) + bytes_of(9.f);  // the list promises 2 items, the file ends after 1
  expect_error_mentions(error_of(text), {"t.ply", "truncated", "record 1 of 2", "'l'", "byte offset"});
}

TEST(PlyBadInput, AsciiBodyShorterThanHeaderCount) {
  expect_error_mentions(error_of("ply\nformat ascii 1.0\n" + kXyzHeader + "1 2 3\n"),
                        {"t.ply", "line 9", "1 of 2"});
}

TEST(PlyBadInput, UnknownFormatLine) {
  expect_error_mentions(error_of("ply\nformat binary_middle_endian 1.0\n" + kXyzHeader), {"line 2", "binary_middle_endian"});
}

TEST(PlyBadInput, NonNumericTokenNamesLineAndProperty) {
  expect_error_mentions(error_of("ply\nformat ascii 1.0\n" + kXyzHeader + "1 2 3\n4 five 6\n"),
                        {"t.ply", "line 9", "'y'", "'five'"});
}

TEST(PlyBadInput, WrongValueCountOnALine) {
  expect_error_mentions(error_of("ply\nformat ascii 1.0\n" + kXyzHeader + "1 2 3 4\n4 5 6\n"), {"line 8", "4 values"});
}

TEST(PlyBadInput, EmptyFile) { expect_error_mentions(error_of(""), {"t.ply", "empty file"}); }

TEST(PlyBadInput, NotAPlyFile) { expect_error_mentions(error_of("solid cube\n"), {"line 1", "not a PLY"}); }

TEST(PlyBadInput, HeaderAnnouncingTrillionPointsDoesNotAllocate) {
  const std::string text = "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\nproperty float x\n"
                           "property float y\nproperty float z\nend_header\n" + bytes_of(1.f) + bytes_of(2.f) + bytes_of(3.f);
  expect_error_mentions(error_of(text), {"1000000000000 vertices", "only 12 bytes"});
  const std::string ascii = "ply\nformat ascii 1.0\nelement vertex 1000000000000\nproperty float x\n"
                            "property float y\nproperty float z\nend_header\n1 2 3\n";
  expect_error_mentions(error_of(ascii), {"1 of 1000000000000"});
}

TEST(PlyBadInput, MissingFile) {
  auto r = read_ply(std::filesystem::path("/nonexistent/dir/cloud.ply"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "/nonexistent/dir/cloud.ply: no such file");
  EXPECT_EQ(r.error().code, ErrorCode::kBadInput);
}

TEST(PlyBadInput, UnknownPropertyType) {
  expect_error_mentions(error_of("ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n"),
                        {"line 4", "unknown property type 'quad'", "'x'"});
}

TEST(PlyBadInput, MissingCoordinatesAndEndHeader) {
  expect_error_mentions(error_of("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n"),
                        {"line 3", "x, y or z"});
  expect_error_mentions(error_of("ply\nformat ascii 1.0\nelement vertex 1\n"), {"without end_header"});
  expect_error_mentions(error_of("ply\nformat ascii 1.0\nelement vertex -1\n"), {"line 3", "'-1'"});
}

/// A stream that cannot seek (a pipe): the reader cannot know the body size up front.
class PipeBuf : public std::stringbuf {
 public:
  explicit PipeBuf(const std::string& s) : std::stringbuf(s) {}

 protected:
  pos_type seekoff(off_type, std::ios_base::seekdir, std::ios_base::openmode) override { return pos_type(-1); }
  pos_type seekpos(pos_type, std::ios_base::openmode) override { return pos_type(-1); }
};

TEST(PlyBadInput, TrillionPointsFromAPipeReadUntilTheBodyEnds) {
  PipeBuf buf("ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\nproperty float x\n"
              "property float y\nproperty float z\nend_header\n" + bytes_of(1.f) + bytes_of(2.f) + bytes_of(3.f) +
              bytes_of(4.f));
  std::istream in(&buf);
  auto r = read_ply(in, "pipe");
  ASSERT_FALSE(r.ok());
  expect_error_mentions(r.error().message, {"pipe", "truncated body", "record 1 of 1000000000000", "'y'"});
}

TEST(PlyBadInput, EveryTruncationOfABinaryFileIsAnError) {
  const std::string full = to_ply(small_cloud(true, true, true), PlyEncoding::kBinaryLittleEndian);
  for (std::size_t n = 0; n < full.size(); ++n) EXPECT_FALSE(from_string(full.substr(0, n)).ok()) << n << " bytes";
  EXPECT_TRUE(from_string(full).ok());
}

}  // namespace
}  // namespace texgrid::formats
