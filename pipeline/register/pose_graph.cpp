// Gauss-Newton on SE(3) with numeric Jacobians: the graphs here have tens of nodes, so clarity wins.
#include "pipeline/register/pose_graph.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

namespace texgrid::pipeline {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// [translation, rotation vector] of a transform near identity.
Vector6d vec(const formats::Pose3& T) {
  Vector6d v;
  const Eigen::AngleAxisd aa(T.linear());
  v.head<3>() = T.translation();
  v.tail<3>() = aa.angle() * aa.axis();
  return v;
}

/// T · exp(delta): the right-perturbation retraction used for every node update.
formats::Pose3 perturbed(const formats::Pose3& T, const Vector6d& delta) {
  formats::Pose3 D = formats::Pose3::Identity();
  const double angle = delta.tail<3>().norm();
  if (angle > 0.0) D.linear() = Eigen::AngleAxisd(angle, delta.tail<3>() / angle).toRotationMatrix();
  D.translation() = delta.head<3>();
  return T * D;
}

Vector6d edge_error(const PoseGraphEdge& e, const formats::Pose3& Ti, const formats::Pose3& Tj) {
  return vec(e.T_i_j.inverse() * Ti.inverse() * Tj);
}

double total_cost(const std::vector<formats::Pose3>& poses, const std::vector<PoseGraphEdge>& edges) {
  double cost = 0.0;
  for (const auto& e : edges) {
    const Vector6d r = edge_error(e, poses[e.i], poses[e.j]);
    cost += r.dot(e.information * r);
  }
  return cost;
}

/// Numeric Jacobians of the edge error with respect to right perturbations of node i and j.
void edge_jacobians(const PoseGraphEdge& e, const std::vector<formats::Pose3>& poses, Matrix6d& Ji, Matrix6d& Jj) {
  constexpr double h = 1e-6;
  for (int k = 0; k < 6; ++k) {
    Vector6d d = Vector6d::Zero();
    d[k] = h;
    Ji.col(k) = (edge_error(e, perturbed(poses[e.i], d), poses[e.j]) -
                 edge_error(e, perturbed(poses[e.i], -d), poses[e.j])) / (2.0 * h);
    Jj.col(k) = (edge_error(e, poses[e.i], perturbed(poses[e.j], d)) -
                 edge_error(e, poses[e.i], perturbed(poses[e.j], -d))) / (2.0 * h);
  }
}

}  // namespace

PoseGraphResult optimize_pose_graph(std::vector<formats::Pose3> poses, const std::vector<PoseGraphEdge>& edges,
                                    std::vector<bool> fixed, int max_iterations) {
  const auto n = poses.size();
  if (fixed.size() != n) {
    fixed.assign(n, false);
    if (n > 0) fixed[0] = true;
  }
  PoseGraphResult result;
  result.initial_cost = total_cost(poses, edges);
  result.final_cost = result.initial_cost;
  for (int it = 0; it < max_iterations && n > 0; ++it) {
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(6 * n, 6 * n);
    Eigen::VectorXd b = Eigen::VectorXd::Zero(6 * n);
    for (const auto& e : edges) {
      Matrix6d Ji, Jj;
      edge_jacobians(e, poses, Ji, Jj);
      const Vector6d r = edge_error(e, poses[e.i], poses[e.j]);
      const std::size_t a = 6 * e.i, c = 6 * e.j;
      H.block<6, 6>(a, a) += Ji.transpose() * e.information * Ji;
      H.block<6, 6>(a, c) += Ji.transpose() * e.information * Jj;
      H.block<6, 6>(c, a) += Jj.transpose() * e.information * Ji;
      H.block<6, 6>(c, c) += Jj.transpose() * e.information * Jj;
      b.segment<6>(a) += Ji.transpose() * e.information * r;
      b.segment<6>(c) += Jj.transpose() * e.information * r;
    }
    // Fixed nodes: identity rows, zero step. A tiny damping keeps unconnected nodes solvable.
    const double damping = 1e-9 * std::max(1.0, H.diagonal().maxCoeff());
    for (std::size_t k = 0; k < n; ++k) {
      if (!fixed[k]) continue;
      H.middleRows(6 * k, 6).setZero();
      H.middleCols(6 * k, 6).setZero();
      H.block<6, 6>(6 * k, 6 * k).setIdentity();
      b.segment<6>(6 * k).setZero();
    }
    H.diagonal().array() += damping;
    const Eigen::VectorXd step = H.ldlt().solve(-b);
    if (!step.allFinite()) break;
    std::vector<formats::Pose3> next = poses;
    for (std::size_t k = 0; k < n; ++k) next[k] = perturbed(poses[k], step.segment<6>(6 * k));
    const double cost = total_cost(next, edges);
    result.iterations = it + 1;
    if (cost > result.final_cost) break;  // Gauss-Newton overshot: keep the better poses
    poses = std::move(next);
    result.final_cost = cost;
    if (step.norm() < 1e-10) break;
  }
  result.poses = std::move(poses);
  return result;
}

}  // namespace texgrid::pipeline
