// Surfaces inside voxels: the position moments each occupied voxel keeps (VoxelSurface), their
// plane fit, both backends agreeing, lossless .vdb / .ot round trips, files written before the
// moments existed, and bad surface data in either file.
#include <gtest/gtest.h>
#include <openvdb/openvdb.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>

#include "pipeline/grid/octomap/octomap_grid.hpp"
#include "pipeline/grid/openvdb/openvdb_grid.hpp"
#include "pipeline/grid/openvdb/vdb_file_check.hpp"
#include "pipeline/grid/textured_grid.hpp"
#include "pipeline/grid/surface_patch.hpp"
#include "pipeline/grid/voxel_surface.hpp"
#include "testing/temp_dir.hpp"
#include "testing/grid_scenes.hpp"

namespace texgrid::pipeline {
namespace {

using testing::at;
using testing::AnalyticBoxRoom;

const Backend kBackends[] = {Backend::kOpenVdb, Backend::kOctomap};
const auto& kStations = testing::kRoomStations;

/// A room whose floor (z = 0) and walls x = -3.0, y = 2.5 lie on voxel boundaries (their points
/// split over two layers, the voxels' centres 2.5 cm off), the other faces inside voxels.
AnalyticBoxRoom offset_room() {
  AnalyticBoxRoom room;
  room.min = {-3.0, -2.512, 0.0};
  room.max = {3.013, 2.5, 2.537};
  return room;
}

FrozenGrid scan_room(Backend backend, const AnalyticBoxRoom& room, std::uint64_t seed = 21) {
  auto grid = make_textured_grid(backend, GridConfig{});
  for (const Eigen::Vector3d& s : kStations) grid->insert_scan(testing::scan_room(room, s, 80000, 0.006, seed++), at(s));
  return grid->freeze();
}

/// Distance from p to the nearest face of the room, and that face's axis.
double to_room(const AnalyticBoxRoom& room, const Eigen::Vector3d& p, int& axis) {
  double best = 1e9;
  for (int a = 0; a < 3; ++a)
    for (const double plane : {room.min[a], room.max[a]})
      if (std::abs(p[a] - plane) < best) best = std::abs(p[a] - plane), axis = a;
  return best;
}

TEST(VoxelSurface, PlaneFitFindsTheTiltedPlaneInsideItsVoxel) {
  const double res = 0.05;
  const VoxelKey key{10, -4, 3};
  const Eigen::Vector3d normal = Eigen::Vector3d(0.3, -0.2, 1.0).normalized();
  const Eigen::Vector3d point = center_of(key, res) + Eigen::Vector3d(0.004, -0.003, 0.011);
  const Eigen::Vector3d u = normal.unitOrthogonal(), v = normal.cross(u);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> spread(-0.02, 0.02);
  VoxelSurface all, first, second;
  for (int i = 0; i < 400; ++i) {
    const Eigen::Vector3d p = point + spread(rng) * u + spread(rng) * v;
    if (key_of(p, res) != key) continue;
    const auto q = VoxelSurface::offset_of(p, key, res);
    all.add_point(q);
    (i % 2 == 0 ? first : second).add_point(q);
  }
  ASSERT_GT(all.count, 200u);
  first.add(second);
  EXPECT_EQ(first, all);  // integer sums: merging scans is exact and order-free
  const auto patch = fit_surface(all, key, res, face_bit(Face::kPosZ));
  ASSERT_TRUE(patch);
  EXPECT_LT(std::abs((patch->point - point).dot(normal)), 0.0003);  // 1/256 voxel quanta: 0.2 mm
  EXPECT_GT(patch->normal.dot(normal), std::cos(1.0 * M_PI / 180.0));  // turned towards the seen +z face
  EXPECT_LT(patch->thickness, 0.0005);
  EXPECT_FALSE(patch->both_sides);
  // Seen from below only, the normal turns down.
  EXPECT_LT(fit_surface(all, key, res, face_bit(Face::kNegZ))->normal.z(), 0.0);
  // Too few points, or points on a line: no plane.
  VoxelSurface two, line;
  two.add_point({10, 20, 30}), two.add_point({40, 20, 30});
  for (std::uint32_t i = 0; i < 50; ++i) line.add_point({5 * i % 256, 100, 100});
  EXPECT_FALSE(fit_surface(two, key, res, 0));
  EXPECT_FALSE(fit_surface(line, key, res, 0));
  EXPECT_EQ(surface_point(VoxelSurface{}, key, res), center_of(key, res));
}

TEST(VoxelSurface, PooledFitTakesTheNormalFromTheNeighboursAndThePointFromTheVoxel) {
  // A floor z = 0.012 over a 3 x 3 block of voxels; the middle voxel holds one point only.
  const double res = 0.05;
  const VoxelKey middle{0, 0, 0};
  std::vector<VoxelKey> keys;
  std::vector<VoxelSurface> sums;
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy) {
      const VoxelKey k{dx, dy, 0};
      VoxelSurface s;
      const int n = k == middle ? 1 : 30;
      for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d p((dx + (i % 6 + 0.5) / 6.0) * res, (dy + (i / 6 + 0.5) / 5.0) * res, 0.012 + 0.0005 * (i % 3));
        s.add_point(VoxelSurface::offset_of(p, k, res));
      }
      keys.push_back(k), sums.push_back(s);
    }
  std::vector<NeighbourSurface> neighbours;
  for (std::size_t i = 0; i < keys.size(); ++i)
    if (keys[i] != middle) neighbours.push_back({keys[i], &sums[i]});
  const VoxelSurface& own = sums[4];
  ASSERT_EQ(own.count, 1u);
  EXPECT_FALSE(fit_surface(own, middle, res, face_bit(Face::kPosZ)));  // one point spans no plane
  const auto patch = fit_pooled_surface(own, middle, res, face_bit(Face::kPosZ), 3, neighbours);
  ASSERT_TRUE(patch);
  EXPECT_GT(patch->normal.z(), std::cos(2.0 * M_PI / 180.0));
  EXPECT_NEAR(patch->point.z(), 0.012, 0.0003);  // its own point's height, not the voxel centre's 0.025
  EXPECT_EQ(patch->point, surface_point(own, middle, res));
}

TEST(VoxelSurface, SumsStopAtTheirBoundLikeTheColors) {
  VoxelSurface s;
  for (std::uint32_t i = 0; i < VoxelSurface::kMaxPoints + 10; ++i) s.add_point({255, 255, 255});
  EXPECT_EQ(s.count, VoxelSurface::kMaxPoints);
  EXPECT_TRUE(s.plausible());
  EXPECT_LE(s.square[0], std::uint32_t(std::numeric_limits<std::int32_t>::max()));  // fits the backends' int32
  VoxelSurface more;
  more.add_point({1, 1, 1});
  const VoxelSurface before = s;
  s.add(more);
  EXPECT_EQ(s, before);
  VoxelSurface bad = more;
  bad.sum[1] = 300;  // more than 255 per point
  EXPECT_FALSE(bad.plausible());
}

TEST(GridSurfaces, MeanPositionsLieOnTheRoomsFacesWhereVoxelCentresDoNot) {
  const AnalyticBoxRoom room = offset_room();
  const FrozenGrid grids[] = {scan_room(Backend::kOpenVdb, room), scan_room(Backend::kOctomap, room)};
  EXPECT_TRUE(grids[0] == grids[1]);  // the backends agree, surfaces included
  double mean_error = 0, centre_error = 0;
  std::size_t n = 0, fitted = 0, aligned = 0, inward = 0;
  for (const OccupiedVoxel& v : grids[0].occupied()) {
    if (v.surface.count < 3) continue;
    int axis = 0;
    const Eigen::Vector3d p = surface_point(v.surface, v.key, grids[0].resolution());
    mean_error += to_room(room, p, axis);
    int centre_axis = 0;
    centre_error += to_room(room, grids[0].center(v.key), centre_axis);
    ++n;
    // Away from edges (one face within 5 cm), the fitted normal (6+ points) is about that face's,
    // turned into the room.
    int second = 0;
    Eigen::Vector3d q = p;
    q[axis] = 1e6;  // the nearest face on another axis
    if (to_room(room, q, second) < 0.05) continue;
    const auto patch = fit_surface(v.surface, v.key, grids[0].resolution(), v.texture.face_mask);
    if (!patch || v.surface.count < 6) continue;
    ++fitted;
    aligned += std::abs(patch->normal[axis]) > std::cos(25.0 * M_PI / 180.0) ? 1 : 0;
    inward += patch->normal.dot(0.5 * (room.min + room.max) - p) > 0.0 ? 1 : 0;  // towards the stations
  }
  ASSERT_GT(n, 10000u);
  mean_error /= double(n), centre_error /= double(n);
  std::cout << n << " voxels with 3+ points: mean position " << 1000 * mean_error << " mm from its face, centre "
            << 1000 * centre_error << " mm; " << aligned << " of " << fitted << " normals within 25 deg, " << inward << " turned inwards\n";
  EXPECT_LT(mean_error, 0.003);
  EXPECT_LT(mean_error, centre_error / 4);
  ASSERT_GT(fitted, 1000u);
  EXPECT_GT(double(aligned), 0.95 * double(fitted));  // 6 mm range noise on 6+ points: ~10 deg spread
  EXPECT_GT(double(inward), 0.97 * double(fitted));
}

TEST(GridSurfaces, RoundTripsKeepEverySurfaceBitForBit) {
  const AnalyticBoxRoom room = offset_room();
  for (Backend backend : kBackends) {
    const testing::TempDir dir("grid_surface_" + to_string(backend));
    auto grid = make_textured_grid(backend, GridConfig{});
    std::uint64_t seed = 4;
    for (const Eigen::Vector3d& s : kStations) grid->insert_scan(testing::scan_room(room, s, 20000, 0.006, seed++), at(s));
    const FrozenGrid before = grid->freeze();
    std::size_t with_surface = 0;
    for (const OccupiedVoxel& v : before.occupied()) with_surface += v.surface.count > 0 ? 1 : 0;
    ASSERT_GT(with_surface, before.occupied().size() / 2) << to_string(backend);
    ASSERT_TRUE(grid->save(dir).ok());
    auto after = load_grid_file(backend, dir / grid->file_names().front(), GridConfig{});
    ASSERT_TRUE(after.ok()) << after.error().message;
    EXPECT_TRUE(*after == before) << to_string(backend);
  }
}

TEST(GridSurfaces, OctomapFilesWrittenBeforeSurfacesLoadWithVoxelCentres) {
  const std::filesystem::path dir = std::filesystem::path(TEXGRID_TEST_DATA_DIR) / "grid_before_surfaces";
  auto grid = load_grid_file(Backend::kOctomap, dir / "grid_textured.ot", GridConfig{});
  ASSERT_TRUE(grid.ok()) << grid.error().message;
  ASSERT_FALSE(grid->occupied().empty());
  for (const OccupiedVoxel& v : grid->occupied()) {
    EXPECT_EQ(v.surface.count, 0u);
    EXPECT_EQ(surface_point(v.surface, v.key, grid->resolution()), grid->center(v.key));
  }
  // grid.vdb files of that time carry no digest of their grid data, so texgrid cannot check them
  // before OpenVDB parses them: refused, naming the file and the way out.
  const auto vdb = load_grid_file(Backend::kOpenVdb, dir / "grid.vdb", GridConfig{});
  ASSERT_FALSE(vdb.ok());
  EXPECT_EQ(vdb.error().code, ErrorCode::kBadInput);
  EXPECT_NE(vdb.error().message.find("grid.vdb"), std::string::npos) << vdb.error().message;
  EXPECT_NE(vdb.error().message.find("rebuild the map with `texgrid build`"), std::string::npos) << vdb.error().message;
}

std::string read_all(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}
void write_all(const std::filesystem::path& p, const std::string& bytes) { std::ofstream(p, std::ios::binary) << bytes; }

TEST(GridSurfaces, BadSurfaceSectionsInOtFilesAreErrorsNamingFileAndByte) {
  const testing::TempDir dir("grid_surface_bad_ot");
  auto grid = make_textured_grid(Backend::kOctomap, GridConfig{});
  grid->insert_scan(testing::scan_room(offset_room(), kStations[0], 3000, 0.006, 9), at(kStations[0]));
  ASSERT_TRUE(grid->save(dir).ok());
  const std::string good = read_all(dir / kOctomapTexturedFile);
  const std::size_t tag = good.rfind("texgrid_surfaces ");
  ASSERT_NE(tag, std::string::npos);
  const std::size_t first_record = good.find('\n', tag) + 1;
  const auto load = [&](const std::string& bytes) {
    write_all(dir / "bad.ot", bytes);
    return load_grid_file(Backend::kOctomap, dir / "bad.ot", GridConfig{});
  };
  const auto expect_error = [&](const std::string& bytes, const std::string& says) {
    const auto r = load(bytes);
    ASSERT_FALSE(r.ok()) << says;
    EXPECT_EQ(r.error().code, ErrorCode::kBadInput);
    EXPECT_NE(r.error().message.find("bad.ot"), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find(says), std::string::npos) << r.error().message;
  };
  expect_error(good.substr(0, good.size() - 7), "bytes long");                      // truncated record
  expect_error(good + "x", "bytes long");                                            // trailing byte
  expect_error(good.substr(0, tag) + "texgrid_surfacez" + good.substr(tag + 16), "unexpected bytes after the tree");
  std::string implausible = good;
  implausible[first_record + 12] = char(0xff), implausible[first_record + 15] = char(0x7f);  // count 2^31 - 1
  expect_error(implausible, "byte " + std::to_string(first_record) + " (surface record 0)");
  std::string unordered = good;  // record 1's key before record 0's
  std::swap_ranges(unordered.begin() + long(first_record), unordered.begin() + long(first_record) + 12,
                   unordered.begin() + long(first_record) + 52);
  expect_error(unordered, "not in increasing order");
  // Without the section the tree loads as before, surfaces left at the voxel centres.
  const auto old = load(good.substr(0, tag));
  ASSERT_TRUE(old.ok()) << old.error().message;
  for (const OccupiedVoxel& v : old->occupied()) EXPECT_EQ(v.surface.count, 0u);
}

TEST(GridSurfaces, BadSurfaceGridsInVdbFilesAreErrorsNamingFileAndGrid) {
  const testing::TempDir dir("grid_surface_bad_vdb");
  auto grid = make_textured_grid(Backend::kOpenVdb, GridConfig{});
  grid->insert_scan(testing::scan_room(offset_room(), kStations[0], 3000, 0.006, 9), at(kStations[0]));
  ASSERT_TRUE(grid->save(dir).ok());
  openvdb::initialize();
  openvdb::io::File in((dir / kOpenVdbFile).string());
  in.open();
  const auto meta = in.getMetadata();
  openvdb::GridPtrVec grids = *in.getGrids();
  in.close();
  // Rewrites grid.vdb as bad.vdb with `edit` applied to the grids.
  const auto rewrite = [&](const std::function<void(openvdb::GridPtrVec&)>& edit) {
    openvdb::GridPtrVec copy;
    for (const auto& g : grids) copy.push_back(g->deepCopyGrid());
    edit(copy);
    openvdb::io::File out((dir / "bad.vdb").string());
    out.write(copy, *meta);
    out.close();
    EXPECT_TRUE(stamp_openvdb_digest(dir / "bad.vdb").ok());
    return load_grid_file(Backend::kOpenVdb, dir / "bad.vdb", GridConfig{});
  };
  const auto named = [](openvdb::GridPtrVec& g, const std::string& name) {
    return *std::find_if(g.begin(), g.end(), [&](const auto& p) { return p->getName() == name; });
  };
  const auto negative = rewrite([&](openvdb::GridPtrVec& g) {
    auto points = openvdb::gridPtrCast<openvdb::Int32Grid>(named(g, "point_count"));
    points->tree().setValueOn(points->cbeginValueOn().getCoord(), -5);
  });
  ASSERT_FALSE(negative.ok());
  EXPECT_NE(negative.error().message.find("bad.vdb"), std::string::npos) << negative.error().message;
  EXPECT_NE(negative.error().message.find("point_count"), std::string::npos) << negative.error().message;
  const auto missing = rewrite([&](openvdb::GridPtrVec& g) { std::erase(g, named(g, "position_cross")); });
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("no grid named 'position_cross'"), std::string::npos) << missing.error().message;
  const auto unchanged = rewrite([](openvdb::GridPtrVec&) {});
  ASSERT_TRUE(unchanged.ok()) << unchanged.error().message;
  EXPECT_TRUE(*unchanged == grid->freeze());
}

}  // namespace
}  // namespace texgrid::pipeline
