#pragma once
// Amanatides & Woo, "A Fast Voxel Traversal Algorithm for Ray Tracing" (Eurographics 1987).
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>

#include "pipeline/grid/voxel_key.hpp"

namespace texgrid::pipeline {

/// Calls visit(VoxelKey) for every voxel the segment from -> to crosses, in order: from's voxel
/// first, to's voxel excluded (as OctoMap's computeRayKeys). An axis stops stepping once it has
/// reached to's voxel, so rounding can never overshoot: exactly |dx| + |dy| + |dz| voxels are
/// visited (key differences). Ties step the lower axis first (x, then y, then z).
template <class Visit>
void traverse_ray(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double resolution, Visit&& visit) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  VoxelKey current = key_of(from, resolution);
  const VoxelKey end = key_of(to, resolution);
  const Eigen::Vector3d d = to - from;
  int step[3];
  double t_max[3], t_delta[3];
  std::int64_t remaining[3];
  std::int64_t total = 0;
  for (int a = 0; a < 3; ++a) {
    remaining[a] = std::llabs(static_cast<std::int64_t>(end[a]) - current[a]);
    total += remaining[a];
    step[a] = end[a] > current[a] ? 1 : -1;
    if (remaining[a] == 0 || d[a] == 0.0) {
      t_max[a] = kInf;
      t_delta[a] = kInf;
      continue;
    }
    const double boundary = (current[a] + (step[a] > 0 ? 1 : 0)) * resolution;
    t_max[a] = (boundary - from[a]) / d[a];
    t_delta[a] = resolution / std::abs(d[a]);
  }
  for (std::int64_t n = 0; n < total; ++n) {
    visit(current);
    int a = 0;
    if (t_max[1] < t_max[a]) a = 1;
    if (t_max[2] < t_max[a]) a = 2;
    if (t_max[a] == kInf) return;  // unreachable: a key difference implies a non-zero direction
    current[a] += step[a];
    t_max[a] = --remaining[a] == 0 ? kInf : t_max[a] + t_delta[a];
  }
}

}  // namespace texgrid::pipeline
