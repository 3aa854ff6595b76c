// End to end on the simulated lab (small preset): simulate -> build -> floor -> mesh through the
// texgrid binary; the floor map is compared with the true floor plan rasterized from the world mesh
// the simulator wrote (world.glb: every surface of the world between 0.05 m and 0.5 m).
// The small preset is three sparse scans, so strict IoU is low (walls' outer faces are never seen);
// the test asserts precision with a one-cell tolerance and prints the IoUs.
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "formats/grid2d.hpp"

namespace texgrid {
namespace {
namespace fs = std::filesystem;

int texgrid(const std::string& args, const fs::path& log) {
  const std::string command = std::string(TEXGRID_BINARY) + " " + args + " >> " + log.string() + " 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Cells of `map` that a world surface crosses inside the height band (samples every 1 cm).
std::vector<std::uint8_t> true_occupied(const fs::path& world_glb, const formats::Grid2D& map, double z_lo, double z_hi) {
  std::vector<std::uint8_t> occupied(map.cells.size(), 0);
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(world_glb.string(), aiProcess_PreTransformVertices | aiProcess_Triangulate);
  EXPECT_NE(scene, nullptr) << importer.GetErrorString();
  if (!scene) return occupied;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      if (mesh->mFaces[f].mNumIndices != 3) continue;
      Eigen::Vector3d p[3];
      for (int k = 0; k < 3; ++k) {
        const aiVector3D& v = mesh->mVertices[mesh->mFaces[f].mIndices[k]];
        p[k] = Eigen::Vector3d(v.x, v.y, v.z);
      }
      const double longest = std::max({(p[1] - p[0]).norm(), (p[2] - p[1]).norm(), (p[0] - p[2]).norm()});
      const int n = std::max(1, static_cast<int>(std::ceil(longest / 0.01)));
      for (int i = 0; i <= n; ++i) {
        for (int j = 0; i + j <= n; ++j) {
          const Eigen::Vector3d q = p[0] + (p[1] - p[0]) * (double(i) / n) + (p[2] - p[0]) * (double(j) / n);
          if (q.z() < z_lo || q.z() > z_hi) continue;
          const Eigen::Vector2i c = map.world_to_cell(q.head<2>());
          if (map.in_bounds(c.x(), c.y())) occupied[static_cast<std::size_t>(c.y()) * map.width + c.x()] = 1;
        }
      }
    }
  }
  return occupied;
}

TEST(FloorMeshLab, SimulatedLabEndToEnd) {
  const fs::path dir = fs::temp_directory_path() / "texgrid_floor_lab";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path log = dir / "log.txt";
  const std::string world = std::string(TEXGRID_SAMPLE_DATA) + "/worlds/lab.yaml";
  ASSERT_EQ(texgrid("simulate " + world + " -o " + (dir / "sim").string() + " --preset small --seed 1", log), 0) << log;
  ASSERT_EQ(texgrid("build " + (dir / "sim" / "scans_groundtruth.yaml").string() + " -o " + (dir / "map").string(), log), 0) << log;
  ASSERT_EQ(texgrid("floor " + (dir / "map").string() + " --floor-z 0", log), 0) << log;
  const auto map = formats::read_map_server(dir / "map" / "floor.yaml");
  ASSERT_TRUE(map) << map.error().message;
  const auto truth = true_occupied(dir / "sim" / "world.glb", *map, 0.05, 0.5);
  // Strict IoU against every world surface in the band (outer faces of the outer walls included,
  // which no scanner inside sees), printed; asserted: what the map calls occupied lies within one
  // cell of a true surface, and what it calls free is clear of every surface.
  std::size_t occ_and = 0, occ_or = 0, free_and = 0, free_or = 0, occ = 0, occ_near = 0, fre = 0, fre_clear = 0;
  const auto near_truth = [&](int ix, int iy) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (map->in_bounds(ix + dx, iy + dy) && truth[static_cast<std::size_t>(iy + dy) * map->width + ix + dx]) return true;
      }
    }
    return false;
  };
  for (int iy = 0; iy < map->height; ++iy) {
    for (int ix = 0; ix < map->width; ++ix) {
      const std::size_t c = static_cast<std::size_t>(iy) * map->width + ix;
      const Eigen::Vector2d centre = map->cell_center(ix, iy);
      const bool inside = centre.x() > 0 && centre.x() < 12 && centre.y() > 0 && centre.y() < 15;
      const bool t_occ = truth[c] != 0, t_free = inside && !t_occ;
      const bool m_occ = map->cells[c] == formats::Cell::kOccupied, m_free = map->cells[c] == formats::Cell::kFree;
      occ_and += m_occ && t_occ, occ_or += m_occ || t_occ;
      free_and += m_free && t_free, free_or += m_free || t_free;
      occ += m_occ, occ_near += m_occ && near_truth(ix, iy);
      fre += m_free, fre_clear += m_free && !t_occ;
    }
  }
  std::cout << "lab floor IoU (strict): occupied " << double(occ_and) / occ_or << ", free " << double(free_and) / free_or
            << "; occupied within 1 cell of a surface " << double(occ_near) / occ << ", free clear "
            << double(fre_clear) / fre << "\n";
  ASSERT_GT(occ, 500u);
  ASSERT_GT(fre, 20000u);
  EXPECT_GE(double(occ_near) / occ, 0.9);
  EXPECT_GE(double(fre_clear) / fre, 0.97);
  ASSERT_EQ(texgrid("mesh " + (dir / "map").string() + " -o " + (dir / "lab.glb").string(), log), 0) << log;
  ASSERT_EQ(texgrid("mesh " + (dir / "map").string() + " -o " + (dir / "lab.ply").string() + " --style smooth", log), 0) << log;
}

}  // namespace
}  // namespace texgrid
