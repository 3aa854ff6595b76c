#include "localize/eval/disagreement.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "localize/core/localization_run.hpp"

namespace texgrid::localize {

std::vector<PoseDisagreement> xy_disagreement(const formats::Trajectory& estimate,
                                              const formats::Trajectory& reference, const EvalConfig& config) {
  formats::Trajectory ref = reference;
  std::stable_sort(ref.begin(), ref.end(), [](const auto& a, const auto& b) { return a.t < b.t; });
  std::vector<PoseDisagreement> out;
  for (const auto& p : estimate) {
    const auto r = pose_at(ref, p.t, config.max_dt);
    if (!r) continue;
    const auto e = formats::to_pose2(p.pose);
    out.push_back({p.t, std::hypot(e.x - r->x, e.y - r->y)});
  }
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.t < b.t; });
  return out;
}

Result<std::vector<DisagreementStats>> sweep_disagreement(const std::vector<SweepRun>& runs, const std::string& sensor,
                                                          const std::string& reference, const EvalConfig& config) {
  std::map<int, std::pair<std::vector<const SweepRun*>, std::vector<const SweepRun*>>> by_count;
  for (const auto& run : runs) {
    if (run.sensor == sensor) by_count[run.particles].first.push_back(&run);
    if (run.sensor == reference) by_count[run.particles].second.push_back(&run);
  }
  std::vector<DisagreementStats> out;
  for (const auto& [particles, group] : by_count) {
    const auto& [ours, theirs] = group;
    if (ours.empty() || theirs.empty()) continue;
    DisagreementStats s;
    s.particles = particles;
    double sum = 0.0, sum_sq = 0.0;
    for (const SweepRun* a : ours) {
      for (const SweepRun* b : theirs) {
        const auto d = xy_disagreement(a->trajectory, b->trajectory, config);
        if (d.empty())
          return StageFailed(fmt::format("disagreement: {} (seed {}) and {} (seed {}) at {} particles share no timestamp",
                                         sensor, a->seed, reference, b->seed, particles));
        ++s.pairs;
        for (const auto& p : d) {
          sum += p.xy, sum_sq += p.xy * p.xy;
          s.max_xy = std::max(s.max_xy, p.xy);
        }
        s.poses += d.size();
      }
    }
    s.mean_xy = sum / double(s.poses);
    s.stddev_xy = std::sqrt(std::max(0.0, sum_sq / double(s.poses) - s.mean_xy * s.mean_xy));
    out.push_back(s);
  }
  if (out.empty())
    return StageFailed(fmt::format("disagreement: no particle count has runs of both {} and {}", sensor, reference));
  return out;
}

}  // namespace texgrid::localize
