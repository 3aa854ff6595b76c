// Smooth surface around the occupied voxels with OpenVDB: voxel topology -> narrow-band signed
// distance field -> adaptive marching-cubes-like mesh (volumeToMesh), colors from nearby voxels.
// The only file of texgrid::mesh that sees OpenVDB.
#include <openvdb/openvdb.h>
#include <openvdb/tools/TopologyToLevelSet.h>
#include <openvdb/tools/VolumeToMesh.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>

#include "pipeline/mesh/voxel_index.hpp"
#include "pipeline/mesh/voxel_mesher.hpp"

namespace texgrid::pipeline {
namespace {

/// Mask grid whose active voxels are the occupied voxels; index coordinate = voxel key, so
/// that the world position of index k is the voxel centre.
openvdb::MaskGrid::Ptr make_mask(const VoxelSet& set) {
  auto mask = openvdb::MaskGrid::create(false);
  auto transform = openvdb::math::Transform::createLinearTransform(set.resolution);
  const Eigen::Vector3d first_center = set.center(formats::VoxelKey{});
  transform->postTranslate(openvdb::Vec3d(first_center.x(), first_center.y(), first_center.z()));
  mask->setTransform(transform);
  auto accessor = mask->getAccessor();
  for (const auto& v : set.voxels) accessor.setValueOn(openvdb::Coord(v.key.x, v.key.y, v.key.z));
  return mask;
}

/// Color of the nearest occupied voxel centre to `p_index` (index space), searching shells of
/// growing radius and stopping at the first shell that has one. Empty when none within `radius`.
std::optional<formats::Rgb> nearest_color(const mesh_detail::VoxelIndex& index, const Eigen::Vector3d& p_index,
                                          int radius) {
  const Eigen::Vector3i base = p_index.array().round().cast<int>();
  for (int r = 0; r <= radius; ++r) {
    double best = std::numeric_limits<double>::infinity();
    std::optional<std::size_t> best_voxel;
    for (int dz = -r; dz <= r; ++dz) {
      for (int dy = -r; dy <= r; ++dy) {
        for (int dx = -r; dx <= r; ++dx) {
          if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) != r) continue;  // shell only
          const formats::VoxelKey key{base.x() + dx, base.y() + dy, base.z() + dz};
          const auto found = index.find(key);
          if (!found) continue;
          const double d = (Eigen::Vector3d(key.x, key.y, key.z) - p_index).squaredNorm();
          if (d < best) best = d, best_voxel = found;
        }
      }
    }
    if (best_voxel) return index.set().voxels[*best_voxel].color;
  }
  return std::nullopt;
}

}  // namespace

MeshResult mesh_smooth(const VoxelSet& voxels, const SmoothMeshConfig& config) {
  if (!(voxels.resolution > 0.0)) throw std::invalid_argument("mesh_smooth: resolution must be > 0");
  MeshResult result;
  result.stats.voxels = voxels.voxels.size();
  if (voxels.voxels.empty()) return result;
  static std::once_flag vdb_initialized;
  std::call_once(vdb_initialized, [] { openvdb::initialize(); });

  const auto sdf = openvdb::tools::topologyToLevelSet(*make_mask(voxels), config.half_width, config.closing_steps,
                                                      /*dilation=*/0, config.smoothing_steps);
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(*sdf, points, triangles, quads, /*isovalue=*/0.0, config.adaptivity);

  // OpenVDB winds polygons clockwise seen from outside (Houdini's convention): reverse them.
  auto& mesh = result.mesh;
  mesh.vertices.reserve(points.size());
  for (const auto& p : points) mesh.vertices.emplace_back(p.x(), p.y(), p.z());
  mesh.triangles.reserve(triangles.size() + 2 * quads.size());
  for (const auto& t : triangles) mesh.triangles.emplace_back(t[2], t[1], t[0]);
  for (const auto& q : quads) {
    mesh.triangles.emplace_back(q[2], q[1], q[0]);
    mesh.triangles.emplace_back(q[3], q[2], q[0]);
  }

  const mesh_detail::VoxelIndex index(voxels);
  mesh.colors.assign(mesh.vertices.size(), formats::Rgb{128, 128, 128});
  std::vector<std::uint8_t> uncolored(mesh.vertices.size(), 0);
  tbb::parallel_for(std::size_t{0}, mesh.vertices.size(), [&](std::size_t i) {
    const Eigen::Vector3d p_index =
        (mesh.vertices[i].cast<double>() - voxels.origin) / voxels.resolution - Eigen::Vector3d::Constant(0.5);
    if (const auto color = nearest_color(index, p_index, config.color_search_radius)) {
      mesh.colors[i] = *color;
    } else {
      uncolored[i] = 1;
    }
  });
  for (const auto u : uncolored) result.stats.uncolored_vertices += u;
  result.stats.triangles = mesh.num_triangles();
  return result;
}

}  // namespace texgrid::pipeline
