#pragma once
// Outlier-robust rigid registration of putative correspondences (a_i in the source, b_i in the
// target; most of them wrong), in the spirit of TEASER++ (Yang, Shi, Carlone, T-RO 2020):
//   1. pairwise-invariant test: a rigid motion keeps distances, so correspondences i and j can both
//      be inliers only if | |a_i - a_j| - |b_i - b_j| | <= 2 noise_bound (Sec. IV, "TIMs"); upright,
//      also the height differences agree: | (a_i - a_j)_z - (b_i - b_j)_z | <= 2 noise_bound;
//   2. the inliers form a clique of that consistency graph: the largest one is searched, PMC's
//      heuristic (greedy growth from each vertex in k-core order, pruned by core numbers);
//   3. GNC-TLS (Yang, Antonante, Tzoumas, Carlone, RA-L 2020, Sec. V-B) over the clique: weighted
//      least squares (Horn/Umeyama; yaw-only Procrustes upright) with the truncated-least-squares
//      surrogate's weights, the surrogate's mu grown until the weights are binary.
// Eigen only; deterministic.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "formats/pose.hpp"

namespace texgrid::pipeline::global {

struct RobustConfig {
  double noise_bound_m = 0.1;  ///< [m] bound on an inlier correspondence's error (epsilon of TEASER++)
  bool upright = false;        ///< rotation about z only (levelled scanners): x, y, z, yaw
  std::size_t max_correspondences = 4000;  ///< more are thinned evenly (the graph is quadratic in them)
  int gnc_max_iterations = 100;
  double gnc_factor = 1.4;     ///< mu's growth per GNC iteration (RA-L 2020 uses 1.4)
};

struct RobustEstimate {
  formats::Pose3 T_target_source = formats::Pose3::Identity();
  std::size_t clique_size = 0;   ///< correspondences in the maximum clique found
  std::size_t inliers = 0;       ///< of those, within noise_bound of the final estimate
  bool ok = false;               ///< false: fewer than 3 consistent correspondences
  std::vector<std::size_t> inlier_indices;  ///< into the given correspondences
};

/// Largest clique (heuristic, PMC style) of the graph given by adjacency lists (sorted, no self
/// loops): vertex indices, ascending.
std::vector<std::size_t> max_clique_heuristic(const std::vector<std::vector<std::size_t>>& adjacency);

/// Weighted rigid fit b ~ R a + t (Horn / Umeyama without scale; yaw only when upright).
formats::Pose3 weighted_rigid_fit(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                                  const std::vector<double>& w, bool upright);

/// GNC-TLS over (a, b): the pose and the final weights (1 inlier, 0 outlier) in `weights`.
formats::Pose3 gnc_tls(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                       const RobustConfig& config, std::vector<double>& weights);

/// Steps 1-3 on the correspondences (source[i] <-> target[i]).
RobustEstimate robust_estimate(const std::vector<Eigen::Vector3d>& source, const std::vector<Eigen::Vector3d>& target,
                               const RobustConfig& config);

}  // namespace texgrid::pipeline::global
