#include "formats/xyz.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <sstream>

#include "formats/text_scanner.hpp"
#include "testing/cloud_test_util.hpp"

namespace texgrid::formats {
namespace {

using testing::expect_error_mentions;
using testing::expect_same_cloud;
using testing::small_cloud;

Result<CloudRead> from_string(const std::string& text) {
  std::istringstream in(text);
  return read_xyz(in, "t.xyz");
}

std::string error_of(const std::string& text) {
  auto r = from_string(text);
  EXPECT_FALSE(r.ok()) << "expected an error";
  return r.ok() ? "" : r.error().message;
}

std::string to_xyz(const ColorCloud& c, XyzWriteOptions options = {}) {
  std::ostringstream out;
  EXPECT_TRUE(write_xyz(out, c, options).ok());
  return out.str();
}

TEST(Xyz, RoundTripsWithAndWithoutColorAndIntensity) {
  for (bool colors : {false, true}) {
    auto r = from_string(to_xyz(small_cloud(colors)));
    ASSERT_TRUE(r.ok()) << r.error().message;
    expect_same_cloud(small_cloud(colors), r->cloud);
  }
  const ColorCloud full = small_cloud(true, false, true);
  auto r = from_string(to_xyz(full, {true}));
  ASSERT_TRUE(r.ok()) << r.error().message;
  expect_same_cloud(full, r->cloud);
  EXPECT_EQ(r->info.fields, (std::vector<std::string>{"x", "y", "z", "intensity", "r", "g", "b"}));
}

TEST(Xyz, GoldenFileIsByteExact) {
  const std::string written = to_xyz(small_cloud());
  if (std::getenv("TEXGRID_WRITE_GOLDEN")) std::ofstream(testing::golden_path("small.xyz"), std::ios::binary) << written;
  EXPECT_EQ(written, testing::file_bytes(testing::golden_path("small.xyz")));
}

TEST(Xyz, PtsWithCountLineIntensityAndComments) {
  auto r = from_string("// exported by a scanner\n3\n1 2 3 -1204 10 20 30\n# note\n4 5 6 12 1 2 3\r\n\n7 8 9 0 4 5 6");
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->cloud.size(), 3u);
  EXPECT_EQ(r->info.format, "pts");
  EXPECT_EQ(r->info.declared_points, 3u);
  EXPECT_EQ(r->cloud.intensity[0], -1204.f);
  EXPECT_EQ(r->cloud.colors[1], (Rgb{1, 2, 3}));
  EXPECT_EQ(r->cloud.points[2], Eigen::Vector3f(7, 8, 9));
}

TEST(Xyz, CommaSeparatedFourColumnsAndNonFinite) {
  auto r = from_string("1.5,2,3,0.5\n-1, -2, -3, 7\nnan,0,0,1\n0,0,-inf,1\n");
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->cloud.size(), 2u);
  EXPECT_EQ(r->info.dropped_nonfinite, 2u);
  EXPECT_FALSE(r->cloud.has_colors());
  EXPECT_EQ(r->cloud.intensity[1], 7.f);
  EXPECT_EQ(r->info.format, "xyz");
}

TEST(XyzBadInput, InconsistentColumnsNameTheLine) {
  expect_error_mentions(error_of("1 2 3 4 5 6\n1 2 3 4 5 6\n# c\n1 2 3\n"),
                        {"t.xyz", "line 4", "3 columns", "line 1", "has 6"});
}

TEST(XyzBadInput, NonNumericTokenNamesLineAndColumn) {
  expect_error_mentions(error_of("1 2 3\n4 x 6\n"), {"t.xyz", "line 2", "column 2 (y)", "'x'"});
}

TEST(XyzBadInput, UnsupportedColumnCount) {
  expect_error_mentions(error_of("1 2 3 4 5\n"), {"line 1", "5 columns"});
  expect_error_mentions(error_of("1 2 3 4 5 6 7 8 9 10\n"), {"line 1", "10 columns"});
  expect_error_mentions(error_of("abc\n"), {"line 1", "1 columns"});
}

TEST(XyzBadInput, CountLineLargerThanBodyAndEmptyFiles) {
  expect_error_mentions(error_of("1000000000000\n1 2 3\n"), {"t.xyz", "1000000000000 points", "holds 1"});
  expect_error_mentions(error_of(""), {"t.xyz", "empty file"});
  expect_error_mentions(error_of("# only a comment\n\n"), {"empty file"});
  auto r = read_xyz(std::filesystem::path("/nonexistent/a.pts"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "/nonexistent/a.pts: no such file");
}

TEST(TextScanner, LinesLongerThanTheChunkAndNumbering) {
  std::istringstream in("first\r\n" + std::string(100, 'x') + "\n\nlast");
  LineReader lines(in, 10, 8);  // 8-byte chunks force refills and growth
  std::string_view line;
  ASSERT_TRUE(lines.next(line));
  EXPECT_EQ(line, "first");
  EXPECT_EQ(lines.line_number(), 11u);
  ASSERT_TRUE(lines.next(line));
  EXPECT_EQ(line.size(), 100u);
  ASSERT_TRUE(lines.next(line));
  EXPECT_EQ(line, "");
  ASSERT_TRUE(lines.next(line));
  EXPECT_EQ(line, "last");
  EXPECT_EQ(lines.line_number(), 14u);
  EXPECT_FALSE(lines.next(line));
}

TEST(TextScanner, ParsesNumbersStrictly) {
  double v = 0;
  EXPECT_TRUE(parse_double("+2.5", v));
  EXPECT_EQ(v, 2.5);
  EXPECT_TRUE(parse_double("-1e-3", v));
  EXPECT_EQ(v, -1e-3);
  EXPECT_TRUE(parse_double("1e999", v));
  EXPECT_TRUE(std::isinf(v));
  EXPECT_TRUE(parse_double("nan", v));
  EXPECT_TRUE(std::isnan(v));
  for (const char* bad : {"", "+", "1.5x", "0x10", "--1", "1,5"}) EXPECT_FALSE(parse_double(bad, v)) << bad;
  std::string_view tokens[4];
  EXPECT_EQ(split_tokens(" 1,2\t3 ,, 4 5 ", tokens, 4), 5u);
  EXPECT_EQ(tokens[3], "4");
}

}  // namespace
}  // namespace texgrid::formats
