#include "pipeline/register/cloud_metrics.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "formats/voxel_key.hpp"

namespace texgrid::pipeline::detail {

inline std::uint64_t NeighborGrid::pack(std::int64_t x, std::int64_t y, std::int64_t z) {
  return formats::pack_voxel_key(x, y, z);  // ±1e6 cells per axis
}

// inline: called per visited cell of every query; an exported function in a shared library would
// be called through the PLT and not inlined.
inline std::pair<std::uint32_t, std::uint32_t> NeighborGrid::cell(std::int64_t x, std::int64_t y, std::int64_t z) const {
  if (starts_.empty()) {
    const auto it = cells_.find(pack(x, y, z));
    return it == cells_.end() ? std::pair<std::uint32_t, std::uint32_t>{0, 0} : it->second;
  }
  x -= lo_[0], y -= lo_[1], z -= lo_[2];
  if (x < 0 || y < 0 || z < 0 || x >= size_[0] || y >= size_[1] || z >= size_[2]) return {0, 0};
  const auto c = static_cast<std::size_t>((x * size_[1] + y) * size_[2] + z);
  return {starts_[c], starts_[c + 1]};
}

NeighborGrid::NeighborGrid(const std::vector<Eigen::Vector3f>& points, double max_radius_m,
                           const std::vector<Eigen::Vector3f>& normals)
    : cell_m_(max_radius_m) {
  std::vector<std::array<std::int64_t, 3>> cells;
  std::vector<std::uint32_t> finite;
  cells.reserve(points.size());
  std::int64_t hi[3] = {0, 0, 0};
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) continue;
    std::array<std::int64_t, 3> c;
    for (int a = 0; a < 3; ++a) {
      c[static_cast<std::size_t>(a)] = static_cast<std::int64_t>(std::floor(points[i][a] / cell_m_));
      lo_[a] = cells.empty() ? c[static_cast<std::size_t>(a)] : std::min(lo_[a], c[static_cast<std::size_t>(a)]);
      hi[a] = cells.empty() ? c[static_cast<std::size_t>(a)] : std::max(hi[a], c[static_cast<std::size_t>(a)]);
    }
    cells.push_back(c);
    finite.push_back(static_cast<std::uint32_t>(i));
  }
  std::int64_t dense_cells = cells.empty() ? 0 : 1;
  for (int a = 0; a < 3 && dense_cells > 0; ++a) {
    size_[a] = hi[a] - lo_[a] + 1;
    dense_cells = size_[a] > kMaxDenseCells / dense_cells ? 0 : dense_cells * size_[a];
  }
  // Dense while the cell starts cost at most 32 bytes per point (else a sparse cloud over a large
  // box, e.g. outdoors, would hold mostly empty cells).
  const bool dense = dense_cells > 0 && dense_cells <= 8 * static_cast<std::int64_t>(cells.size());
  if (dense) fill_dense(points, normals, cells, finite, static_cast<std::size_t>(dense_cells));
  else fill_hashed(points, normals, cells, finite);
}

void NeighborGrid::take(const std::vector<Eigen::Vector3f>& points, const std::vector<Eigen::Vector3f>& normals,
                        std::uint32_t i, std::size_t at) {
  points_[at] = points[i];
  if (!normals_.empty()) normals_[at] = normals[i];
  index_[at] = i;
}

void NeighborGrid::fill_dense(const std::vector<Eigen::Vector3f>& points, const std::vector<Eigen::Vector3f>& normals,
                              const std::vector<std::array<std::int64_t, 3>>& cells,
                              const std::vector<std::uint32_t>& finite, std::size_t dense_cells) {
  // A counting sort: the cells are at most 8 per point, and each cell keeps its points in input order.
  std::vector<std::uint32_t> key(cells.size());
  starts_.assign(dense_cells + 1, 0);
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const auto& c = cells[k];
    key[k] = static_cast<std::uint32_t>(((c[0] - lo_[0]) * size_[1] + (c[1] - lo_[1])) * size_[2] + (c[2] - lo_[2]));
    ++starts_[key[k] + 1];
  }
  for (std::size_t c = 1; c < starts_.size(); ++c) starts_[c] += starts_[c - 1];
  resize(cells.size(), normals.size() == points.size());
  std::vector<std::uint32_t> next(starts_.begin(), starts_.end() - 1);
  for (std::size_t k = 0; k < cells.size(); ++k) take(points, normals, finite[k], next[key[k]]++);
}

void NeighborGrid::fill_hashed(const std::vector<Eigen::Vector3f>& points, const std::vector<Eigen::Vector3f>& normals,
                               const std::vector<std::array<std::int64_t, 3>>& cells,
                               const std::vector<std::uint32_t>& finite) {
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed;
  keyed.reserve(cells.size());
  for (std::size_t k = 0; k < cells.size(); ++k) keyed.emplace_back(pack(cells[k][0], cells[k][1], cells[k][2]), finite[k]);
  std::sort(keyed.begin(), keyed.end());  // by cell, then input order
  resize(keyed.size(), normals.size() == points.size());
  cells_.reserve(keyed.size() / 4 + 1);
  for (std::size_t k = 0; k < keyed.size(); ++k) {
    if (k == 0 || keyed[k].first != keyed[k - 1].first) cells_[keyed[k].first] = {static_cast<std::uint32_t>(k), 0};
    cells_[keyed[k].first].second = static_cast<std::uint32_t>(k + 1);
    take(points, normals, keyed[k].second, k);
  }
}

void NeighborGrid::resize(std::size_t n, bool with_normals) {
  points_.resize(n);
  normals_.resize(with_normals && n > 0 ? n : 0);
  index_.resize(n);
}

namespace {
/// The query's cell and the squared distances to its lower and upper face along each axis.
struct QueryCell {
  std::int64_t c[3];
  float below[3], above[3];
  QueryCell(const Eigen::Vector3f& q, double cell_m) {
    for (int a = 0; a < 3; ++a) {
      const double s = q[a] / cell_m;  // as the NeighborGrid constructor computes it
      c[a] = static_cast<std::int64_t>(std::floor(s));
      const double f = (s - static_cast<double>(c[a])) * cell_m;
      below[a] = static_cast<float>(f * f);
      above[a] = static_cast<float>((cell_m - f) * (cell_m - f));
    }
  }
  /// Squared distance from the query to the neighbouring cell d (-1, 0, 1) along axis a.
  float gap(int a, int d) const { return d < 0 ? below[a] : d > 0 ? above[a] : 0.0F; }
};
}  // namespace

template <class Visit>
void NeighborGrid::visit_near(const Eigen::Vector3f& q, const float& bound2, Visit&& visit) const {
  const auto visit_cell = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    const auto [begin, end] = cell(x, y, z);
    for (std::uint32_t i = begin; i < end; ++i) visit(i, (points_[i] - q).squaredNorm());
  };
  const QueryCell qc(q, cell_m_);
  const auto& c = qc.c;
  visit_cell(c[0], c[1], c[2]);
  const auto gap = [&](int a, int d) { return qc.gap(a, d); };
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        if (gap(0, dx) + gap(1, dy) + gap(2, dz) > bound2) continue;  // the whole cell is farther
        visit_cell(c[0] + dx, c[1] + dy, c[2] + dz);
      }
}

template <class Visit>
void NeighborGrid::visit_near_ordered(const Eigen::Vector3f& q, const float& bound2, Visit&& visit) const {
  const QueryCell qc(q, cell_m_);
  const auto& c = qc.c;
  const auto visit_cell = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    const auto [begin, end] = cell(x, y, z);
    for (std::uint32_t i = begin; i < end; ++i) visit(i, (points_[i] - q).squaredNorm());
  };
  visit_cell(c[0], c[1], c[2]);
  const auto gap = [&](int a, int d) { return qc.gap(a, d); };
  std::array<std::pair<float, int>, 26> order;  // (gap, neighbour code (dx + 1) * 9 + (dy + 1) * 3 + dz + 1)
  std::size_t n = 0;
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        const float g = gap(0, dx) + gap(1, dy) + gap(2, dz);
        if (g <= bound2) order[n++] = {g, (dx + 1) * 9 + (dy + 1) * 3 + dz + 1};
      }
  std::sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(n));
  for (std::size_t k = 0; k < n && order[k].first <= bound2; ++k) {
    const int code = order[k].second;
    visit_cell(c[0] + code / 9 - 1, c[1] + code / 3 % 3 - 1, c[2] + code % 3 - 1);
  }
}

std::optional<NeighborGrid::Hit> NeighborGrid::nearest_within(const Eigen::Vector3f& q, double radius_m,
                                                              const Eigen::Vector3f* facing, IndexRange excluded) const {
  if (!q.allFinite()) return std::nullopt;
  float bound2 = static_cast<float>(radius_m * radius_m);
  std::optional<Hit> best;
  const auto take = [&](std::uint32_t i, float d2) {
    if (d2 > bound2 || (best && d2 >= best->squared_distance_m2)) return;
    best = Hit{i, d2};
    bound2 = d2;
  };
  if (facing && !normals_.empty()) {
    visit_near(q, bound2, [&](std::uint32_t i, float d2) {
      if (d2 <= bound2 && normals_[i].dot(*facing) >= 0.0F && !excluded.holds(index_[i])) take(i, d2);
    });
  } else if (excluded.begin != excluded.end) {
    visit_near(q, bound2, [&](std::uint32_t i, float d2) {
      if (d2 <= bound2 && !excluded.holds(index_[i])) take(i, d2);
    });
  } else {
    visit_near(q, bound2, take);
  }
  if (best) best->index = index_[best->index];
  return best;
}

void NeighborGrid::k_nearest_within(const Eigen::Vector3f& q, std::size_t k, double radius_m,
                                    std::vector<Hit>& out) const {
  out.clear();
  if (!q.allFinite() || k == 0) return;
  // The k best so far, nearest first (ties: the earlier point); once there are k, the k-th's
  // distance bounds the search and prunes the cells beyond it.
  const auto before = [](const Hit& a, const Hit& b) {
    return a.squared_distance_m2 < b.squared_distance_m2 ||
           (a.squared_distance_m2 == b.squared_distance_m2 && a.index < b.index);
  };
  float bound2 = static_cast<float>(radius_m * radius_m);
  visit_near_ordered(q, bound2, [&](std::uint32_t i, float d2) {
    if (d2 > bound2) return;
    const Hit hit{i, d2};
    if (out.size() == k) {
      if (!before(hit, out.back())) return;
      out.pop_back();
    }
    out.insert(std::upper_bound(out.begin(), out.end(), hit, before), hit);
    if (out.size() == k) bound2 = out.back().squared_distance_m2;
  });
  for (auto& h : out) h.index = index_[h.index];
}

namespace {

/// The sums measure_pair needs, over one block of source points.
struct PairSums {
  std::size_t near = 0, inliers = 0;
  double sum_sq = 0.0;
  Matrix6d information = Matrix6d::Zero();
  void add(const PairSums& o) {
    near += o.near;
    inliers += o.inliers;
    sum_sq += o.sum_sq;
    information += o.information;
  }
};

/// Blocks of this many source points are summed on their own and then in order: the same figures
/// whatever the thread count or schedule.
constexpr std::size_t kBlock = 4096;

PairSums block_sums(const NeighborGrid& target, const formats::ColorCloud& source, const Eigen::Isometry3f& T,
                    double inlier_m, double query_m, std::size_t begin, std::size_t end, std::size_t stride,
                    IndexRange excluded) {
  PairSums s;
  for (std::size_t i = begin; i < end; i += stride) {
    const auto& p = source.points[i];
    const auto hit = target.nearest_within(T * p, query_m, nullptr, excluded);
    if (!hit) continue;
    ++s.near;
    if (hit->squared_distance_m2 > inlier_m * inlier_m) continue;
    ++s.inliers;
    s.sum_sq += hit->squared_distance_m2;
    // Residual T·exp(eps)·p - q: d/d eps = R [I, -[p]x]; R drops out of J^T J.
    Eigen::Matrix<double, 3, 6> J;
    const Eigen::Vector3d pd = p.cast<double>();
    J.leftCols<3>().setIdentity();
    J.rightCols<3>() << 0.0, pd.z(), -pd.y(), -pd.z(), 0.0, pd.x(), pd.y(), -pd.x(), 0.0;
    s.information.noalias() += J.transpose() * J;
  }
  return s;
}

}  // namespace

PairMetrics measure_pair(const NeighborGrid& target, const formats::ColorCloud& source,
                         const formats::Pose3& T_target_source, double inlier_m, double overlap_m, std::size_t stride,
                         IndexRange excluded) {
  PairMetrics m;
  if (source.empty()) return m;
  stride = std::max<std::size_t>(stride, 1);
  const Eigen::Isometry3f T = T_target_source.cast<float>();
  const double query_m = std::max(inlier_m, overlap_m);
  const std::size_t span = kBlock * stride;  // source indices per block
  std::vector<PairSums> parts((source.size() + span - 1) / span);
  tbb::parallel_for(std::size_t{0}, parts.size(), [&](std::size_t b) {
    parts[b] = block_sums(target, source, T, inlier_m, query_m, b * span, std::min(source.size(), (b + 1) * span),
                          stride, excluded);
  });
  PairSums sums;
  for (const auto& part : parts) sums.add(part);  // in block order: deterministic
  m.inliers = sums.inliers;
  m.information = sums.information;
  const auto n = static_cast<double>((source.size() + stride - 1) / stride);  // points measured
  m.fitness = static_cast<double>(m.inliers) / n;
  m.overlap = static_cast<double>(sums.near) / n;
  m.rmse_m = m.inliers > 0 ? std::sqrt(sums.sum_sq / static_cast<double>(m.inliers)) : 0.0;
  const double sigma = std::max(m.rmse_m, 0.25 * inlier_m);
  m.information /= sigma * sigma;
  return m;
}

}  // namespace texgrid::pipeline::detail
