#include "formats/grid2d.hpp"
#include "formats/map_server_reader.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "testing/poses_fixtures.hpp"

namespace texgrid::formats {
namespace {

using ::testing::HasSubstr;

/// 4 x 3 grid: bottom row (iy = 0) occupied | free | unknown | free, the rest free except (3, 2).
Grid2D sample_grid() {
  Grid2D g;
  g.width = 4;
  g.height = 3;
  g.resolution = 0.05;
  g.origin = Eigen::Vector2d(-1.25, 2.5);
  g.cells.assign(12, Cell::kFree);
  g.at(0, 0) = Cell::kOccupied;
  g.at(2, 0) = Cell::kUnknown;
  g.at(3, 2) = Cell::kOccupied;
  return g;
}

/// A map_server YAML naming `image`, resolution 0.1, origin (-2, 3), default thresholds, plus `extra` lines.
std::string map_yaml(const std::string& image, int negate = 0, const std::string& extra = "") {
  std::string s = "image: ";
  s.append(image).append("\nresolution: 0.1\norigin: [-2.0, 3.0, 0.0]\nnegate: ").append(std::to_string(negate));
  return s.append("\noccupied_thresh: 0.65\nfree_thresh: 0.196\n").append(extra);
}

TEST(Grid2D, RoundTripTrinary) {
  testing::TempDir dir;
  const Grid2D g = sample_grid();
  ASSERT_TRUE(write_map_server(dir / "floor.yaml", dir / "floor.pgm", g));
  auto read = read_map_server(dir / "floor.yaml");
  ASSERT_TRUE(read) << read.error().message;
  EXPECT_EQ(read->width, 4);
  EXPECT_EQ(read->height, 3);
  EXPECT_DOUBLE_EQ(read->resolution, 0.05);
  EXPECT_TRUE(read->origin.isApprox(g.origin));
  EXPECT_EQ(read->cells, g.cells);
  EXPECT_TRUE(read->occupancy_probability.empty());
}

TEST(Grid2D, WritesMapServerYamlAndBinaryPgmWithTopRowFirst) {
  testing::TempDir dir;
  ASSERT_TRUE(write_map_server(dir / "floor.yaml", dir / "floor.pgm", sample_grid()));
  const YAML::Node y = YAML::LoadFile((dir / "floor.yaml").string());
  EXPECT_EQ(y["image"].as<std::string>(), "floor.pgm");  // relative to the yaml, as map_server expects
  EXPECT_EQ(y["mode"].as<std::string>(), "trinary");
  EXPECT_DOUBLE_EQ(y["resolution"].as<double>(), 0.05);
  EXPECT_DOUBLE_EQ(y["origin"][0].as<double>(), -1.25);
  EXPECT_DOUBLE_EQ(y["origin"][2].as<double>(), 0.0);
  EXPECT_EQ(y["negate"].as<int>(), 0);
  EXPECT_DOUBLE_EQ(y["occupied_thresh"].as<double>(), 0.65);
  EXPECT_DOUBLE_EQ(y["free_thresh"].as<double>(), 0.196);

  const std::string pgm = testing::read_text(dir / "floor.pgm");
  ASSERT_EQ(pgm.rfind("P5\n", 0), 0u);
  const std::string body_marker = "4 3\n255\n";
  const auto at = pgm.find(body_marker);
  ASSERT_NE(at, std::string::npos);
  const std::string body = pgm.substr(at + body_marker.size());
  ASSERT_EQ(body.size(), 12u);
  auto px = [&](int row, int col) { return static_cast<unsigned char>(body[row * 4 + col]); };
  // image row 0 = top = grid iy 2; image row 2 = bottom = grid iy 0
  EXPECT_EQ(px(0, 3), 0);    // (3, 2) occupied
  EXPECT_EQ(px(0, 0), 254);  // free
  EXPECT_EQ(px(2, 0), 0);    // (0, 0) occupied
  EXPECT_EQ(px(2, 2), 205);  // (2, 0) unknown
  // and OpenCV (an independent PGM reader) sees the same image
  const cv::Mat m = cv::imread((dir / "floor.pgm").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(m.rows, 3);
  ASSERT_EQ(m.cols, 4);
  EXPECT_EQ(m.at<std::uint8_t>(2, 0), 0);
  EXPECT_EQ(m.at<std::uint8_t>(2, 2), 205);
}

TEST(Grid2D, LoadsLikeMapServerThresholdsAndFlip) {
  testing::TempDir dir;
  // 3 x 2 image, top row then bottom row: gray values around the thresholds
  // occ = (255 - v) / 255: 0 -> 1.0 occ; 89 -> 0.651 occ; 90 -> 0.647 unknown; 205 -> 0.196 unknown (> 0.196);
  // 206 -> 0.192 free; 254 -> free
  const unsigned char pixels[] = {0, 89, 90, 205, 206, 254};
  std::string pgm = "P5\n# a comment\n3 2\n255\n";
  pgm.append(reinterpret_cast<const char*>(pixels), 6);
  testing::write_text(dir / "m.pgm", pgm);
  testing::write_text(dir / "m.yaml", map_yaml("m.pgm"));
  auto g = read_map_server(dir / "m.yaml");
  ASSERT_TRUE(g) << g.error().message;
  EXPECT_DOUBLE_EQ(g->resolution, 0.1);
  EXPECT_TRUE(g->origin.isApprox(Eigen::Vector2d(-2.0, 3.0)));
  EXPECT_EQ(g->at(0, 1), Cell::kOccupied);  // top row of the image = iy 1
  EXPECT_EQ(g->at(1, 1), Cell::kOccupied);
  EXPECT_EQ(g->at(2, 1), Cell::kUnknown);
  EXPECT_EQ(g->at(0, 0), Cell::kUnknown);
  EXPECT_EQ(g->at(1, 0), Cell::kFree);
  EXPECT_EQ(g->at(2, 0), Cell::kFree);
  // world coordinates: cell (0,0)'s lower-left corner is the origin
  EXPECT_EQ(g->world_to_cell(Eigen::Vector2d(-1.95, 3.05)), Eigen::Vector2i(0, 0));
  EXPECT_EQ(g->world_to_cell(Eigen::Vector2d(-1.75, 3.15)), Eigen::Vector2i(2, 1));
}

TEST(Grid2D, NegateAsciiPgmAndSubfolderImage) {
  testing::TempDir dir;
  testing::write_text(dir / "maps/m.pgm", "P2\n2 1\n15\n0 15\n");  // maxval 15: 15 -> 255
  testing::write_text(dir / "m.yaml", map_yaml("maps/m.pgm", 1));
  auto g = read_map_server(dir / "m.yaml");
  ASSERT_TRUE(g) << g.error().message;
  EXPECT_EQ(g->at(0, 0), Cell::kFree);      // black, negated -> white
  EXPECT_EQ(g->at(1, 0), Cell::kOccupied);  // white, negated -> black
}

TEST(Grid2D, NamesTheImageItReadsAndAFoldersFloorYaml) {
  testing::TempDir dir;
  testing::write_text(dir / "m.yaml", map_yaml("maps/m.pgm"));
  testing::write_text(dir / "abs.yaml", map_yaml((dir / "elsewhere.pgm").string()));
  testing::write_text(dir / "no_image.yaml", "resolution: 0.1\n");
  EXPECT_EQ(*map_server_image(dir / "m.yaml"), dir / "maps/m.pgm");
  EXPECT_EQ(*map_server_image(dir / "abs.yaml"), dir / "elsewhere.pgm");
  EXPECT_FALSE(map_server_image(dir / "no_image.yaml"));
  EXPECT_FALSE(map_server_image(dir / "missing.yaml"));
  EXPECT_EQ(floor_yaml(dir.path()), dir / kFloorYaml);
  EXPECT_EQ(floor_yaml(dir / "m.yaml"), dir / "m.yaml");
}

TEST(Grid2D, SixteenBitPgmIsRescaled) {
  testing::TempDir dir;
  std::string pgm = "P5\n2 1\n65535\n";
  pgm += std::string("\x00\x00\xff\xff", 4);  // big-endian samples 0 and 65535
  testing::write_text(dir / "m.pgm", pgm);
  testing::write_text(dir / "m.yaml", map_yaml("m.pgm"));
  auto g = read_map_server(dir / "m.yaml");
  ASSERT_TRUE(g) << g.error().message;
  EXPECT_EQ(g->at(0, 0), Cell::kOccupied);
  EXPECT_EQ(g->at(1, 0), Cell::kFree);
}

TEST(Grid2D, PngWithAlphaThroughOpenCvInScaleMode) {
  testing::TempDir dir;
  cv::Mat m(1, 3, CV_8UC4);
  m.at<cv::Vec4b>(0, 0) = {0, 0, 0, 255};        // black opaque -> occupied
  m.at<cv::Vec4b>(0, 1) = {128, 128, 128, 255};  // gray -> between thresholds, p ~ 0.498
  m.at<cv::Vec4b>(0, 2) = {128, 128, 128, 0};    // transparent -> unknown, p 0.5
  ASSERT_TRUE(cv::imwrite((dir / "m.png").string(), m));
  testing::write_text(dir / "m.yaml", map_yaml("m.png", 0, "mode: scale\n"));
  auto g = read_map_server(dir / "m.yaml");
  ASSERT_TRUE(g) << g.error().message;
  EXPECT_EQ(g->at(0, 0), Cell::kOccupied);
  EXPECT_EQ(g->at(1, 0), Cell::kUnknown);
  ASSERT_EQ(g->occupancy_probability.size(), 3u);
  EXPECT_NEAR(g->occupancy_probability[1], 127.0 / 255.0, 1e-6);
  EXPECT_FLOAT_EQ(g->occupancy_probability[2], 0.5f);
}

TEST(Grid2D, RawModeReadsPercentages) {
  testing::TempDir dir;
  const unsigned char pixels[] = {0, 100, 50, 255};
  std::string pgm = "P5 4 1 255\n";
  pgm.append(reinterpret_cast<const char*>(pixels), 4);
  testing::write_text(dir / "m.pgm", pgm);
  testing::write_text(dir / "m.yaml", map_yaml("m.pgm", 0, "mode: raw\n"));
  auto g = read_map_server(dir / "m.yaml");
  ASSERT_TRUE(g) << g.error().message;
  EXPECT_EQ(g->at(0, 0), Cell::kFree);
  EXPECT_EQ(g->at(1, 0), Cell::kOccupied);
  EXPECT_EQ(g->at(2, 0), Cell::kUnknown);
  EXPECT_EQ(g->at(3, 0), Cell::kUnknown);
  EXPECT_FLOAT_EQ(g->occupancy_probability[2], 0.5f);
}

// An origin yaw turns the image about its lower-left corner (map_server's origin is the pose of that
// pixel): a quarter turn maps the image's +x (columns) onto world +y.
TEST(Grid2D, OriginYawRotatesTheMapAboutItsLowerLeftCorner) {
  testing::TempDir dir;
  // 4 x 2 image, row 0 on top: the bottom-right pixel (column 3, bottom row) is occupied, the rest free.
  const std::string pgm = std::string("P5\n4 2\n255\n") + std::string(4, '\xfe') + "\xfe\xfe\xfe" + '\x00';
  testing::write_text(dir / "m.pgm", pgm);
  testing::write_text(dir / "m.yaml", "image: m.pgm\nresolution: 1.0\norigin: [10.0, 20.0, 1.5707963267948966]\n"
                                      "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  auto g = read_map_server(dir / "m.yaml");
  ASSERT_TRUE(g) << g.error().message;
  // Rotated: 2 wide (x from 8 to 10) and 4 tall (y from 20 to 24).
  EXPECT_EQ(g->width, 2);
  EXPECT_EQ(g->height, 4);
  EXPECT_NEAR(g->origin.x(), 8.0, 1e-9);
  EXPECT_NEAR(g->origin.y(), 20.0, 1e-9);
  // The occupied pixel's centre, local (3.5, 0.5), lands at world (10 - 0.5, 20 + 3.5).
  const Eigen::Vector2i c = g->world_to_cell(Eigen::Vector2d(9.5, 23.5));
  EXPECT_EQ(g->at(c.x(), c.y()), Cell::kOccupied);
  int occupied = 0;
  for (Cell cell : g->cells) occupied += cell == Cell::kOccupied;
  EXPECT_EQ(occupied, 1);
  // Unrotated, the same pixel sits at (13.5, 20.5): the yaw is not ignored.
  testing::write_text(dir / "flat.yaml", "image: m.pgm\nresolution: 1.0\norigin: [10.0, 20.0, 0.0]\n"
                                         "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  auto flat = read_map_server(dir / "flat.yaml");
  ASSERT_TRUE(flat);
  EXPECT_EQ(flat->at(3, 0), Cell::kOccupied);
}

TEST(Grid2D, ScaleModeRoundTripKeepsProbability) {
  testing::TempDir dir;
  Grid2D g = sample_grid();
  g.occupancy_probability.assign(12, 0.1f);
  g.occupancy_probability[0] = 0.9f;  // (0,0) occupied
  g.at(1, 1) = Cell::kFree;
  MapServerOptions options;
  options.scale_mode = true;
  ASSERT_TRUE(write_map_server(dir / "s.yaml", dir / "s.pgm", g, options));
  auto read = read_map_server(dir / "s.yaml");
  ASSERT_TRUE(read) << read.error().message;
  EXPECT_EQ(read->cells[0], Cell::kOccupied);
  EXPECT_NEAR(read->occupancy_probability[0], 0.9, 1.0 / 255.0);
  EXPECT_NEAR(read->occupancy_probability[5], 0.1, 1.0 / 255.0);
  EXPECT_EQ(read->at(2, 0), Cell::kUnknown);
}

struct BadCase {
  std::string yaml, pgm, expect;
};
class Grid2DBad : public ::testing::TestWithParam<BadCase> {};

TEST_P(Grid2DBad, IsAnErrorNamingFileAndPlace) {
  testing::TempDir dir;
  testing::write_text(dir / "m.yaml", GetParam().yaml);
  if (!GetParam().pgm.empty()) testing::write_text(dir / "m.pgm", GetParam().pgm);
  auto g = read_map_server(dir / "m.yaml");
  ASSERT_FALSE(g);
  EXPECT_EQ(g.error().code, ErrorCode::kBadInput);
  EXPECT_THAT(g.error().message, HasSubstr("m.yaml"));
  EXPECT_THAT(g.error().message, HasSubstr(GetParam().expect));
}

const std::string kPgm = std::string("P5\n2 1\n255\n") + '\xfe' + '\x00';
INSTANTIATE_TEST_SUITE_P(
    Inputs, Grid2DBad,
    ::testing::Values(BadCase{map_yaml("m.pgm"), "", "m.pgm: cannot open"},
                      BadCase{map_yaml("m.pgm"), "P5\n2 2\n255\n\x01\x02", "truncated PGM: 2 x 2 needs at least 4 bytes"},
                      BadCase{map_yaml("m.pgm"), "P5\n30000 30000\n65535\n\x01\x02", "needs at least 1800000000 bytes"},
                      // found by fuzzing: a header ending at the end of the file left the size unchecked
                      BadCase{map_yaml("m.pgm"), "P5\n# P5x?2\n22157657 44\n2555", "needs at least 1949873816 bytes"},
                      BadCase{map_yaml("m.pgm"), "P5\n2 2\n255", "needs at least 4 bytes of pixels from byte 10, the file has 0"},
                      BadCase{map_yaml("m.pgm"), "P2\n3 1\n255\n1    2", "truncated PGM: expected 3 samples, found 2"},
                      BadCase{map_yaml("m.pgm"), "P6\n2 1\n255\n", "not a PGM (magic 'P6'"},
                      BadCase{map_yaml("m.pgm"), "P5\n1000000 1000000\n255\n", "too large"},
                      // found by fuzzing: the product of two 12-digit sizes overflowed
                      BadCase{map_yaml("m.pgm"), "P2\n222255255255\n055255255\n0 1\n", "too large"},
                      BadCase{map_yaml("m.pgm"), "P5\n2 x\n255\n", "byte 5: PGM height 'x'"},
                      BadCase{map_yaml("m.pgm"), "P2\n2 1\n255\n3 300\n", "sample 1: '300'"},
                      BadCase{map_yaml("m.pgm"), "", "m.pgm"},
                      BadCase{"resolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n", kPgm,
                              "missing field 'image'"},
                      BadCase{map_yaml("m.pgm", 0, "mode: fancy\n"), kPgm, "mode"},
                      BadCase{map_yaml("m.pgm", 3), kPgm, "'negate' must be 0 or 1"},
                      BadCase{"image: m.pgm\nresolution: -1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
                              kPgm, "'resolution' must be > 0"},
                      BadCase{"image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\noccupied_thresh: 0.1\nfree_thresh: 0.5\n", kPgm,
                              "free_thresh (0.5) < occupied_thresh (0.1)"},
                      BadCase{"image: m.pgm\nresolution: 1\norigin: [0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n", kPgm,
                              "'origin' must be a list of 3 numbers"},
                      BadCase{"image: m.pgm\nresolution: [1\n", kPgm, "line 3, column"}));

TEST(Grid2D, WriterRefusesInconsistentGrid) {
  testing::TempDir dir;
  Grid2D g = sample_grid();
  g.cells.pop_back();
  EXPECT_FALSE(write_map_server(dir / "m.yaml", dir / "m.pgm", g));
  EXPECT_FALSE(std::filesystem::exists(dir / "m.yaml"));
  MapServerOptions scale;
  scale.scale_mode = true;
  EXPECT_FALSE(write_map_server(dir / "m.yaml", dir / "m.pgm", sample_grid(), scale));  // no probabilities
  EXPECT_FALSE(write_map_server(dir / "missing_dir/m.yaml", dir / "missing_dir/m.pgm", sample_grid()));
}

}  // namespace
}  // namespace texgrid::formats
