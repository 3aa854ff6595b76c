#include "pipeline/register/cloud_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace texgrid::pipeline::detail {

NeighborGrid::NeighborGrid(const std::vector<Eigen::Vector3f>& points, double max_radius_m,
                           const std::vector<Eigen::Vector3f>& normals)
    : cell_m_(2.0 * max_radius_m) {
  const bool with_normals = normals.size() == points.size() && !points.empty();
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed;
  keyed.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    if (points[i].allFinite()) keyed.emplace_back(key_of(points[i]), static_cast<std::uint32_t>(i));
  std::sort(keyed.begin(), keyed.end());
  points_.reserve(keyed.size());
  index_.reserve(keyed.size());
  cells_.reserve(keyed.size() / 4 + 1);
  for (std::size_t k = 0; k < keyed.size(); ++k) {
    if (k == 0 || keyed[k].first != keyed[k - 1].first) cells_[keyed[k].first] = {static_cast<std::uint32_t>(k), 0};
    cells_[keyed[k].first].second = static_cast<std::uint32_t>(k + 1);
    points_.push_back(points[keyed[k].second]);
    if (with_normals) normals_.push_back(normals[keyed[k].second]);
    index_.push_back(keyed[k].second);
  }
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

template <class Visit>
void NeighborGrid::visit_near(const Eigen::Vector3f& q, Visit&& visit) const {
  // Per axis, [q - r, q + r] with r = cell / 2 lies in the query's cell and the neighbour on the
  // side of the nearer face: the lower of the two cells is floor(q / cell - 0.5).
  const auto lo = [this](float v) { return static_cast<std::int64_t>(std::floor(v / cell_m_ - 0.5)); };
  const std::int64_t cx = lo(q.x()), cy = lo(q.y()), cz = lo(q.z());
  for (std::int64_t dx = 0; dx <= 1; ++dx)
    for (std::int64_t dy = 0; dy <= 1; ++dy)
      for (std::int64_t dz = 0; dz <= 1; ++dz) {
        const auto it = cells_.find(pack(cx + dx, cy + dy, cz + dz));
        if (it == cells_.end()) continue;
        for (std::uint32_t i = it->second.first; i < it->second.second; ++i) visit(i, (points_[i] - q).squaredNorm());
      }
}

std::optional<NeighborGrid::Hit> NeighborGrid::nearest_within(const Eigen::Vector3f& q, double radius_m,
                                                              const Eigen::Vector3f* facing) const {
  if (!q.allFinite()) return std::nullopt;
  Hit best{0, std::numeric_limits<float>::max()};
  if (facing && !normals_.empty()) {
    visit_near(q, [&](std::uint32_t i, float d2) {
      if (d2 < best.squared_distance_m2 && normals_[i].dot(*facing) >= 0.0F) best = {i, d2};
    });
  } else {
    visit_near(q, [&](std::uint32_t i, float d2) {
      if (d2 < best.squared_distance_m2) best = {i, d2};
    });
  }
  if (best.squared_distance_m2 > static_cast<float>(radius_m * radius_m)) return std::nullopt;
  best.index = index_[best.index];
  return best;
}

void NeighborGrid::k_nearest_within(const Eigen::Vector3f& q, std::size_t k, double radius_m,
                                    std::vector<Hit>& out) const {
  out.clear();
  if (!q.allFinite() || k == 0) return;
  const auto r2 = static_cast<float>(radius_m * radius_m);
  visit_near(q, [&](std::uint32_t i, float d2) {
    if (d2 <= r2) out.push_back({i, d2});
  });
  const auto closer = [](const Hit& a, const Hit& b) {
    return a.squared_distance_m2 < b.squared_distance_m2 ||
           (a.squared_distance_m2 == b.squared_distance_m2 && a.index < b.index);
  };
  const std::size_t n = std::min(k, out.size());
  std::partial_sort(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(n), out.end(), closer);
  out.resize(n);
  for (auto& h : out) h.index = index_[h.index];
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
