#include "localize/core/path_smoother.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace texgrid::localize {
namespace {

/// An index drawn with probability proportional to exp(log_w[i]).
std::size_t draw_index(const std::vector<double>& log_w, std::mt19937_64& rng) {
  const double m = *std::max_element(log_w.begin(), log_w.end());
  if (!std::isfinite(m)) return std::uniform_int_distribution<std::size_t>(0, log_w.size() - 1)(rng);
  double total = 0.0;
  for (double w : log_w) total += std::exp(w - m);
  double u = std::uniform_real_distribution<double>(0.0, total)(rng);
  for (std::size_t i = 0; i < log_w.size(); ++i) {
    u -= std::exp(log_w[i] - m);
    if (u <= 0.0) return i;
  }
  return log_w.size() - 1;
}

}  // namespace

std::vector<std::vector<formats::Pose2>> sample_smoothed_paths(std::span<const ParticleFilter::Step> steps,
                                                               std::span<const formats::Pose2> deltas,
                                                               const MotionModel& motion, std::size_t count,
                                                               std::uint64_t seed) {
  std::vector<std::vector<formats::Pose2>> paths(count);
  if (steps.empty() || deltas.size() != steps.size()) return {};
  for (const auto& s : steps)
    if (s.poses.empty() || s.log_w.size() != s.poses.size()) return {};
  // One stream per path, so the paths do not depend on how the work is split.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count), [&](const auto& r) {
    std::vector<double> log_w;
    for (std::size_t p = r.begin(); p != r.end(); ++p) {
      std::mt19937_64 rng(seed + 0x9E3779B97F4A7C15ull * (p + 1));
      auto& path = paths[p];
      path.resize(steps.size());
      const auto& last = steps.back();
      path.back() = last.poses[draw_index(last.log_w, rng)];
      for (std::size_t k = steps.size() - 1; k-- > 0;) {
        const auto& set = steps[k];
        log_w.resize(set.poses.size());
        for (std::size_t i = 0; i < set.poses.size(); ++i)
          log_w[i] = set.log_w[i] + motion.log_density(set.poses[i], path[k + 1], deltas[k + 1]);
        path[k] = set.poses[draw_index(log_w, rng)];
      }
    }
  });
  return paths;
}

}  // namespace texgrid::localize
