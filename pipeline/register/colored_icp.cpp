// Colored ICP (colored_icp.hpp): Park, Zhou, Koltun, ICCV 2017.
#include "pipeline/register/colored_icp.hpp"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <memory>

#include "formats/cloud_ops.hpp"
#include "pipeline/register/cloud_metrics.hpp"

namespace texgrid::pipeline {
namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

double intensity(const formats::Rgb& c) { return (0.299 * c.r + 0.587 * c.g + 0.114 * c.b) / 255.0; }

/// One level of the target: points, unit normals, intensities and their tangent-plane gradients.
struct ColoredTarget {
  std::vector<Eigen::Vector3f> points;
  std::vector<Eigen::Vector3d> normals, gradients;  ///< normal zero: too few neighbours (unused)
  std::vector<double> intensity;
  std::unique_ptr<detail::NeighborGrid> grid;
};

ColoredTarget colored_target(const formats::ColorCloud& cloud, double radius_m, int max_neighbors, double search_m) {
  ColoredTarget t;
  t.points = cloud.points;
  t.intensity.resize(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) t.intensity[i] = intensity(cloud.colors[i]);
  t.normals.assign(cloud.size(), Eigen::Vector3d::Zero());
  t.gradients.assign(cloud.size(), Eigen::Vector3d::Zero());
  const detail::NeighborGrid neighbours(t.points, radius_m);
  std::vector<detail::NeighborGrid::Hit> hits;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    neighbours.k_nearest_within(t.points[i], static_cast<std::size_t>(max_neighbors), radius_m, hits);
    if (hits.size() < 4) continue;
    const Eigen::Vector3d p = t.points[i].cast<double>();
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& h : hits) mean += t.points[h.index].cast<double>();
    mean /= static_cast<double>(hits.size());
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    for (const auto& h : hits) {
      const Eigen::Vector3d d = t.points[h.index].cast<double>() - mean;
      C += d * d.transpose();
    }
    const Eigen::Vector3d n = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(C).eigenvectors().col(0);
    // Eq. 10: d_p from the neighbours' intensities at their projections on the tangent plane,
    // with d_p . n = 0 as one more (equally weighted) equation.
    Eigen::Matrix3d A = static_cast<double>(hits.size()) * n * n.transpose();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (const auto& h : hits) {
      const Eigen::Vector3d q = t.points[h.index].cast<double>();
      const Eigen::Vector3d u = q - n * n.dot(q - p) - p;
      A += u * u.transpose();
      b += (t.intensity[h.index] - t.intensity[i]) * u;
    }
    const auto ldlt = A.ldlt();
    if (ldlt.info() != Eigen::Success) continue;
    t.normals[i] = n;
    t.gradients[i] = ldlt.solve(b);
    if (!t.gradients[i].allFinite()) t.normals[i].setZero(), t.gradients[i].setZero();
  }
  t.grid = std::make_unique<detail::NeighborGrid>(t.points, search_m);
  return t;
}

/// exp of [omega, t] as a pose: rotation by |omega| about omega, then t (left perturbation).
formats::Pose3 exp_left(const Vec6& xi) {
  formats::Pose3 T = formats::Pose3::Identity();
  const Eigen::Vector3d w = xi.head<3>();
  if (w.norm() > 1e-12) T.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  T.translation() = xi.tail<3>();
  return T;
}

}  // namespace

ColoredIcpResult colored_icp(const formats::ColorCloud& target, const formats::ColorCloud& source,
                             const formats::Pose3& guess, const ColoredIcpConfig& config) {
  ColoredIcpResult out;
  out.T_target_source = guess;
  if (!target.has_colors() || !source.has_colors()) {
    out.failure = "colored ICP needs colored clouds";
    return out;
  }
  const double lg = std::sqrt(config.lambda_geometric), lc = std::sqrt(1.0 - config.lambda_geometric);
  formats::Pose3 T = guess;
  for (const double voxel : config.levels_m) {
    const auto t_cloud = formats::voxel_downsample(target, voxel);
    const auto s_cloud = formats::voxel_downsample(source, voxel);
    const double max_d = config.correspondence_factor * voxel;
    const ColoredTarget t = colored_target(t_cloud, config.neighbor_factor * voxel, config.max_neighbors, max_d);
    std::vector<double> s_intensity(s_cloud.size());
    for (std::size_t i = 0; i < s_cloud.size(); ++i) s_intensity[i] = intensity(s_cloud.colors[i]);
    std::size_t matched = 0;
    double sq = 0.0;
    for (int it = 0; it < config.max_iterations; ++it) {
      Mat6 H = Mat6::Zero();
      Vec6 g = Vec6::Zero();
      matched = 0;
      sq = 0.0;
      for (std::size_t i = 0; i < s_cloud.size(); ++i) {
        const Eigen::Vector3d x = T * s_cloud.points[i].cast<double>();
        const auto hit = t.grid->nearest_within(x.cast<float>(), max_d);
        if (!hit || t.normals[hit->index].isZero()) continue;
        const Eigen::Vector3d p = t.points[hit->index].cast<double>();
        const Eigen::Vector3d& n = t.normals[hit->index];
        const Eigen::Vector3d& d = t.gradients[hit->index];
        // d x / d [omega, t] = [-[x]_x, I]
        Eigen::Matrix<double, 3, 6> J;
        J.leftCols<3>() << 0.0, x.z(), -x.y(), -x.z(), 0.0, x.x(), x.y(), -x.x(), 0.0;
        J.rightCols<3>().setIdentity();
        const double rg = n.dot(x - p);
        const double rc = t.intensity[hit->index] + d.dot(x - p) - s_intensity[i];  // Eq. 9 (d . n = 0)
        const Vec6 jg = lg * (n.transpose() * J).transpose(), jc = lc * (d.transpose() * J).transpose();
        H += jg * jg.transpose() + jc * jc.transpose();
        g += jg * (lg * rg) + jc * (lc * rc);
        ++matched;
        sq += rg * rg;
      }
      ++out.iterations;
      if (matched < 6) break;
      const Vec6 xi = -H.ldlt().solve(g);
      if (!xi.allFinite()) break;
      T = exp_left(xi) * T;
      if (xi.tail<3>().norm() < config.translation_eps_m && xi.head<3>().norm() < config.rotation_eps_rad) break;
    }
    out.fitness = s_cloud.empty() ? 0.0 : static_cast<double>(matched) / static_cast<double>(s_cloud.size());
    out.rmse_m = matched > 0 ? std::sqrt(sq / static_cast<double>(matched)) : 0.0;
  }
  out.T_target_source = T;
  if (out.fitness < config.min_fitness)
    out.failure = fmt::format("colored ICP: fitness {:.3f} < {:.3f}", out.fitness, config.min_fitness);
  return out;
}

}  // namespace texgrid::pipeline
