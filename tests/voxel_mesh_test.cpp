// Voxel meshes: exposed faces only, greedy merging keeps the enclosed volume, the blocky mesh of a
// closed box room is a closed oriented 2-manifold of the right topology, the smooth mesh encloses
// about the same volume, and every file format reads back through assimp's importer.
#include <assimp/Importer.hpp>
#include <assimp/scene.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>

#include "testing/floor_mesh_room.hpp"
#include "pipeline/mesh/mesh_io.hpp"
#include "pipeline/mesh/voxel_mesher.hpp"
#include "testing/temp_dir.hpp"

namespace texgrid {
namespace {
namespace fs = std::filesystem;
using texgrid::testing::TempDir;
using pipeline::ColoredMesh;
using test::FurnishedVoxelRoom;

const pipeline::VoxelSet& room_voxels() {
  static const pipeline::VoxelSet set = pipeline::voxel_set_of(FurnishedVoxelRoom::frozen_grid());
  return set;
}

double voxel_volume(const pipeline::VoxelSet& set) {
  return static_cast<double>(set.voxels.size()) * std::pow(set.resolution, 3);
}

/// Topology of a mesh after welding vertices at identical positions.
struct Topology {
  long vertices = 0, edges = 0, faces = 0;
  bool closed_oriented = true;  ///< every directed edge once, and its reverse once
  long euler() const { return vertices - edges + faces; }
};

Topology topology(const ColoredMesh& mesh) {
  std::map<std::array<float, 3>, int> welded;
  std::vector<int> id(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const auto& v = mesh.vertices[i];
    id[i] = welded.emplace(std::array<float, 3>{v.x(), v.y(), v.z()}, static_cast<int>(welded.size())).first->second;
  }
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) ++directed[{id[t[k]], id[t[(k + 1) % 3]]}];
  }
  Topology topo;
  topo.vertices = static_cast<long>(welded.size());
  topo.faces = static_cast<long>(mesh.triangles.size());
  for (const auto& [edge, count] : directed) {
    const auto reverse = directed.find({edge.second, edge.first});
    if (count != 1 || reverse == directed.end() || reverse->second != 1) topo.closed_oriented = false;
  }
  topo.edges = static_cast<long>(directed.size()) / 2;
  return topo;
}

TEST(BlockMesh, DropsFacesBetweenOccupiedVoxels) {
  pipeline::VoxelSet pair;
  pair.voxels = {{{0, 0, 0}, {10, 20, 30}}, {{1, 0, 0}, {10, 20, 30}}};
  const auto unmerged = pipeline::mesh_blocks(pair, {.greedy = false});
  EXPECT_EQ(unmerged.stats.exposed_faces, 10u);
  EXPECT_EQ(unmerged.mesh.num_triangles(), 20u);
  const auto merged = pipeline::mesh_blocks(pair);
  EXPECT_EQ(merged.mesh.num_triangles(), 12u);  // a 2 x 1 x 1 box: six rectangles
  EXPECT_NEAR(pipeline::signed_volume(merged.mesh), 2 * std::pow(0.05, 3), 1e-9);  // float vertices
  pair.voxels[1].color = {10, 20, 31};  // different colors: merged only within the tolerance
  EXPECT_EQ(pipeline::mesh_blocks(pair, {.color_tolerance = 0}).mesh.num_triangles(), 20u);
  const auto tolerant = pipeline::mesh_blocks(pair, {.color_tolerance = 1});
  EXPECT_EQ(tolerant.mesh.num_triangles(), 12u);
  // The four long sides are merged and get the mean (30.5 rounds to 31); the two ends keep their own.
  std::size_t mean_colored = 0;
  for (const auto& c : tolerant.mesh.colors) mean_colored += c == formats::Rgb{10, 20, 31};
  EXPECT_EQ(mean_colored, 4u * 4u + 4u);
}

TEST(BlockMesh, ColorToleranceMergesNoiseTexturedFloors) {
  // A 40 x 40 floor slab whose colors scatter +-6 around a carpet blue, as the lab's noise texture.
  pipeline::VoxelSet floor;
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> noise(-6, 6);
  for (int x = 0; x < 40; ++x) {
    for (int y = 0; y < 40; ++y) {
      const auto c = [&](int base) { return static_cast<std::uint8_t>(base + noise(rng)); };
      floor.voxels.push_back({{x, y, 0}, {c(70), c(95), c(130)}});
    }
  }
  const auto exact = pipeline::mesh_blocks(floor, {.color_tolerance = 0});
  const auto tolerant = pipeline::mesh_blocks(floor, {.color_tolerance = 12});
  EXPECT_LT(tolerant.mesh.num_triangles() * 20, exact.mesh.num_triangles());
  EXPECT_NEAR(pipeline::signed_volume(tolerant.mesh), voxel_volume(floor), 1e-6);
  for (const auto& c : tolerant.mesh.colors) {  // means stay inside the input's spread
    EXPECT_TRUE(c.r >= 64 && c.r <= 76 && c.g >= 89 && c.g <= 101 && c.b >= 124 && c.b <= 136);
  }
}

TEST(BlockMesh, UnmergedRoomIsAClosedManifoldOfTheRightTopology) {
  const auto result = pipeline::mesh_blocks(room_voxels(), {.greedy = false});
  const Topology topo = topology(result.mesh);
  EXPECT_TRUE(topo.closed_oriented);
  // Outer surface: a sphere (2). Inner surface: the table's four legs join its top to the floor,
  // three handles (2 - 2 * 3 = -4). The crate only dents it.
  EXPECT_EQ(topo.euler(), -2);
  EXPECT_NEAR(pipeline::signed_volume(result.mesh), voxel_volume(room_voxels()), 1e-6);
}

TEST(BlockMesh, GreedyMergingKeepsVolumeBoundsAndColors) {
  const auto unmerged = pipeline::mesh_blocks(room_voxels(), {.greedy = false});
  const auto merged = pipeline::mesh_blocks(room_voxels());
  EXPECT_LT(merged.mesh.num_triangles() * 20, unmerged.mesh.num_triangles());
  // T-junctions break edge pairing, not closedness: the enclosed volume is the same.
  EXPECT_NEAR(pipeline::signed_volume(merged.mesh), voxel_volume(room_voxels()), 1e-6);
  const auto b = pipeline::compute_bounds(merged.mesh);
  EXPECT_TRUE(b.min.isApprox(Eigen::Vector3f(-0.05f, -0.05f, -0.05f)));
  EXPECT_TRUE(b.max.isApprox(Eigen::Vector3f(3.05f, 2.55f, 2.45f)));
  const std::set<std::array<int, 3>> palette = {
      {150, 120, 90}, {200, 200, 180}, {180, 200, 220}, {180, 40, 30}, {40, 90, 200}, {128, 128, 128}};
  ASSERT_TRUE(merged.mesh.valid());
  for (const auto& t : merged.mesh.triangles) {
    const auto& c = merged.mesh.colors[t[0]];
    EXPECT_TRUE(palette.count({c.r, c.g, c.b}));
    EXPECT_EQ(merged.mesh.colors[t[1]], c);  // flat per face
    EXPECT_EQ(merged.mesh.colors[t[2]], c);
  }
}

TEST(SmoothMesh, EnclosesAboutTheVoxelVolumeWithNearbyColors) {
  const auto result = pipeline::mesh_smooth(room_voxels());
  ASSERT_GT(result.mesh.num_triangles(), 1000u);
  ASSERT_TRUE(result.mesh.valid());
  EXPECT_EQ(result.stats.uncolored_vertices, 0u);
  const double volume = pipeline::signed_volume(result.mesh);
  EXPECT_GT(volume, 0.0);  // wound counter-clockwise from outside
  EXPECT_NEAR(volume / voxel_volume(room_voxels()), 1.0, 0.25);
  const auto b = pipeline::compute_bounds(result.mesh);
  EXPECT_TRUE((b.min.array() > -0.1f).all() && (b.max.array() < Eigen::Array3f(3.1f, 2.6f, 2.5f)).all());
  // Vertices on the crate's top (z 0.3, inside its footprint) are crate-colored.
  int crate_top = 0;
  for (std::size_t i = 0; i < result.mesh.vertices.size(); ++i) {
    const auto& v = result.mesh.vertices[i];
    if (std::abs(v.z() - 0.3f) < 0.02f && v.x() > 2.3f && v.x() < 2.5f && v.y() > 1.8f && v.y() < 2.0f) {
      ++crate_top;
      EXPECT_EQ(result.mesh.colors[i], FurnishedVoxelRoom::kCrate);
    }
  }
  EXPECT_GT(crate_top, 0);
  const auto again = pipeline::mesh_smooth(room_voxels());
  EXPECT_EQ(again.mesh.vertices, result.mesh.vertices);  // deterministic
}

TEST(VoxelMesh, EmptySetGivesEmptyMeshes) {
  const pipeline::VoxelSet empty;
  EXPECT_TRUE(pipeline::mesh_blocks(empty).mesh.triangles.empty());
  EXPECT_TRUE(pipeline::mesh_smooth(empty).mesh.triangles.empty());
}

/// Reads `path` with assimp and checks faces, bounds and (unless STL) colors against `mesh`.
void expect_reads_back(const fs::path& path, const ColoredMesh& mesh, bool colors) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path.string(), 0);
  ASSERT_NE(scene, nullptr) << path << ": " << importer.GetErrorString();
  std::size_t faces = 0;
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = Eigen::Vector3f::Constant(-1e9f);
  std::set<std::array<int, 3>> written_colors, read_colors;
  for (const auto& c : mesh.colors) written_colors.insert({c.r, c.g, c.b});
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* am = scene->mMeshes[m];
    faces += am->mNumFaces;
    for (unsigned f = 0; f < am->mNumFaces; ++f) ASSERT_EQ(am->mFaces[f].mNumIndices, 3u);
    for (unsigned i = 0; i < am->mNumVertices; ++i) {
      const Eigen::Vector3f p(am->mVertices[i].x, am->mVertices[i].y, am->mVertices[i].z);
      lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
      if (!colors) continue;
      ASSERT_TRUE(am->HasVertexColors(0)) << path;
      const aiColor4D& c = am->mColors[0][i];
      read_colors.insert({static_cast<int>(std::lround(c.r * 255)), static_cast<int>(std::lround(c.g * 255)),
                          static_cast<int>(std::lround(c.b * 255))});
    }
  }
  EXPECT_EQ(faces, mesh.num_triangles()) << path;
  const auto b = pipeline::compute_bounds(mesh);
  EXPECT_TRUE(lo.isApprox(b.min, 1e-4f) && hi.isApprox(b.max, 1e-4f)) << path;
  if (colors) {
    EXPECT_EQ(read_colors, written_colors) << path;
  }
}

TEST(MeshIo, EveryFormatReadsBackThroughAssimp) {
  const TempDir dir("mesh_test_formats");
  const auto blocks = pipeline::mesh_blocks(room_voxels()).mesh;
  for (const std::string ext : {".ply", ".obj", ".glb", ".stl"}) {
    const fs::path path = dir / ("room" + ext);
    const auto st = pipeline::write_mesh(path, blocks);
    ASSERT_TRUE(st) << st.error().message;
    expect_reads_back(path, blocks, ext != ".stl");
    if (std::system("command -v assimp > /dev/null 2>&1") == 0) {
      EXPECT_EQ(std::system(("assimp info " + path.string() + " > /dev/null 2>&1").c_str()), 0) << path;
    }
  }
  EXPECT_TRUE(fs::exists(dir / "room.mtl"));
  std::ifstream obj(dir / "room.obj");
  const std::string text((std::istreambuf_iterator<char>(obj)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("mtllib room.mtl"), std::string::npos);
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 5u);  // no temp files left behind
}

TEST(MeshIo, SmoothMeshReadsBackAsPly) {
  const TempDir dir("mesh_test_smooth");
  const auto smooth = pipeline::mesh_smooth(room_voxels()).mesh;
  ASSERT_TRUE(pipeline::write_mesh(dir / "room.ply", smooth));
  expect_reads_back(dir / "room.ply", smooth, true);
}

TEST(MeshIo, BadPathsAreErrors) {
  const auto mesh = pipeline::mesh_blocks(room_voxels()).mesh;
  const TempDir dir("mesh_test_bad");
  const auto ext = pipeline::write_mesh(dir / "room.fbx", mesh);
  ASSERT_FALSE(ext);
  EXPECT_EQ(ext.error().code, ErrorCode::kBadInput);
  EXPECT_NE(ext.error().message.find("room.fbx"), std::string::npos);
  EXPECT_FALSE(pipeline::write_mesh(dir / "missing" / "room.glb", mesh));
  EXPECT_FALSE(pipeline::write_mesh(dir / "missing" / "room.ply", mesh));
  EXPECT_TRUE(fs::is_empty(dir));
}

}  // namespace
}  // namespace texgrid
