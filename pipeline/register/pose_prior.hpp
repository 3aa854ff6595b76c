#pragma once
// A known pose as a weighted prior factor in the pose graph: the scan's stated pose and
// uncertainty (scans.yaml `sigma_m` / `sigma_deg`) pull it with information diag(1/sigma²), not
// only as the initial guess. The pairs' GICP Hessians are information up to one unknown scale (the
// residual noise), so the prior is put on their scale: a pair is taken to fix its best-constrained
// translation as n independent residuals of its inlier RMSE would, to rmse / sqrt(n) (the median
// over the graph's pairs of n / (rmse² · largest translation eigenvalue)). Along a direction the
// pairs hardly constrain (a corridor's axis) the prior then holds the scan; where they constrain
// it well they move it, whatever it was stated to be.
#include <Eigen/Core>
#include <vector>

#include "pipeline/register/pose_graph.hpp"

namespace texgrid::pipeline {

struct PairScale {
  Eigen::Matrix<double, 6, 6> information;  ///< the pair's edge information, [rho, phi]
  double rmse_m = 0.0;                      ///< its inlier RMSE
  std::size_t inliers = 0;                  ///< how many residuals that RMSE is of
};

/// Metric information (per m², per rad²) per unit of the edges' information: the median over
/// `pairs` of inliers / (max(rmse, min_rmse_m)² · largest eigenvalue of the translation block); 0
/// when no pair has information and inliers.
double metric_per_edge_unit(const std::vector<PairScale>& pairs, double min_rmse_m);

/// The prior edge of node `scan` at `T_world_scan` (held by the fixed node `anchor_node`, which
/// must sit at the identity): information diag(1/sigma_m², 1/sigma_rad²) in the edges' units.
PoseGraphEdge prior_edge(std::size_t anchor_node, std::size_t scan, const formats::Pose3& T_world_scan, double sigma_m,
                         double sigma_rad, double metric_per_unit);

}  // namespace texgrid::pipeline
