// Max-clique inlier selection and GNC-TLS (robust_estimate.hpp).
#include "pipeline/register/global/robust_estimate.hpp"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numeric>

namespace texgrid::pipeline::global {
namespace {

/// Core number of every vertex (Batagelj & Zaversnik 2003: vertices peeled in degree buckets).
std::vector<std::size_t> core_numbers(const std::vector<std::vector<std::size_t>>& adjacency) {
  const std::size_t n = adjacency.size();
  std::vector<std::size_t> degree(n), core(n, 0);
  std::size_t max_degree = 0;
  for (std::size_t v = 0; v < n; ++v) max_degree = std::max(max_degree, degree[v] = adjacency[v].size());
  std::vector<std::size_t> bin(max_degree + 1, 0), pos(n), vert(n);
  for (std::size_t v = 0; v < n; ++v) ++bin[degree[v]];
  for (std::size_t d = 0, start = 0; d <= max_degree; ++d) {
    const std::size_t count = bin[d];
    bin[d] = start;
    start += count;
  }
  for (std::size_t v = 0; v < n; ++v) {
    pos[v] = bin[degree[v]]++;
    vert[pos[v]] = v;
  }
  for (std::size_t d = max_degree; d > 0; --d) bin[d] = bin[d - 1];
  if (!bin.empty()) bin[0] = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t v = vert[i];
    core[v] = degree[v];
    for (const std::size_t u : adjacency[v]) {
      if (degree[u] <= degree[v]) continue;
      const std::size_t du = degree[u], pu = pos[u], pw = bin[du], w = vert[pw];
      if (u != w) {
        pos[u] = pw, vert[pu] = w;
        pos[w] = pu, vert[pw] = u;
      }
      ++bin[du];
      --degree[u];
    }
  }
  return core;
}

Eigen::Matrix3d yaw_rotation(double yaw) { return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

}  // namespace

std::vector<std::size_t> max_clique_heuristic(const std::vector<std::vector<std::size_t>>& adjacency) {
  const std::size_t n = adjacency.size();
  if (n == 0) return {};
  const auto core = core_numbers(adjacency);
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return core[a] > core[b]; });
  std::vector<std::size_t> best = {order.front()};
  std::vector<std::size_t> candidates, next;
  for (const std::size_t v : order) {
    if (core[v] + 1 <= best.size()) break;  // no clique through v can beat `best` (sorted by core)
    candidates.clear();
    for (const std::size_t u : adjacency[v])
      if (core[u] + 1 > best.size()) candidates.push_back(u);
    std::vector<std::size_t> clique = {v};
    while (!candidates.empty()) {
      if (clique.size() + candidates.size() <= best.size()) break;  // cannot win any more
      const auto pick = *std::max_element(candidates.begin(), candidates.end(), [&](std::size_t a, std::size_t b) {
        return core[a] < core[b] || (core[a] == core[b] && a > b);
      });
      clique.push_back(pick);
      next.clear();
      std::set_intersection(candidates.begin(), candidates.end(), adjacency[pick].begin(), adjacency[pick].end(),
                            std::back_inserter(next));
      candidates.swap(next);
    }
    if (clique.size() > best.size()) best = clique;
  }
  std::sort(best.begin(), best.end());
  return best;
}

formats::Pose3 weighted_rigid_fit(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                                  const std::vector<double>& w, bool upright) {
  formats::Pose3 T = formats::Pose3::Identity();
  double total = 0.0;
  Eigen::Vector3d ca = Eigen::Vector3d::Zero(), cb = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < a.size(); ++i) {
    total += w[i];
    ca += w[i] * a[i];
    cb += w[i] * b[i];
  }
  if (total <= 0.0) return T;
  ca /= total;
  cb /= total;
  if (upright) {
    double s = 0.0, c = 0.0;  // yaw maximising sum w (R p) . q over the horizontal components
    for (std::size_t i = 0; i < a.size(); ++i) {
      const Eigen::Vector3d p = a[i] - ca, q = b[i] - cb;
      s += w[i] * (p.x() * q.y() - p.y() * q.x());
      c += w[i] * (p.x() * q.x() + p.y() * q.y());
    }
    T.linear() = yaw_rotation(std::atan2(s, c));
  } else {
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < a.size(); ++i) H += w[i] * (a[i] - ca) * (b[i] - cb).transpose();
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
    D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
    T.linear() = svd.matrixV() * D * svd.matrixU().transpose();
  }
  T.translation() = cb - T.linear() * ca;
  return T;
}

formats::Pose3 gnc_tls(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                       const RobustConfig& config, std::vector<double>& weights) {
  const std::size_t n = a.size();
  weights.assign(n, 1.0);
  const double c2 = config.noise_bound_m * config.noise_bound_m;
  std::vector<double> r2(n);
  formats::Pose3 T = weighted_rigid_fit(a, b, weights, config.upright);
  double mu = 0.0;
  for (int it = 0; it < config.gnc_max_iterations; ++it) {
    double max_r2 = 0.0;
    for (std::size_t i = 0; i < n; ++i) max_r2 = std::max(max_r2, r2[i] = (b[i] - T * a[i]).squaredNorm());
    if (it == 0) {
      if (max_r2 <= c2) return T;  // every residual within the bound: the least-squares fit is the TLS one
      mu = c2 / (2.0 * max_r2 - c2);  // RA-L 2020, Remark 5: the surrogate is convex at the start
    }
    // TLS weights of the surrogate at mu (RA-L 2020, Proposition 7).
    const double upper = (mu + 1.0) / mu * c2, lower = mu / (mu + 1.0) * c2;
    double undecided = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (r2[i] >= upper) weights[i] = 0.0;
      else if (r2[i] <= lower) weights[i] = 1.0;
      else weights[i] = std::sqrt(c2 * mu * (mu + 1.0) / r2[i]) - mu;
      undecided += weights[i] * (1.0 - weights[i]);
    }
    T = weighted_rigid_fit(a, b, weights, config.upright);
    if (undecided < 1e-6) break;  // weights binary: converged
    mu *= config.gnc_factor;
  }
  for (auto& w : weights) w = w > 0.5 ? 1.0 : 0.0;
  return weighted_rigid_fit(a, b, weights, config.upright);
}

RobustEstimate robust_estimate(const std::vector<Eigen::Vector3d>& source, const std::vector<Eigen::Vector3d>& target,
                               const RobustConfig& config) {
  RobustEstimate out;
  std::vector<std::size_t> index(source.size());
  std::iota(index.begin(), index.end(), 0);
  if (config.max_correspondences > 0 && index.size() > config.max_correspondences) {
    std::vector<std::size_t> thinned;
    const double step = static_cast<double>(index.size()) / static_cast<double>(config.max_correspondences);
    for (std::size_t k = 0; k < config.max_correspondences; ++k)
      thinned.push_back(index[static_cast<std::size_t>(static_cast<double>(k) * step)]);
    index.swap(thinned);
  }
  const std::size_t n = index.size();
  const double bound = 2.0 * config.noise_bound_m;
  std::vector<std::vector<std::size_t>> adjacency(n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const Eigen::Vector3d da = source[index[i]] - source[index[j]], db = target[index[i]] - target[index[j]];
      if (std::abs(da.norm() - db.norm()) > bound) continue;
      if (config.upright && std::abs(da.z() - db.z()) > bound) continue;
      adjacency[i].push_back(j);
      adjacency[j].push_back(i);
    }
  const auto clique = max_clique_heuristic(adjacency);
  out.clique_size = clique.size();
  if (clique.size() < 3) return out;
  std::vector<Eigen::Vector3d> a, b;
  for (const auto k : clique) {
    a.push_back(source[index[k]]);
    b.push_back(target[index[k]]);
  }
  std::vector<double> weights;
  out.T_target_source = gnc_tls(a, b, config, weights);
  const double c2 = config.noise_bound_m * config.noise_bound_m;
  for (std::size_t i = 0; i < source.size(); ++i)
    if ((target[i] - out.T_target_source * source[i]).squaredNorm() <= c2) out.inlier_indices.push_back(i);
  out.inliers = out.inlier_indices.size();
  out.ok = out.inliers >= 3;
  return out;
}

}  // namespace texgrid::pipeline::global
