// `texgrid floor MAPDIR` and `texgrid mesh MAPDIR` on maps built by the real TexturedGrid (both
// backends) from simulated panoramic scans of a furnished room: the floor map matches the true
// floor plan (IoU >= 0.9) and every mesh style and format comes out readable.
#include <assimp/Importer.hpp>
#include <assimp/scene.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "testing/floor_mesh_scanned_room.hpp"
#include "formats/cloud_io.hpp"
#include "formats/grid2d.hpp"
#include "formats/map_server_reader.hpp"
#include "pipeline/grid/map_dir.hpp"
#include "pipeline/grid/textured_grid.hpp"
#include "testing/temp_dir.hpp"
#include "testing/texgrid_cli.hpp"

namespace texgrid {
namespace {
namespace fs = std::filesystem;
using texgrid::testing::TempDir;
using test::ScannedRoom;

/// Runs the texgrid binary with `args`; returns its exit code (logs go to DIR/log.txt).
int texgrid(const std::string& args, const fs::path& log) { return testing::run_texgrid_logged(args, log); }

/// MAPDIR of the scanned room in a temp folder, removed when the returned TempDir goes.
TempDir build_map(pipeline::Backend backend, const std::string& name, std::size_t points_per_scan) {
  const ScannedRoom room;
  pipeline::GridConfig config;
  config.resolution = 0.05;
  auto grid = pipeline::make_textured_grid(backend, config);
  std::uint64_t seed = 1;
  for (const auto& station : room.stations()) {
    formats::Pose3 T_world_sensor = formats::Pose3::Identity();
    T_world_sensor.translation() = station;
    grid->insert_scan(room.scan(station, points_per_scan, 0.002, seed++), T_world_sensor);
  }
  TempDir dir("floor_cli_" + name);
  const auto st = pipeline::write_map(dir, *grid, grid->freeze(), {});
  EXPECT_TRUE(st) << st.error().message;
  return dir;
}

struct Iou {
  double occupied = 0, free = 0;
};

Iou floor_iou(const formats::Grid2D& map, const ScannedRoom& room) {
  std::size_t occ_and = 0, occ_or = 0, free_and = 0, free_or = 0;
  for (int iy = 0; iy < map.height; ++iy) {
    for (int ix = 0; ix < map.width; ++ix) {
      const Eigen::Vector2d corner = map.origin + map.resolution * Eigen::Vector2d(ix, iy);
      const auto truth = room.truth(corner.x(), corner.y(), map.resolution);
      const bool occ = map.at(ix, iy) == formats::Cell::kOccupied, fre = map.at(ix, iy) == formats::Cell::kFree;
      const bool t_occ = truth == ScannedRoom::Truth::kOccupied, t_free = truth == ScannedRoom::Truth::kFree;
      occ_and += occ && t_occ, occ_or += occ || t_occ;
      free_and += fre && t_free, free_or += fre || t_free;
    }
  }
  return {static_cast<double>(occ_and) / occ_or, static_cast<double>(free_and) / free_or};
}

TEST(FloorMeshCli, OpenVdbMapGivesTheTrueFloorPlanAndMeshes) {
  const TempDir dir = build_map(pipeline::Backend::kOpenVdb, "openvdb", 150000);
  const fs::path log = dir / "log.txt";
  ASSERT_EQ(texgrid("floor " + dir.string() + " --slice-z 0.2", log), 0) << log;
  const auto map = formats::read_map_server(dir / "floor.yaml");
  ASSERT_TRUE(map) << map.error().message;
  const Iou iou = floor_iou(*map, ScannedRoom());
  EXPECT_GE(iou.occupied, 0.9);
  EXPECT_GE(iou.free, 0.9);
  std::cout << "floor IoU occupied " << iou.occupied << ", free " << iou.free << "\n";
  for (const char* file : {"floor_prob.yaml", "floor_prob.pgm", "slice.yaml", "slice.pgm", "floor_color.png",
                           "floor_height.png", "floor_height.yaml"}) {
    EXPECT_TRUE(fs::exists(dir / file)) << file;
  }

  ASSERT_EQ(texgrid("mesh " + dir.string() + " -o " + (dir / "blocks.glb").string(), log), 0) << log;
  ASSERT_EQ(texgrid("mesh " + dir.string() + " -o " + (dir / "smooth.ply").string() + " --style smooth", log), 0) << log;
  ASSERT_EQ(texgrid("mesh " + dir.string() + " -o " + (dir / "centres.ply").string() + " --points", log), 0) << log;
  for (const char* file : {"blocks.glb", "smooth.ply"}) {
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile((dir / file).string(), 0);
    ASSERT_NE(scene, nullptr) << file << ": " << importer.GetErrorString();
    ASSERT_GE(scene->mNumMeshes, 1u);
    const aiMesh* mesh = scene->mMeshes[0];
    EXPECT_GT(mesh->mNumFaces, 1000u) << file;
    EXPECT_TRUE(mesh->HasVertexColors(0)) << file;
    aiVector3D lo(1e9f), hi(-1e9f);
    for (unsigned i = 0; i < mesh->mNumVertices; ++i) {
      lo = aiVector3D(std::min(lo.x, mesh->mVertices[i].x), std::min(lo.y, mesh->mVertices[i].y), std::min(lo.z, mesh->mVertices[i].z));
      hi = aiVector3D(std::max(hi.x, mesh->mVertices[i].x), std::max(hi.y, mesh->mVertices[i].y), std::max(hi.z, mesh->mVertices[i].z));
    }
    EXPECT_NEAR(lo.x, 0.0, 0.1) << file;  // the room's walls, within two voxels
    EXPECT_NEAR(hi.x, 3.0125, 0.1) << file;
    EXPECT_NEAR(hi.z, 2.4125, 0.1) << file;
  }
  const auto centres = formats::read_cloud(dir / "centres.ply");
  ASSERT_TRUE(centres) << centres.error().message;
  EXPECT_TRUE(centres->cloud.has_colors());
  EXPECT_GT(centres->cloud.size(), 10000u);
}

TEST(FloorMeshCli, OctomapMapWorksTheSameWay) {
  const TempDir dir = build_map(pipeline::Backend::kOctomap, "octomap", 60000);
  const fs::path log = dir / "log.txt";
  ASSERT_EQ(texgrid("floor " + dir.string() + " --resolution 0.1", log), 0) << log;
  const auto map = formats::read_map_server(dir / "floor.yaml");
  ASSERT_TRUE(map) << map.error().message;
  EXPECT_DOUBLE_EQ(map->resolution, 0.1);
  EXPECT_GE(floor_iou(*map, ScannedRoom()).occupied, 0.8);
  ASSERT_EQ(texgrid("mesh " + dir.string() + " -o " + (dir / "room.stl").string(), log), 0) << log;
  ASSERT_EQ(texgrid("mesh " + dir.string() + " -o " + (dir / "room.obj").string() + " --style smooth", log), 0) << log;
  EXPECT_TRUE(fs::exists(dir / "room.mtl"));
}

TEST(FloorMeshCli, BadArgumentsAndInputs) {
  const TempDir dir("floor_cli_bad");
  const fs::path log = dir / "log.txt";
  EXPECT_EQ(texgrid("mesh " + (dir / "missing").string() + " -o " + (dir / "x.ply").string(), log), 2);
  EXPECT_EQ(texgrid("floor " + (dir / "missing").string(), log), 2);
  EXPECT_EQ(texgrid("mesh " + dir.string() + " -o x.ply --style wavy", log), 1);
  EXPECT_EQ(texgrid("floor " + dir.string() + " --floor-z low", log), 1);
  EXPECT_EQ(texgrid("floor", log), 1);
}

}  // namespace
}  // namespace texgrid
