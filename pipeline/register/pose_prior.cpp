// Prior factors of known poses on the pose graph's scale (see pose_prior.hpp).
#include "pipeline/register/pose_prior.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>

namespace texgrid::pipeline {

double metric_per_edge_unit(const std::vector<PairScale>& pairs, double min_rmse_m) {
  std::vector<double> scales;
  for (const auto& p : pairs) {
    const Eigen::Matrix3d T = p.information.topLeftCorner<3, 3>();
    const double largest = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(T, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
    const double rmse = std::max(p.rmse_m, min_rmse_m);
    if (largest > 0.0 && rmse > 0.0 && p.inliers > 0)
      scales.push_back(static_cast<double>(p.inliers) / (rmse * rmse * largest));
  }
  if (scales.empty()) return 0.0;
  std::nth_element(scales.begin(), scales.begin() + static_cast<std::ptrdiff_t>(scales.size() / 2), scales.end());
  return scales[scales.size() / 2];
}

PoseGraphEdge prior_edge(std::size_t anchor_node, std::size_t scan, const formats::Pose3& T_world_scan, double sigma_m,
                         double sigma_rad, double metric_per_unit) {
  PoseGraphEdge e;
  e.i = anchor_node;
  e.j = scan;
  e.T_i_j = T_world_scan;  // the anchor node sits at the identity: the edge says "scan at T_world_scan"
  e.information.setZero();
  e.information.diagonal().head<3>().setConstant(1.0 / (sigma_m * sigma_m * metric_per_unit));
  e.information.diagonal().tail<3>().setConstant(1.0 / (sigma_rad * sigma_rad * metric_per_unit));
  return e;
}

}  // namespace texgrid::pipeline
