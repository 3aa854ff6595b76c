#pragma once
// A pose graph whose edges may disagree with the rest: iteratively reweighted least squares with a
// Geman-McClure kernel on each edge's disagreement (Black and Rangarajan 1996; the closed form of
// switchable constraints with a Geman-McClure switch prior, Agarwal et al. ICRA 2013), so that one
// wrong pairwise alignment cannot drag a loop of otherwise consistent scans.
#include <vector>

#include "pipeline/register/pose_graph.hpp"

namespace texgrid::pipeline {

struct RobustGraphConfig {
  /// [m] Least kernel scale on an edge's disagreement (translation, and rotation as an arc at
  /// length_m). The scale used is the larger of this and mad_factor × the median disagreement at
  /// the given poses (KISS-ICP's adaptive threshold, Vizzo et al. 2023, in spirit): real pairs
  /// disagree by centimetres, and only the ones far beyond the rest are outliers.
  double scale_m = 0.1;
  double mad_factor = 4.45;  ///< 3 × 1.4826: three standard deviations of a Gaussian bulk
  double length_m = 2.0;    ///< [m] the lever arm a rotation disagreement is measured at
  int rounds = 5;           ///< reweighting rounds (each a full Gauss-Newton solve)
  double reported_weight = 0.5;  ///< edges whose weight ends below this are reported as down-weighted
};

struct RobustGraphResult {
  PoseGraphResult graph;
  double scale_m = 0.0;                ///< [m] the kernel scale used
  std::vector<double> weights;         ///< per edge, in (0, 1]
  std::vector<double> disagreement_m;  ///< per edge at the final poses (translation, rotation as an arc at length_m)
};

/// Edge e's disagreement with the poses: |t| and length_m·|rotation| of T_i_j^-1 · T_i^-1 · T_j, combined.
double edge_disagreement_m(const PoseGraphEdge& e, const std::vector<formats::Pose3>& poses, double length_m);

/// `priors`: edges kept at full weight and left out of the scale (a known pose's prior factor).
RobustGraphResult optimize_robust_pose_graph(const std::vector<formats::Pose3>& poses,
                                             const std::vector<PoseGraphEdge>& edges, const std::vector<bool>& fixed,
                                             int max_iterations, const RobustGraphConfig& config,
                                             const std::vector<PoseGraphEdge>& priors = {});

}  // namespace texgrid::pipeline
