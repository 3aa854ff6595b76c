// Iteratively reweighted pose graph (see robust_pose_graph.hpp).
#include "pipeline/register/robust_pose_graph.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace texgrid::pipeline {

double edge_disagreement_m(const PoseGraphEdge& e, const std::vector<formats::Pose3>& poses, double length_m) {
  const formats::Pose3 r = e.T_i_j.inverse() * poses[e.i].inverse() * poses[e.j];
  const double arc = length_m * Eigen::AngleAxisd(r.linear()).angle();
  return std::hypot(r.translation().norm(), arc);
}

RobustGraphResult optimize_robust_pose_graph(const std::vector<formats::Pose3>& poses,
                                             const std::vector<PoseGraphEdge>& edges, const std::vector<bool>& fixed,
                                             int max_iterations, const RobustGraphConfig& config,
                                             const std::vector<PoseGraphEdge>& priors) {
  RobustGraphResult out;
  out.weights.assign(edges.size(), 1.0);
  std::vector<PoseGraphEdge> weighted = edges;
  weighted.insert(weighted.end(), priors.begin(), priors.end());
  std::vector<formats::Pose3> current = poses;
  for (int round = 0; round < std::max(config.rounds, 1); ++round) {
    // Weights from the disagreements at the latest poses (the given ones first), with a scale
    // from their median: as the consistent edges agree better, an outlier stands out more.
    std::vector<double> d;
    for (const auto& e : edges) d.push_back(edge_disagreement_m(e, current, config.length_m));
    std::vector<double> sorted = d;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
    out.scale_m = std::max(config.scale_m, sorted.empty() ? 0.0 : config.mad_factor * sorted[sorted.size() / 2]);
    const double k2 = out.scale_m * out.scale_m;
    bool changed = round == 0;
    for (std::size_t k = 0; k < edges.size(); ++k) {
      const double w = (k2 / (k2 + d[k] * d[k])) * (k2 / (k2 + d[k] * d[k]));  // Geman-McClure weight
      changed = changed || std::abs(w - out.weights[k]) > 0.01;
      out.weights[k] = w;
      weighted[k].information = w * edges[k].information;
    }
    if (!changed) break;
    // Every round solves from the given poses: a wrong edge's pull in an earlier round is not kept.
    out.graph = optimize_pose_graph(poses, weighted, fixed, max_iterations);
    current = out.graph.poses;
  }
  out.disagreement_m.clear();
  for (const auto& e : edges) out.disagreement_m.push_back(edge_disagreement_m(e, out.graph.poses, config.length_m));
  return out;
}

}  // namespace texgrid::pipeline
