#include "pipeline/register/cloud_metrics.hpp"

#include <cmath>
#include <limits>

namespace texgrid::pipeline::detail {

NeighborGrid::NeighborGrid(const std::vector<Eigen::Vector3f>& points, double cell_m)
    : points_(points), cell_m_(cell_m) {
  cells_.reserve(points.size() / 4 + 1);
  for (std::size_t i = 0; i < points.size(); ++i) cells_[key_of(points[i])].push_back(static_cast<std::uint32_t>(i));
}

std::uint64_t NeighborGrid::pack(std::int64_t x, std::int64_t y, std::int64_t z) {
  constexpr std::int64_t kOffset = 1 << 20;  // ±1e6 cells per axis
  const auto u = [](std::int64_t v) { return static_cast<std::uint64_t>((v + kOffset) & 0x1FFFFF); };
  return (u(x) << 42) | (u(y) << 21) | u(z);
}

std::uint64_t NeighborGrid::key_of(const Eigen::Vector3f& p) const {
  return pack(static_cast<std::int64_t>(std::floor(p.x() / cell_m_)),
              static_cast<std::int64_t>(std::floor(p.y() / cell_m_)),
              static_cast<std::int64_t>(std::floor(p.z() / cell_m_)));
}

std::optional<NeighborGrid::Hit> NeighborGrid::nearest_within(const Eigen::Vector3f& q, double radius_m) const {
  if (!q.allFinite()) return std::nullopt;
  const auto cx = static_cast<std::int64_t>(std::floor(q.x() / cell_m_));
  const auto cy = static_cast<std::int64_t>(std::floor(q.y() / cell_m_));
  const auto cz = static_cast<std::int64_t>(std::floor(q.z() / cell_m_));
  Hit best{0, std::numeric_limits<float>::max()};
  const auto r2 = static_cast<float>(radius_m * radius_m);
  for (std::int64_t dx = -1; dx <= 1; ++dx)
    for (std::int64_t dy = -1; dy <= 1; ++dy)
      for (std::int64_t dz = -1; dz <= 1; ++dz) {
        const auto it = cells_.find(pack(cx + dx, cy + dy, cz + dz));
        if (it == cells_.end()) continue;
        for (const auto i : it->second) {
          const float d2 = (points_[i] - q).squaredNorm();
          if (d2 < best.squared_distance_m2) best = {i, d2};
        }
      }
  if (best.squared_distance_m2 > r2) return std::nullopt;
  return best;
}

PairMetrics measure_pair(const NeighborGrid& target, const formats::ColorCloud& source,
                         const formats::Pose3& T_target_source, double inlier_m, double overlap_m) {
  PairMetrics m;
  if (source.empty()) return m;
  const Eigen::Isometry3f T = T_target_source.cast<float>();
  const double query_m = std::max(inlier_m, overlap_m);
  double sum_sq = 0.0;
  std::size_t near = 0;
  for (const auto& p : source.points) {
    const auto hit = target.nearest_within(T * p, query_m);
    if (!hit) continue;
    ++near;
    if (hit->squared_distance_m2 > inlier_m * inlier_m) continue;
    ++m.inliers;
    sum_sq += hit->squared_distance_m2;
    // Residual T·exp(eps)·p - q: d/d eps = R [I, -[p]x]; R drops out of J^T J.
    Eigen::Matrix<double, 3, 6> J;
    const Eigen::Vector3d pd = p.cast<double>();
    J.leftCols<3>().setIdentity();
    J.rightCols<3>() << 0.0, pd.z(), -pd.y(), -pd.z(), 0.0, pd.x(), pd.y(), -pd.x(), 0.0;
    m.information.noalias() += J.transpose() * J;
  }
  const auto n = static_cast<double>(source.size());
  m.fitness = static_cast<double>(m.inliers) / n;
  m.overlap = static_cast<double>(near) / n;
  m.rmse_m = m.inliers > 0 ? std::sqrt(sum_sq / static_cast<double>(m.inliers)) : 0.0;
  const double sigma = std::max(m.rmse_m, 0.25 * inlier_m);
  m.information /= sigma * sigma;
  return m;
}

}  // namespace texgrid::pipeline::detail
