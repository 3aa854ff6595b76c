// Floor maps of a synthetic box room: the floor is found, floor.yaml/.pgm read the way ROS map_server
// reads them match the true floor plan, and the probability, slice, color and height maps hold.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <string>

#include "testing/floor_mesh_room.hpp"
#include "pipeline/floor/floor_io.hpp"
#include "pipeline/floor/floor_map.hpp"
#include "testing/temp_dir.hpp"
#include "formats/map_server_reader.hpp"

namespace texgrid {
namespace {
namespace fs = std::filesystem;
using texgrid::testing::TempDir;
using test::FurnishedVoxelRoom;

/// A PGM as map_server's loader sees it (binary P5, maxval 255); row 0 = top of the image.
struct Pgm {
  int width = 0, height = 0;
  std::vector<unsigned char> pixels;
};

Pgm read_pgm(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  const auto token = [&] {  // header tokens, '#' comments skipped (netpbm)
    std::string t;
    while (in >> t && t[0] == '#') std::getline(in, t);
    return t;
  };
  Pgm pgm;
  const std::string magic = token();
  pgm.width = std::stoi(token());
  pgm.height = std::stoi(token());
  const int maxval = std::stoi(token());
  in.get();  // the single whitespace after maxval
  EXPECT_EQ(magic, "P5");
  EXPECT_EQ(maxval, 255);
  pgm.pixels.resize(static_cast<std::size_t>(pgm.width) * pgm.height);
  in.read(reinterpret_cast<char*>(pgm.pixels.data()), static_cast<std::streamsize>(pgm.pixels.size()));
  EXPECT_TRUE(in.good()) << path;
  return pgm;
}

const pipeline::FrozenGrid& room() {
  static const pipeline::FrozenGrid grid = FurnishedVoxelRoom::frozen_grid();
  return grid;
}

TEST(FloorPlane, FindsTheFloorSurfaceOfTheRoom) {
  const auto plane = pipeline::estimate_floor(room());
  ASSERT_TRUE(plane) << plane.error().message;
  EXPECT_NEAR(plane->z, 0.0, 1e-9);  // floor voxels are layer -1: their top face is z = 0
  EXPECT_NEAR(plane->tilt_deg, 0.0, 1e-6);
  EXPECT_EQ(plane->inliers, static_cast<std::size_t>((FurnishedVoxelRoom::kNx + 2) * (FurnishedVoxelRoom::kNy + 2)));
}

TEST(FloorPlane, IgnoresSparseClutterBelowTheFloor) {
  std::vector<pipeline::OccupiedVoxel> occupied = room().occupied();
  std::mt19937_64 rng(7);
  for (int i = 0; i < 40; ++i) {  // stray voxels half a metre below the floor, as from reflections
    pipeline::OccupiedVoxel v;
    v.key = {static_cast<int>(rng() % 60), static_cast<int>(rng() % 50), -11 - static_cast<int>(rng() % 3)};
    occupied.push_back(v);
  }
  std::sort(occupied.begin(), occupied.end(), [](auto& a, auto& b) { return a.key < b.key; });
  occupied.erase(std::unique(occupied.begin(), occupied.end(), [](auto& a, auto& b) { return a.key == b.key; }), occupied.end());
  const pipeline::FrozenGrid grid(FurnishedVoxelRoom::kResolution, occupied, room().free());
  const auto plane = pipeline::estimate_floor(grid);
  ASSERT_TRUE(plane) << plane.error().message;
  EXPECT_NEAR(plane->z, 0.0, 1e-9);
}

TEST(FloorMap, MapServerFilesMatchTheTrueFloorPlan) {
  const auto maps = pipeline::make_floor_maps(room());
  ASSERT_TRUE(maps) << maps.error().message;
  const TempDir dir("floor_test_plan");
  const auto written = pipeline::write_floor_maps(dir, *maps);
  ASSERT_TRUE(written) << written.error().message;

  // The YAML fields map_server reads.
  const YAML::Node yaml = YAML::LoadFile((dir / "floor.yaml").string());
  EXPECT_EQ(yaml["image"].as<std::string>(), "floor.pgm");
  EXPECT_DOUBLE_EQ(yaml["resolution"].as<double>(), 0.05);
  EXPECT_NEAR(yaml["origin"][0].as<double>(), -0.05, 1e-9);
  EXPECT_NEAR(yaml["origin"][1].as<double>(), -0.05, 1e-9);
  EXPECT_DOUBLE_EQ(yaml["origin"][2].as<double>(), 0.0);
  EXPECT_EQ(yaml["negate"].as<int>(), 0);
  EXPECT_DOUBLE_EQ(yaml["occupied_thresh"].as<double>(), 0.65);
  EXPECT_DOUBLE_EQ(yaml["free_thresh"].as<double>(), 0.196);
  EXPECT_EQ(yaml["mode"].as<std::string>(), "trinary");

  const Pgm pgm = read_pgm(dir / "floor.pgm");
  ASSERT_EQ(pgm.width, FurnishedVoxelRoom::kNx + 2);
  ASSERT_EQ(pgm.height, FurnishedVoxelRoom::kNy + 2);
  std::size_t occ_both = 0, occ_any = 0, free_both = 0, free_any = 0, under_table_unknown = 0;
  for (int row = 0; row < pgm.height; ++row) {
    for (int col = 0; col < pgm.width; ++col) {
      const unsigned char p = pgm.pixels[static_cast<std::size_t>(row) * pgm.width + col];
      ASSERT_TRUE(p == 0 || p == 254 || p == 205) << "pixel value " << int(p);
      const double occ = (255.0 - p) / 255.0;  // map_server, negate 0
      const bool map_occ = occ > 0.65, map_free = occ < 0.196;
      const int x = col - 1, y = (pgm.height - 1 - row) - 1;  // image row 0 = max y
      const bool true_occ = FurnishedVoxelRoom::truly_occupied(x, y);
      occ_both += map_occ && true_occ, occ_any += map_occ || true_occ;
      free_both += map_free && !true_occ, free_any += map_free || !true_occ;
      if (FurnishedVoxelRoom::under_table(x, y) && !FurnishedVoxelRoom::leg_column(x, y)) under_table_unknown += !map_occ && !map_free;
    }
  }
  EXPECT_GE(static_cast<double>(occ_both) / occ_any, 0.9);
  EXPECT_GE(static_cast<double>(free_both) / free_any, 0.9);
  EXPECT_EQ(under_table_unknown, 16u * 12u - 4u);  // never seen: unknown, not free
  EXPECT_EQ(maps->stats.occupied_cells, occ_both);
}

TEST(FloorMap, HigherBandSeesTheTableTop) {
  pipeline::FloorConfig config;
  config.floor_z = 0.0;
  config.z_max = 0.8;
  const auto maps = pipeline::make_floor_maps(room(), config);
  ASSERT_TRUE(maps) << maps.error().message;
  const auto& g = maps->occupancy;
  EXPECT_EQ(g.at(FurnishedVoxelRoom::kTableX0 + 5 + 1, FurnishedVoxelRoom::kTableY0 + 5 + 1), formats::Cell::kOccupied);
  EXPECT_EQ(g.at(10 + 1, 10 + 1), formats::Cell::kFree);
}

TEST(FloorMap, CoarserResolutionGathersVoxelColumns) {
  pipeline::FloorConfig config;
  config.resolution = 0.1;
  const auto maps = pipeline::make_floor_maps(room(), config);
  ASSERT_TRUE(maps) << maps.error().message;
  const auto& g = maps->occupancy;
  EXPECT_EQ(g.width, 31);
  EXPECT_EQ(g.height, 26);
  for (int ix = 0; ix < g.width; ++ix) EXPECT_EQ(g.at(ix, 0), formats::Cell::kOccupied) << ix;  // the y = -1 wall
  EXPECT_EQ(g.at(5, 5), formats::Cell::kFree);
  EXPECT_EQ(g.at(23, 18), formats::Cell::kOccupied);  // crate x 2.25..2.55, y 1.75..2.05
}

TEST(FloorMap, SliceAtTableHeightShowsTheTop) {
  pipeline::FloorConfig config;
  config.slice_z = 0.72;
  const auto maps = pipeline::make_floor_maps(room(), config);
  ASSERT_TRUE(maps) << maps.error().message;
  ASSERT_TRUE(maps->slice);
  const auto& s = *maps->slice;
  EXPECT_EQ(s.at(FurnishedVoxelRoom::kTableX0 + 8 + 1, FurnishedVoxelRoom::kTableY0 + 6 + 1), formats::Cell::kOccupied);
  EXPECT_EQ(s.at(FurnishedVoxelRoom::kCrateX0 + 2 + 1, FurnishedVoxelRoom::kCrateY0 + 2 + 1), formats::Cell::kFree);  // crate is lower
  const TempDir dir("floor_test_slice");
  ASSERT_TRUE(pipeline::write_floor_maps(dir, *maps));
  const auto back = formats::read_map_server(dir / "slice.yaml");
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->cells, s.cells);
}

TEST(FloorMap, ProbabilityMapIsMapServerScaleMode) {
  pipeline::FloorConfig raw;  // floor_prob is the belief itself, before the trinary map's clean-up
  raw.spill_sigmas = -1.0, raw.close_gap_m = 0.0, raw.fill_free_gap_m = 0.0;
  const auto maps = pipeline::make_floor_maps(room(), raw);
  ASSERT_TRUE(maps);
  const TempDir dir("floor_test_prob");
  ASSERT_TRUE(pipeline::write_floor_maps(dir, *maps));
  EXPECT_EQ(YAML::LoadFile((dir / "floor_prob.yaml").string())["mode"].as<std::string>(), "scale");
  const auto prob = formats::read_map_server(dir / "floor_prob.yaml");
  ASSERT_TRUE(prob) << prob.error().message;
  const float p_wall = prob->occupancy_probability[static_cast<std::size_t>(20) * prob->width + 0];
  const float p_free = prob->occupancy_probability[static_cast<std::size_t>(5) * prob->width + 5];
  EXPECT_NEAR(p_wall, 1.0 / (1.0 + std::exp(-2.0)), 1.0 / 255);
  EXPECT_NEAR(p_free, 1.0 / (1.0 + std::exp(2.0)), 1.0 / 255);
  EXPECT_EQ(prob->cells, maps->occupancy.cells);
}

TEST(FloorMap, ColorAndHeightViews) {
  const auto maps = pipeline::make_floor_maps(room());
  ASSERT_TRUE(maps);
  const TempDir dir("floor_test_views");
  ASSERT_TRUE(pipeline::write_floor_maps(dir, *maps));
  const cv::Mat color = cv::imread((dir / "floor_color.png").string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(color.empty());
  const int scale = color.cols / (FurnishedVoxelRoom::kNx + 2);
  ASSERT_GE(scale, 1);
  const auto pixel = [&](int x, int y) {  // centre of column (x, y)'s block, BGR
    return color.at<cv::Vec3b>((FurnishedVoxelRoom::kNy - y) * scale + scale / 2, (x + 1) * scale + scale / 2);
  };
  const cv::Vec3b table = pixel(FurnishedVoxelRoom::kTableX0 + 4, FurnishedVoxelRoom::kTableY0 + 4);
  EXPECT_GT(table[2], 2 * table[1]);  // red table top, seen from above (ceiling left out)
  const cv::Vec3b floor = pixel(5, 5);
  EXPECT_GT(floor[2], floor[0]);  // brown floor
  // The scale bar: black pixels in the white strip below the map.
  const cv::Mat strip = color.rowRange((FurnishedVoxelRoom::kNy + 2) * scale, color.rows);
  cv::Mat gray;
  cv::extractChannel(strip, gray, 0);
  EXPECT_GT(cv::countNonZero(gray < 50), 20);

  const cv::Mat height = cv::imread((dir / "floor_height.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(height.type(), CV_16UC1);
  const YAML::Node enc = YAML::LoadFile((dir / "floor_height.yaml").string());
  const auto metres = [&](int x, int y) {
    const int v = height.at<std::uint16_t>(FurnishedVoxelRoom::kNy - y, x + 1);
    return enc["offset"].as<double>() + (v - 1) * enc["scale"].as<double>();
  };
  EXPECT_NEAR(metres(5, 5), 0.0, 1e-3);
  EXPECT_NEAR(metres(FurnishedVoxelRoom::kTableX0 + 4, FurnishedVoxelRoom::kTableY0 + 4), 0.75, 1e-3);
  EXPECT_NEAR(metres(FurnishedVoxelRoom::kCrateX0 + 1, FurnishedVoxelRoom::kCrateY0 + 1), 0.30, 1e-3);
  EXPECT_NEAR(enc["max_z"].as<double>(), 2.0, 0.06);  // walls up to view_z_max, not the ceiling
}

TEST(FloorMap, BadInputs) {
  pipeline::FloorConfig inverted;
  inverted.z_min = 0.5;
  inverted.z_max = 0.1;
  const auto a = pipeline::make_floor_maps(room(), inverted);
  ASSERT_FALSE(a);
  EXPECT_EQ(a.error().code, ErrorCode::kUsage);
  const auto b = pipeline::make_floor_maps(pipeline::FrozenGrid(0.05, {}, {}));
  ASSERT_FALSE(b);
  EXPECT_EQ(b.error().code, ErrorCode::kStageFailed);
  pipeline::FloorConfig bad_res;
  bad_res.resolution = -1.0;
  EXPECT_FALSE(pipeline::make_floor_maps(room(), bad_res));
  // Writing into a folder that does not exist names the file.
  const auto maps = pipeline::make_floor_maps(room());
  ASSERT_TRUE(maps);
  const auto w = pipeline::write_floor_maps("/nonexistent/texgrid", *maps);
  ASSERT_FALSE(w);
  EXPECT_NE(w.error().message.find("floor"), std::string::npos);
}

}  // namespace
}  // namespace texgrid
