#pragma once
// OctoMap's own scan insertion, called the ways its API offers, for the grid benchmarks: the peer
// side of grid_insert_bench and of the whole-process comparison (grid_insert_bench_process).
#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <type_traits>
#include <vector>

#include "formats/color_cloud.hpp"
#include "formats/pose.hpp"

namespace texgrid::bench {

struct Scan {
  formats::ColorCloud cloud;  ///< sensor frame
  formats::Pose3 T_world_sensor;
};

enum class OctomapCall {
  kPlain,       ///< insertPointCloud(discretize = false, lazy = false), then one updateInnerOccupancy
  kDiscretize,  ///< insertPointCloud(discretize = true, lazy = true), one updateInnerOccupancy at the end
  kRays,        ///< insertPointCloudRays(lazy = true): one insertRay per point, one update at the end
};

/// Inserts one scan into `tree` with `call`; for a ColorOcTree also averageNodeColor per point
/// (OctoMap's colour update), for points within max_range. max_range <= 0: no limit. With a lazy
/// call the inner nodes are stale until updateInnerOccupancy.
template <class Tree>
void octomap_insert_scan(Tree& tree, const Scan& scan, double max_range, OctomapCall call) {
  const double limit = max_range > 0 ? max_range : -1.0;
  octomap::Pointcloud pc;
  pc.reserve(scan.cloud.size());
  for (const auto& p : scan.cloud.points) {
    const Eigen::Vector3d w = scan.T_world_sensor * p.cast<double>();
    pc.push_back(static_cast<float>(w.x()), static_cast<float>(w.y()), static_cast<float>(w.z()));
  }
  const Eigen::Vector3d o = scan.T_world_sensor.translation();
  const octomap::point3d origin(float(o.x()), float(o.y()), float(o.z()));
  switch (call) {
    case OctomapCall::kPlain: tree.insertPointCloud(pc, origin, limit, false, false); break;
    case OctomapCall::kDiscretize: tree.insertPointCloud(pc, origin, limit, true, true); break;
    case OctomapCall::kRays: tree.insertPointCloudRays(pc, origin, limit, true); break;
  }
  if constexpr (std::is_same_v<Tree, octomap::ColorOcTree>) {
    if (!scan.cloud.has_colors()) return;
    for (std::size_t i = 0; i < pc.size(); ++i) {
      const octomap::point3d& w = pc[i];
      if (limit > 0 && (w - origin).norm() > limit) continue;
      const auto& c = scan.cloud.colors[i];
      tree.averageNodeColor(w.x(), w.y(), w.z(), c.r, c.g, c.b);
    }
  }
}

/// Every scan, then one updateInnerOccupancy.
template <class Tree>
void octomap_insert(Tree& tree, const std::vector<Scan>& scans, double max_range, OctomapCall call) {
  for (const Scan& scan : scans) octomap_insert_scan(tree, scan, max_range, call);
  tree.updateInnerOccupancy();
}

/// Occupied voxels at the finest resolution (a pruned node counts as the voxels it stands for).
template <class Tree>
double octomap_occupied_voxels(const Tree& tree) {
  double occupied = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it)
    if (tree.isNodeOccupied(*it)) occupied += std::pow(8.0, tree.getTreeDepth() - it.getDepth());
  return occupied;
}

}  // namespace texgrid::bench
