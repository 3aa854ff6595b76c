// TexturedGrid on synthetic scenes: faces, accuracy against an analytic room, the two
// backends agreeing, determinism, lossless .vdb / .ot round trips, bad files.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <iterator>

#include "pipeline/grid/map_dir.hpp"
#include "pipeline/grid/octomap/octomap_grid.hpp"
#include "pipeline/grid/openvdb/openvdb_grid.hpp"
#include "pipeline/grid/textured_grid.hpp"
#include "testing/temp_dir.hpp"
#include "testing/grid_scenes.hpp"

namespace texgrid::pipeline {
namespace {

using testing::at;
using testing::AnalyticBoxRoom;

const Backend kBackends[] = {Backend::kOpenVdb, Backend::kOctomap};
const auto& kStations = testing::kRoomStations;

FrozenGrid build_room(Backend backend, const GridConfig& config, std::size_t points_per_scan) {
  auto grid = make_textured_grid(backend, config);
  std::uint64_t seed = 11;
  for (const Eigen::Vector3d& s : kStations) {
    grid->insert_scan(testing::scan_room(AnalyticBoxRoom{}, s, points_per_scan, 0.006, seed++), at(s));
  }
  return grid->freeze();
}

/// A vertical wall of points in the plane x = 2.025 (centre of voxel column 40), |y| < 1, 0 < z < 2.
formats::ColorCloud wall_points(const Eigen::Vector3d& station) {
  formats::ColorCloud cloud;
  for (double y = -0.99; y < 1.0; y += 0.02) {
    for (double z = 0.01; z < 2.0; z += 0.02) cloud.points.push_back((Eigen::Vector3d(2.025, y, z) - station).cast<float>());
  }
  return cloud;
}

TEST(GridFaces, WallScannedFromBothSidesKeepsBothFaces) {
  const Eigen::Vector3d left(0.0, 0.0, 1.0), right(4.0, 0.0, 1.0);
  for (Backend backend : kBackends) {
    auto one_side = make_textured_grid(backend, GridConfig{});
    one_side->insert_scan(wall_points(left), at(left));
    auto both = make_textured_grid(backend, GridConfig{});
    both->insert_scan(wall_points(left), at(left));
    both->insert_scan(wall_points(right), at(right));
    const VoxelKey k{40, 3, 20};  // a voxel in the middle of the wall
    const FrozenGrid a = one_side->freeze(), b = both->freeze();
    ASSERT_TRUE(a.find(k) && b.find(k)) << to_string(backend);
    const OccupiedVoxel& va = a.occupied()[*a.find(k)];
    const OccupiedVoxel& vb = b.occupied()[*b.find(k)];
    EXPECT_TRUE(va.face_observed(Face::kNegX));
    EXPECT_FALSE(va.face_observed(Face::kPosX));
    EXPECT_TRUE(vb.face_observed(Face::kNegX));
    EXPECT_TRUE(vb.face_observed(Face::kPosX));
  }
}

TEST(GridFaces, TableUndersideSeenOnlyFromAboveIsUnobserved) {
  const Eigen::Vector3d scanner(0.0, 0.0, 1.5);  // the Riegl's height in the paper
  formats::ColorCloud top;
  for (double x = 0.51; x < 1.5; x += 0.02) {
    for (double y = -0.49; y < 0.5; y += 0.02) top.points.push_back((Eigen::Vector3d(x, y, 0.775) - scanner).cast<float>());
  }
  for (Backend backend : kBackends) {
    auto grid = make_textured_grid(backend, GridConfig{});
    grid->insert_scan(top, at(scanner));
    const FrozenGrid frozen = grid->freeze();
    ASSERT_GT(frozen.occupied().size(), 300u);
    for (const OccupiedVoxel& v : frozen.occupied()) {
      EXPECT_TRUE(v.face_observed(Face::kPosZ));
      EXPECT_FALSE(v.face_observed(Face::kNegZ)) << "underside flagged seen at " << v.key.x << "," << v.key.y;
      EXPECT_FALSE(v.face_observed(Face::kPosX));  // turned away from the scanner at x = 0
    }
  }
}

TEST(GridAccuracy, PrecisionAndRecallAgainstAnalyticRoom) {
  const AnalyticBoxRoom room;
  // The room's faces lie on voxel centres, so the true surface is the shell of keys below.
  const VoxelKey lo = key_of(room.min, 0.05), hi = key_of(room.max, 0.05);
  const auto on_shell = [&](const VoxelKey& k) {
    bool inside = true, on_face = false;
    for (int a = 0; a < 3; ++a) {
      inside = inside && k[a] >= lo[a] && k[a] <= hi[a];
      on_face = on_face || k[a] == lo[a] || k[a] == hi[a];
    }
    return inside && on_face;
  };
  const std::size_t shell = 2 * ((hi.x - lo.x + 1) * (hi.y - lo.y + 1) + (hi.x - lo.x + 1) * (hi.z - lo.z + 1) +
                                 (hi.y - lo.y + 1) * (hi.z - lo.z + 1)) -
                            4 * ((hi.x - lo.x + 1) + (hi.y - lo.y + 1) + (hi.z - lo.z + 1)) + 8;
  const FrozenGrid frozen = build_room(Backend::kOpenVdb, GridConfig{}, 150000);
  std::size_t true_positive = 0;
  for (const OccupiedVoxel& v : frozen.occupied()) true_positive += on_shell(v.key) ? 1 : 0;
  const double precision = static_cast<double>(true_positive) / frozen.occupied().size();
  const double recall = static_cast<double>(true_positive) / shell;
  EXPECT_GE(precision, 0.95);
  EXPECT_GE(recall, 0.95);
  std::cout << "room: " << frozen.occupied().size() << " occupied, precision " << precision << ", recall " << recall
            << "\n";
  EXPECT_EQ(frozen.state(key_of(Eigen::Vector3d(0.5, 0.5, 1.0), 0.05)), VoxelState::kFree);
  EXPECT_EQ(frozen.state(key_of(Eigen::Vector3d(5.0, 0.5, 1.0), 0.05)), VoxelState::kUnknown);
}

TEST(GridBackends, OctomapAndOpenVdbAgree) {
  const FrozenGrid vdb = build_room(Backend::kOpenVdb, GridConfig{}, 40000);
  const FrozenGrid oct = build_room(Backend::kOctomap, GridConfig{}, 40000);
  std::size_t agree = 0;
  double color_error = 0.0;
  for (const OccupiedVoxel& v : vdb.occupied()) {
    const auto i = oct.find(v.key);
    if (!i) continue;
    ++agree;
    const auto a = v.mean_color(), b = oct.occupied()[*i].mean_color();
    ASSERT_EQ(a.has_value(), b.has_value());
    if (a) color_error += std::abs(a->r - b->r) + std::abs(a->g - b->g) + std::abs(a->b - b->b);
  }
  EXPECT_GE(static_cast<double>(agree) / vdb.occupied().size(), 0.99);
  EXPECT_LE(color_error / (3.0 * agree), 1.0);
  EXPECT_TRUE(vdb == oct) << "the backends apply identical updates, so they agree exactly";
  EXPECT_EQ(vdb.free().size(), oct.free().size());
}

TEST(GridBackends, DeterministicAcrossThreadsAndDedupeStrategies) {
  GridConfig one_thread, sorted_dedupe;
  one_thread.threads = 1;
  sorted_dedupe.dense_dedupe_max_voxels = 0;
  const FrozenGrid reference = build_room(Backend::kOpenVdb, GridConfig{}, 20000);
  EXPECT_TRUE(build_room(Backend::kOpenVdb, one_thread, 20000) == reference);
  EXPECT_TRUE(build_room(Backend::kOpenVdb, sorted_dedupe, 20000) == reference);
}

TEST(GridFiles, RoundTripsAreLossless) {
  for (Backend backend : kBackends) {
    const testing::TempDir dir("grid_test_" + to_string(backend));
    auto grid = make_textured_grid(backend, GridConfig{});
    std::uint64_t seed = 3;
    for (const Eigen::Vector3d& s : kStations) grid->insert_scan(testing::scan_room(AnalyticBoxRoom{}, s, 20000, 0.006, seed++), at(s));
    const FrozenGrid before = grid->freeze();
    ASSERT_TRUE(grid->save(dir).ok());
    for (const std::string& name : grid->file_names()) EXPECT_TRUE(std::filesystem::exists(dir / name)) << name;
    auto after = load_grid_file(backend, dir / grid->file_names().front(), GridConfig{});
    ASSERT_TRUE(after.ok()) << after.error().message;
    EXPECT_TRUE(*after == before) << to_string(backend);
  }
}

TEST(GridFiles, StockOctomapToolsReadGridOtAndBt) {
  if (std::system("command -v convert_octree > /dev/null 2>&1") != 0) GTEST_SKIP() << "octomap-tools not installed";
  const testing::TempDir dir("grid_test_stock");
  auto grid = make_textured_grid(Backend::kOctomap, GridConfig{});
  grid->insert_scan(testing::scan_room(AnalyticBoxRoom{}, kStations[0], 20000, 0.006, 5), at(kStations[0]));
  ASSERT_TRUE(grid->save(dir).ok());
  for (const char* name : {kOctomapColorFile, kOctomapBinaryFile}) {
    const auto out = dir / (std::string("converted_") + name + ".ot");
    const std::string cmd = "convert_octree " + (dir / name).string() + " " + out.string() + " > /dev/null 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << name;
    EXPECT_GT(std::filesystem::file_size(out), 1000u) << name;
  }
  // The lossless textured tree is its own type: stock tools cannot create it (documented).
  // (convert_octree then falls back to guessing a legacy format and writes whatever that gives.)
  const std::string cmd = "convert_octree " + (dir / kOctomapTexturedFile).string() + " " +
                          (dir / "textured_copy.ot").string() + " > " + (dir / "convert.log").string() + " 2>&1";
  std::system(cmd.c_str());
  std::ifstream log(dir / "convert.log");
  const std::string text{std::istreambuf_iterator<char>(log), std::istreambuf_iterator<char>()};
  EXPECT_NE(text.find("Could not create octree of type TexturedOcTree"), std::string::npos) << text;
}

TEST(GridFiles, BadFilesAreErrorsNamingTheFile) {
  const testing::TempDir dir("grid_test_bad");
  for (Backend backend : kBackends) {
    auto missing = load_grid_file(backend, dir / "nothing_here", GridConfig{});
    ASSERT_FALSE(missing.ok());
    EXPECT_NE(missing.error().message.find("nothing_here"), std::string::npos);
    std::ofstream(dir / "garbage") << "not a grid at all\n";
    auto garbage = load_grid_file(backend, dir / "garbage", GridConfig{});
    ASSERT_FALSE(garbage.ok()) << to_string(backend);
    EXPECT_EQ(garbage.error().code, ErrorCode::kBadInput);
    EXPECT_NE(garbage.error().message.find("garbage"), std::string::npos);
  }
  // A stock OcTree (.bt-derived .ot) is not a TexturedOcTree.
  auto grid = make_textured_grid(Backend::kOctomap, GridConfig{});
  ASSERT_TRUE(grid->save(dir).ok());
  auto wrong_type = load_grid_file(Backend::kOctomap, dir / kOctomapColorFile, GridConfig{});
  ASSERT_FALSE(wrong_type.ok());
  EXPECT_NE(wrong_type.error().message.find("ColorOcTree"), std::string::npos) << wrong_type.error().message;
  auto no_map = load_map(dir / "no_such_map");
  ASSERT_FALSE(no_map.ok());
  EXPECT_NE(no_map.error().message.find("map.yaml"), std::string::npos);
  std::ofstream(dir / "map.yaml") << "backend: leveldb\nresolution: 0.05\n";
  auto bad_backend = load_map(dir);
  ASSERT_FALSE(bad_backend.ok());
  EXPECT_NE(bad_backend.error().message.find("leveldb"), std::string::npos);
}

}  // namespace
}  // namespace texgrid::pipeline
