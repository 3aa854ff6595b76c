// Scan Context descriptors and the pair shortlist (scan_context.hpp).
#include "pipeline/register/global/scan_context.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace texgrid::pipeline::global {

ScanContext scan_context(const std::vector<Eigen::Vector3f>& points, const ScanContextConfig& config) {
  ScanContext out;
  out.bins = Eigen::MatrixXf::Zero(config.rings, config.sectors);
  float z_min = std::numeric_limits<float>::max();
  for (const auto& p : points)
    if (p.allFinite()) z_min = std::min(z_min, p.z());
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    const double range = std::hypot(p.x(), p.y());
    if (range >= config.max_range_m) continue;
    const double azimuth = std::atan2(p.y(), p.x()) + M_PI;  // [0, 2 pi]
    const int ring = std::min(config.rings - 1, static_cast<int>(range / config.max_range_m * config.rings));
    const int sector = std::min(config.sectors - 1, static_cast<int>(azimuth / (2.0 * M_PI) * config.sectors));
    // Heights start just above 0 so that a filled bin is never taken for an empty one.
    out.bins(ring, sector) = std::max(out.bins(ring, sector), p.z() - z_min + 1e-3F);
  }
  return out;
}

double scan_context_distance(const ScanContext& a, const ScanContext& b, int* best_shift) {
  const int sectors = static_cast<int>(a.bins.cols());
  double best = 1.0;
  int arg = 0;
  for (int shift = 0; shift < sectors; ++shift) {
    double sum = 0.0;
    int used = 0;
    for (int c = 0; c < sectors; ++c) {
      const auto ca = a.bins.col(c), cb = b.bins.col((c + shift) % sectors);
      const double na = ca.norm(), nb = cb.norm();
      if (na == 0.0 || nb == 0.0) continue;
      sum += 1.0 - ca.dot(cb) / (na * nb);
      ++used;
    }
    const double d = used > 0 ? sum / used : 1.0;
    if (d < best) best = d, arg = shift;
  }
  if (best_shift) *best_shift = arg;
  return best;
}

std::vector<std::pair<std::size_t, std::size_t>> shortlist_pairs(const std::vector<ScanContext>& contexts,
                                                                 std::size_t partners) {
  const std::size_t n = contexts.size();
  std::vector<std::vector<double>> d(n, std::vector<double>(n, 1.0));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) d[i][j] = d[j][i] = scan_context_distance(contexts[i], contexts[j]);
  std::set<std::pair<std::size_t, std::size_t>> chosen;
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<std::size_t> others;
    for (std::size_t j = 0; j < n; ++j)
      if (j != i) others.push_back(j);
    std::stable_sort(others.begin(), others.end(), [&](std::size_t a, std::size_t b) { return d[i][a] < d[i][b]; });
    for (std::size_t k = 0; k < std::min(partners, others.size()); ++k)
      chosen.insert({std::min(i, others[k]), std::max(i, others[k])});
  }
  return {chosen.begin(), chosen.end()};
}

}  // namespace texgrid::pipeline::global
