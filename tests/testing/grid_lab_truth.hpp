#pragma once
// The simulated world's true surfaces at a 3D grid's voxels: the reference the lab's textured grid
// is scored against (grid_lab_test.cpp).
//   precision side: SurfaceIndex answers whether a box (a voxel grown by a tolerance) touches a
//                   world triangle that returns laser light (exact triangle-box overlap);
//   recall side:    true_hit_voxels lists the voxels holding the noise-free returns of the scanner's
//                   own beam pattern (sim::simulate_scan with zero range noise), as the 2D floor
//                   truth does (floor_mesh_lab_truth.hpp): a voxel no beam reaches holds nothing a
//                   map could have.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

#include "formats/pose.hpp"
#include "pipeline/grid/voxel_key.hpp"
#include "render/shading.hpp"
#include "render/triangle_scene.hpp"
#include "sim/scanner_sim.hpp"

namespace texgrid::test {

/// Whether the triangle (a, b, c) meets the axis-aligned box `center` +- `half`: the separating axis
/// test of Akenine-Moeller (box normals, triangle normal, the nine edge x axis products).
inline bool triangle_meets_box(const Eigen::Vector3d& center, const Eigen::Vector3d& half, const Eigen::Vector3d& a,
                               const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d v[3] = {a - center, b - center, c - center};
  const Eigen::Vector3d e[3] = {v[1] - v[0], v[2] - v[1], v[0] - v[2]};
  const auto separates = [&](const Eigen::Vector3d& axis) {
    const double d0 = axis.dot(v[0]), d1 = axis.dot(v[1]), d2 = axis.dot(v[2]);
    const double r = half.dot(axis.cwiseAbs());  // a zero axis (parallel edges) never separates
    return std::min({d0, d1, d2}) > r || std::max({d0, d1, d2}) < -r;
  };
  for (int i = 0; i < 3; ++i) {
    if (separates(Eigen::Vector3d::Unit(i))) return false;
  }
  if (separates(e[0].cross(e[1]))) return false;
  for (int i = 0; i < 3; ++i) {
    for (const Eigen::Vector3d& edge : e) {
      if (separates(Eigen::Vector3d::Unit(i).cross(edge))) return false;
    }
  }
  return true;
}

/// The world's triangles binned into cubes of `bin_m`, for box queries. Triangles of materials
/// without a laser return (glass, absorbent) are left out: no point can lie on them, so a voxel
/// touching only them is a false one.
class SurfaceIndex {
 public:
  SurfaceIndex(const render::TriangleMesh& mesh, const std::vector<render::Material>& materials, double bin_m)
      : mesh_(mesh), bin_(bin_m) {
    for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
      if (materials[mesh.material_ids[t]].no_return) continue;
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
      for (int j = 0; j < 3; ++j) {
        lo = lo.cwiseMin(vertex(t, j));
        hi = hi.cwiseMax(vertex(t, j));
      }
      for_bins(lo, hi, [&](const pipeline::VoxelKey& k) { bins_[k].push_back(t); });
    }
  }

  /// Whether some returning world triangle meets the box [lo, hi].
  bool touches(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) const {
    const Eigen::Vector3d center = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
    bool hit = false;
    for_bins(lo, hi, [&](const pipeline::VoxelKey& k) {
      const auto it = bins_.find(k);
      if (hit || it == bins_.end()) return;
      for (const std::uint32_t t : it->second) {
        if (triangle_meets_box(center, half, vertex(t, 0), vertex(t, 1), vertex(t, 2))) {
          hit = true;
          return;
        }
      }
    });
    return hit;
  }

 private:
  Eigen::Vector3d vertex(std::uint32_t t, int j) const { return mesh_.vertices[mesh_.triangles[t][j]].cast<double>(); }
  template <typename Fn>
  void for_bins(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, Fn&& fn) const {
    const pipeline::VoxelKey a = pipeline::key_of(lo, bin_), b = pipeline::key_of(hi, bin_);
    for (std::int32_t x = a.x; x <= b.x; ++x) {
      for (std::int32_t y = a.y; y <= b.y; ++y) {
        for (std::int32_t z = a.z; z <= b.z; ++z) fn(pipeline::VoxelKey{x, y, z});
      }
    }
  }
  const render::TriangleMesh& mesh_;
  double bin_;
  std::unordered_map<pipeline::VoxelKey, std::vector<std::uint32_t>, pipeline::VoxelKeyHash> bins_;
};

/// The true surface voxels: every voxel (edge `resolution`) holding a noise-free return of the
/// scanner's beam pattern from some station, with the voxels that share the return's face when it
/// lies on one (within `on_face_m`; the lab's floor, ceiling, table tops and box faces lie on the
/// 5 cm lattice). Such a return is in both closed cubes, and the range noise decides which of the
/// two collects the points, so either one occupied finds the surface. The key is the voxel behind
/// the return (1 mm on along its beam, inside the surface), as the 2D floor truth does.
using SurfaceVoxels = std::unordered_map<pipeline::VoxelKey, std::vector<pipeline::VoxelKey>, pipeline::VoxelKeyHash>;

inline SurfaceVoxels true_surface_voxels(const render::TriangleScene& scene, const std::vector<formats::Pose3>& stations,
                                         const sim::ScannerConfig& scanner, double resolution, double on_face_m = 1e-4) {
  sim::ScannerConfig exact = scanner;
  exact.range_sigma_m = 0.0;
  SurfaceVoxels truth;
  for (const formats::Pose3& T : stations) {
    const formats::ColorCloud hits = sim::simulate_scan(scene, render::Lighting{}, T, exact, 0, 0);
    for (const Eigen::Vector3f& local : hits.points) {
      const Eigen::Vector3d p = T * local.cast<double>();
      const pipeline::VoxelKey key = pipeline::key_of(p + 1e-3 * (p - T.translation()).normalized(), resolution);
      std::vector<pipeline::VoxelKey>& twins = truth[key];
      for (int a = 0; a < 3; ++a) {
        const double face = std::round(p[a] / resolution);
        if (std::abs(p[a] - face * resolution) > on_face_m) continue;
        pipeline::VoxelKey twin = key;
        twin[a] += static_cast<std::int32_t>(face) == key[a] ? -1 : 1;  // across the face at the key's low or high side
        if (std::find(twins.begin(), twins.end(), twin) == twins.end()) twins.push_back(twin);
      }
    }
  }
  return truth;
}

}  // namespace texgrid::test
