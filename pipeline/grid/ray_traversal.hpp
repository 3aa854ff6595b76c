#pragma once
// Amanatides & Woo, "A Fast Voxel Traversal Algorithm for Ray Tracing" (Eurographics 1987).
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>

#include "pipeline/grid/voxel_key.hpp"

namespace texgrid::pipeline {

/// The state of one traversal: the start voxel, and per axis the step, the ray parameter of the
/// next boundary, the parameter per voxel and the voxels left to step.
struct RaySteps {
  VoxelKey start;
  int step[3] = {1, 1, 1};
  double t_max[3] = {}, t_delta[3] = {};
  std::int64_t remaining[3] = {};
  std::int64_t total = 0;  ///< voxels visited: |dx| + |dy| + |dz| (key differences)

  RaySteps(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double resolution) : start(key_of(from, resolution)) {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    const VoxelKey end = key_of(to, resolution);
    const Eigen::Vector3d d = to - from;
    for (int a = 0; a < 3; ++a) {
      remaining[a] = std::llabs(static_cast<std::int64_t>(end[a]) - start[a]);
      total += remaining[a];
      step[a] = end[a] > start[a] ? 1 : -1;
      if (remaining[a] == 0 || d[a] == 0.0) {
        t_max[a] = kInf;
        t_delta[a] = kInf;
        continue;
      }
      const double boundary = (start[a] + (step[a] > 0 ? 1 : 0)) * resolution;
      t_max[a] = (boundary - from[a]) / d[a];
      t_delta[a] = resolution / std::abs(d[a]);
    }
  }

  /// Runs the walk: visit() at each of the `total` voxels, then advance(axis) with the axis of the
  /// next step (the smallest t_max; ties: the lower axis). The state lives in scalars, not in
  /// arrays indexed by the axis, and each advance() gets a constant axis: no loads, no stores.
  template <class Visit, class Advance>
  void walk(Visit&& visit, Advance&& advance) const {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    double tx = t_max[0], ty = t_max[1], tz = t_max[2];
    std::int64_t rx = remaining[0], ry = remaining[1], rz = remaining[2];
    for (std::int64_t n = 0; n < total; ++n) {
      visit();
      if (ty < tx) {
        if (tz < ty) {
          advance(2);
          tz = --rz == 0 ? kInf : tz + t_delta[2];
        } else {
          advance(1);
          ty = --ry == 0 ? kInf : ty + t_delta[1];
        }
      } else if (tz < tx) {
        advance(2);
        tz = --rz == 0 ? kInf : tz + t_delta[2];
      } else {
        if (tx == kInf) return;  // unreachable: a key difference implies a non-zero direction
        advance(0);
        tx = --rx == 0 ? kInf : tx + t_delta[0];
      }
    }
  }
};

/// Calls visit(VoxelKey) for every voxel the segment from -> to crosses, in order: from's voxel
/// first, to's voxel excluded (as OctoMap's computeRayKeys). An axis stops stepping once it has
/// reached to's voxel, so rounding can never overshoot: exactly |dx| + |dy| + |dz| voxels are
/// visited (key differences). Ties step the lower axis first (x, then y, then z).
template <class Visit>
void traverse_ray(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double resolution, Visit&& visit) {
  const RaySteps ray(from, to, resolution);
  VoxelKey current = ray.start;
  ray.walk([&] { visit(current); }, [&](int axis) { current[axis] += ray.step[axis]; });
}

/// The same walk as traverse_ray over a dense array: visit(index) with index = start_index +
/// sum over axes of (key - start key) * stride. The caller makes sure every visited key lies in
/// its array (both ends inside a box are enough: the walk stays in their bounding box).
template <class Visit>
void traverse_ray_indexed(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double resolution,
                          const std::int64_t (&stride)[3], std::int64_t start_index, Visit&& visit) {
  const RaySteps ray(from, to, resolution);
  const std::int64_t delta[3] = {ray.step[0] * stride[0], ray.step[1] * stride[1], ray.step[2] * stride[2]};
  std::int64_t index = start_index;
  ray.walk([&] { visit(index); }, [&](int axis) { index += delta[axis]; });
}

}  // namespace texgrid::pipeline
