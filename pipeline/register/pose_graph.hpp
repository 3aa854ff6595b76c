#pragma once
// A small SE(3) pose graph solved with Gauss-Newton (Eigen, dense): nodes are T_world_scan,
// edges are measured relative poses T_i_j = T_world_i^-1 · T_world_j with a 6x6 information.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "formats/pose.hpp"

namespace texgrid::pipeline {

struct PoseGraphEdge {
  std::size_t i = 0, j = 0;                       ///< node indices (target i, source j)
  formats::Pose3 T_i_j = formats::Pose3::Identity();
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Identity();  ///< [rho, phi] of T_i_j
};

struct PoseGraphResult {
  std::vector<formats::Pose3> poses;
  int iterations = 0;
  double initial_cost = 0.0;  ///< sum of e^T Ω e
  double final_cost = 0.0;
};

/// Minimises sum over edges of e^T Ω e with e = vec(T_i_j^-1 · T_i^-1 · T_j), vec = [t, rotation vector].
/// Nodes with fixed[k] keep their pose (fixed may be empty: node 0 is fixed).
PoseGraphResult optimize_pose_graph(std::vector<formats::Pose3> poses, const std::vector<PoseGraphEdge>& edges,
                                    std::vector<bool> fixed, int max_iterations = 20);

}  // namespace texgrid::pipeline
