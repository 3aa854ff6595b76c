#include "localize/core/particle_clusters.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace texgrid::localize {

namespace {

struct Bin {
  std::int64_t x, y, yaw;
};

std::uint64_t key(const Bin& b) {
  // 24 bits per axis (x, y: +-4 million bins; yaw: a few dozen).
  const auto u = [](std::int64_t v) { return std::uint64_t(v + (1 << 23)) & 0xFFFFFFu; };
  return (u(b.x) << 40) | (u(b.y) << 16) | (std::uint64_t(b.yaw) & 0xFFFFu);
}

struct Accumulator {
  double w = 0.0, x = 0.0, y = 0.0, c = 0.0, s = 0.0;
  std::size_t n = 0;
  void add(const formats::Pose2& p, double weight) {
    w += weight, x += weight * p.x, y += weight * p.y;
    c += weight * std::cos(p.yaw), s += weight * std::sin(p.yaw);
    ++n;
  }
  void add(const Accumulator& o) { w += o.w, x += o.x, y += o.y, c += o.c, s += o.s, n += o.n; }
};

}  // namespace

formats::Pose2 weighted_mean(std::span<const formats::Pose2> poses, std::span<const double> weights) {
  Accumulator a;
  for (std::size_t i = 0; i < std::min(poses.size(), weights.size()); ++i) a.add(poses[i], weights[i]);
  if (!(a.w > 0.0)) return {};
  return {a.x / a.w, a.y / a.w, std::atan2(a.s, a.c)};
}

std::vector<ParticleCluster> particle_clusters(std::span<const formats::Pose2> poses, std::span<const double> weights,
                                               const ParticleClusterConfig& config) {
  const std::int64_t yaw_bins = std::max<std::int64_t>(1, std::llround(2.0 * M_PI / config.bin_yaw));
  const double yaw_step = 2.0 * M_PI / double(yaw_bins);
  struct Cell {
    Bin bin;
    Accumulator sum;
    int component = -1;
  };
  std::unordered_map<std::uint64_t, Cell> cells;
  double total = 0.0;
  for (std::size_t i = 0; i < std::min(poses.size(), weights.size()); ++i) {
    const auto& p = poses[i];
    // Bins are 64-bit integers: a non-finite or astronomically far pose has none.
    if (!(weights[i] > 0.0) || !(std::abs(p.x) < 1e12 && std::abs(p.y) < 1e12) || !std::isfinite(p.yaw)) continue;
    const double turn = formats::wrap_angle(p.yaw) + M_PI;  // [0, 2 pi]
    const Bin b{std::int64_t(std::floor(p.x / config.bin_xy)), std::int64_t(std::floor(p.y / config.bin_xy)),
                std::min(yaw_bins - 1, std::int64_t(turn / yaw_step))};
    auto& cell = cells.try_emplace(key(b), Cell{b, {}, -1}).first->second;
    cell.sum.add(p, weights[i]);
    total += weights[i];
  }
  std::vector<Accumulator> components;
  std::vector<Cell*> stack;
  for (auto& [k, start] : cells) {
    if (start.component >= 0) continue;
    const int id = int(components.size());
    components.emplace_back();
    start.component = id;
    stack.push_back(&start);
    while (!stack.empty()) {
      Cell* cell = stack.back();
      stack.pop_back();
      components[std::size_t(id)].add(cell->sum);
      for (std::int64_t dx = -1; dx <= 1; ++dx)
        for (std::int64_t dy = -1; dy <= 1; ++dy)
          for (std::int64_t dt = -1; dt <= 1; ++dt) {
            const Bin n{cell->bin.x + dx, cell->bin.y + dy, (cell->bin.yaw + dt + yaw_bins) % yaw_bins};
            const auto it = cells.find(key(n));
            if (it == cells.end() || it->second.component >= 0) continue;
            it->second.component = id;
            stack.push_back(&it->second);
          }
    }
  }
  std::vector<ParticleCluster> out;
  if (!(total > 0.0)) return out;
  for (const auto& a : components) {
    out.push_back({{a.x / a.w, a.y / a.w, std::atan2(a.s, a.c)}, a.w / total, a.n});
  }
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.weight > b.weight; });
  return out;
}

}  // namespace texgrid::localize
