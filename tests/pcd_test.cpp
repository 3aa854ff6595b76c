#include "formats/pcd.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <random>
#include <sstream>

#include "formats/lzf.hpp"
#include "testing/cloud_test_util.hpp"

namespace texgrid::formats {
namespace {

using testing::bytes_of;
using testing::expect_error_mentions;
using testing::expect_same_cloud;
using testing::small_cloud;

std::string to_pcd(const ColorCloud& c, PcdEncoding e) {
  std::ostringstream out;
  EXPECT_TRUE(write_pcd(out, c, {e}).ok());
  return out.str();
}

Result<CloudRead> from_string(const std::string& text) {
  std::istringstream in(text);
  return read_pcd(in, "t.pcd");
}

std::string error_of(const std::string& text) {
  auto r = from_string(text);
  EXPECT_FALSE(r.ok()) << "expected an error";
  return r.ok() ? "" : r.error().message;
}

std::string header(const std::string& fields, const std::string& size, const std::string& type, const std::string& count,
                   int width, int height, const std::string& data) {
  return "# .PCD v0.7\nVERSION 0.7\nFIELDS " + fields + "\nSIZE " + size + "\nTYPE " + type + "\nCOUNT " + count +
         "\nWIDTH " + std::to_string(width) + "\nHEIGHT " + std::to_string(height) +
         "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(width * height) + "\nDATA " + data + "\n";
}

/// A valid LZF stream made of literal runs only (what a compressor emits for random data).
std::string lzf_literals(const std::string& raw) {
  std::string out;
  for (std::size_t i = 0; i < raw.size(); i += 32) {
    const std::size_t n = std::min<std::size_t>(32, raw.size() - i);
    out.push_back(static_cast<char>(n - 1));
    out += raw.substr(i, n);
  }
  return out;
}

std::string compressed_block(const std::string& soa) {
  const std::string lzf = lzf_literals(soa);
  return bytes_of<std::uint32_t>(std::uint32_t(lzf.size())) + bytes_of<std::uint32_t>(std::uint32_t(soa.size())) + lzf;
}

TEST(Pcd, RoundTripsBinaryAndAscii) {
  for (auto e : {PcdEncoding::kBinary, PcdEncoding::kAscii})
    for (bool attributes : {false, true}) {
      const ColorCloud c = small_cloud(attributes, attributes, attributes);
      auto r = from_string(to_pcd(c, e));
      ASSERT_TRUE(r.ok()) << r.error().message;
      expect_same_cloud(c, r->cloud);
    }
}

TEST(Pcd, GoldenFilesAreByteExact) {
  const std::pair<const char*, PcdEncoding> cases[] = {{"small_binary.pcd", PcdEncoding::kBinary},
                                                       {"small_ascii.pcd", PcdEncoding::kAscii}};
  for (const auto& [name, encoding] : cases) {
    const std::string written = to_pcd(small_cloud(), encoding);
    if (std::getenv("TEXGRID_WRITE_GOLDEN")) std::ofstream(testing::golden_path(name), std::ios::binary) << written;
    EXPECT_EQ(written, testing::file_bytes(testing::golden_path(name))) << name;
  }
}

TEST(Pcd, BinaryCompressedOrganizedWithNaNsAndPackedFloatRgb) {
  // 2 x 2 organized, fields stored one after the other (SoA); point 1 is NaN
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float xs[] = {1, nan, 3, 4}, ys[] = {5, nan, 7, 8}, zs[] = {9, nan, 11, 12};
  std::string soa;
  for (const float* f : {xs, ys, zs})
    for (int i = 0; i < 4; ++i) soa += bytes_of(f[i]);
  for (std::uint32_t i = 0; i < 4; ++i) soa += bytes_of<std::uint32_t>(0x00102030u + i);  // b g r a bytes
  auto r = from_string(header("x y z rgb", "4 4 4 4", "F F F F", "1 1 1 1", 2, 2, "binary_compressed") +
                       compressed_block(soa));
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->cloud.size(), 3u);
  EXPECT_EQ(r->info.dropped_nonfinite, 1u);
  EXPECT_EQ(r->info.width, 2u);
  EXPECT_EQ(r->info.height, 2u);
  EXPECT_EQ(r->cloud.points[2], Eigen::Vector3f(4, 8, 12));
  EXPECT_EQ(r->cloud.colors[2], (Rgb{0x10, 0x20, 0x33}));
  EXPECT_EQ(r->info.format, "pcd binary_compressed");
}

TEST(Pcd, PaddingCountAboveOneAndDoubles) {
  const std::string rec = bytes_of<double>(1.5) + std::string(3, '\x7f') + bytes_of<float>(1) + bytes_of<float>(2) +
                          bytes_of<float>(3) + bytes_of<double>(-2) + bytes_of<double>(0.25) + bytes_of<std::uint16_t>(9);
  auto r = from_string(header("x _ hist normal_x y z intensity", "8 1 4 4 8 8 2", "F U F F F F U", "1 3 2 1 1 1 1", 1, 1,
                              "binary") + rec);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->cloud.size(), 1u);
  EXPECT_EQ(r->cloud.points[0], Eigen::Vector3f(1.5f, -2.f, 0.25f));
  EXPECT_EQ(r->cloud.intensity[0], 9.f);
  EXPECT_FALSE(r->cloud.has_normals());  // normal_y/z absent
}

TEST(Pcd, AsciiRgbaAsIntegerAndOldHeaderWithoutCount) {
  auto r = from_string("VERSION .6\nFIELDS x y z rgba\nSIZE 4 4 4 4\nTYPE F F F U\nWIDTH 2\nHEIGHT 1\nPOINTS 2\n"
                       "DATA ascii\n1 2 3 4278255360\nnan nan nan 0\n");
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->cloud.size(), 1u);
  EXPECT_EQ(r->cloud.colors[0], (Rgb{0, 255, 0}));
  EXPECT_EQ(r->info.dropped_nonfinite, 1u);
}

TEST(Lzf, DecodesBackReferencesAndRejectsBadData) {
  const unsigned char run[] = {0x00, 'a', 0xE0, 0x05, 0x00};  // 'a', then copy 14 bytes from distance 1
  unsigned char out[15];
  EXPECT_EQ(lzf_decompress(run, sizeof run, out, sizeof out), "");
  EXPECT_EQ(std::string(reinterpret_cast<char*>(out), 15), std::string(15, 'a'));
  const unsigned char far_ref[] = {0x00, 'a', 0x20, 0x05};  // distance 6 before a 1-byte output
  EXPECT_NE(lzf_decompress(far_ref, sizeof far_ref, out, sizeof out).find("before the start"), std::string::npos);
  const unsigned char short_lit[] = {0x05, 'a'};
  EXPECT_NE(lzf_decompress(short_lit, sizeof short_lit, out, sizeof out).find("past the end"), std::string::npos);
  EXPECT_NE(lzf_decompress(run, sizeof run, out, 10).find("overflow"), std::string::npos);
}

const std::string kXyz = header("x y z", "4 4 4", "F F F", "1 1 1", 2, 1, "binary");

TEST(PcdBadInput, TruncatedAndShortBodies) {
  expect_error_mentions(error_of(kXyz + bytes_of(1.f) + bytes_of(2.f) + bytes_of(3.f) + bytes_of(4.f)),
                        {"t.pcd", "truncated body", "2 points", "only 16 bytes"});
  const std::string ascii = header("x y z", "4 4 4", "F F F", "1 1 1", 2, 1, "ascii");
  expect_error_mentions(error_of(ascii + "1 2 3\n"), {"t.pcd", "line 13", "1 of 2"});
  const std::string comp = header("x y z", "4 4 4", "F F F", "1 1 1", 2, 1, "binary_compressed");
  const std::string block = compressed_block(std::string(24, '\0'));
  expect_error_mentions(error_of(comp + block.substr(0, 20)), {"truncated body", "compressed block"});
  expect_error_mentions(error_of(comp + compressed_block(std::string(12, '\0'))), {"holds 12 bytes", "needs 24"});
}

TEST(PcdBadInput, BadLzfData) {
  const std::string comp = header("x y z", "4 4 4", "F F F", "1 1 1", 1, 1, "binary_compressed");
  const std::string bad = std::string("\x00\x01\x20\x40", 4);  // back-reference far before the start
  expect_error_mentions(error_of(comp + bytes_of<std::uint32_t>(4) + bytes_of<std::uint32_t>(12) + bad),
                        {"t.pcd", "bad LZF data", "byte offset"});
}

TEST(PcdBadInput, HeaderProblems) {
  expect_error_mentions(error_of(""), {"t.pcd", "empty file"});
  expect_error_mentions(error_of(header("x y z", "4 4 4", "F F F", "1 1 1", 1, 1, "zipped")), {"line 11", "'zipped'"});
  expect_error_mentions(error_of(header("x y z", "4 4 4", "F Q F", "1 1 1", 1, 1, "ascii")),
                        {"line 11", "field 'y'", "unknown TYPE 'Q'"});
  expect_error_mentions(error_of(header("x y z", "4 4", "F F F", "1 1 1", 1, 1, "ascii")), {"SIZE has 2 entries"});
  expect_error_mentions(error_of("FIELDS x y z\nWIDTH 3\nHEIGHT 1\nPOINTS 4\nDATA ascii\n"), {"POINTS 4", "WIDTH 3"});
  expect_error_mentions(error_of("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\n"), {"without a DATA line"});
  expect_error_mentions(error_of(header("a b c", "4 4 4", "F F F", "1 1 1", 1, 1, "ascii") + "1 2 3\n"), {"lack x"});
}

TEST(PcdBadInput, NonNumericAndWrongValueCount) {
  const std::string ascii = header("x y z rgb", "4 4 4 4", "F F F F", "1 1 1 1", 2, 1, "ascii");
  expect_error_mentions(error_of(ascii + "1 2 3 0\n1 2 oops 0\n"), {"t.pcd", "line 13", "field 'z'", "'oops'"});
  expect_error_mentions(error_of(ascii + "1 2 3\n"), {"line 12", "3 values", "need 4"});
}

TEST(PcdBadInput, TrillionPointsAndMissingFile) {
  const std::string big = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1000000000000\nHEIGHT 1\nPOINTS 1000000000000\n";
  expect_error_mentions(error_of(big + "DATA binary\n" + bytes_of(1.f)), {"1000000000000 points", "only 4 bytes"});
  expect_error_mentions(error_of(big + "DATA ascii\n1 2 3\n"), {"1 of 1000000000000"});
  expect_error_mentions(error_of(big + "DATA binary_compressed\n" + compressed_block(std::string(12, '\0'))),
                        {"header needs 12000000000000"});
  auto r = read_pcd(std::filesystem::path("/nonexistent/a.pcd"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "/nonexistent/a.pcd: no such file");
}

TEST(PcdBadInput, TruncationsAndCorruptionsNeverCrash) {
  const std::string full = to_pcd(small_cloud(true, true, true), PcdEncoding::kBinary);
  for (std::size_t n = 0; n < full.size(); ++n) EXPECT_FALSE(from_string(full.substr(0, n)).ok()) << n << " bytes";
  std::string soa;
  for (int i = 0; i < 64; ++i) soa += bytes_of(float(i % 5));
  const std::string comp = header("x y z rgb", "4 4 4 4", "F F F U", "1 1 1 1", 16, 1, "binary_compressed");
  const std::string file = comp + compressed_block(soa);
  ASSERT_TRUE(from_string(file).ok());
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 3000; ++trial) {  // flipped bytes in the sizes or the LZF stream
    std::string bad = file;
    const std::size_t at = comp.size() + rng() % (bad.size() - comp.size());
    bad[at] = static_cast<char>(rng());
    (void)from_string(bad);  // an error or a cloud, never a crash
  }
}

}  // namespace
}  // namespace texgrid::formats
