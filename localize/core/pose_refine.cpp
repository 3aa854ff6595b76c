#include "localize/core/pose_refine.hpp"

#include <vector>

#include "localize/core/particle_filter.hpp"

namespace texgrid::localize {

void refine_poses(const SensorModel& sensor, const Observation& z, std::span<formats::Pose2> poses,
                  std::span<double> log_lik, const PoseRefineConfig& config, int threads) {
  constexpr std::size_t kNeighbours = 6;
  const std::size_t n = poses.size();
  std::vector<double> scale(n, 1.0);  // per pose: its current step, as a fraction of the first
  std::vector<formats::Pose2> trial(n * kNeighbours);
  std::vector<double> trial_ll(trial.size());
  for (int round = 0; round < config.iterations; ++round) {
    for (std::size_t i = 0; i < n; ++i) {
      const auto& p = poses[i];
      const double dxy = config.step_xy * scale[i], dyaw = config.step_yaw * scale[i];
      formats::Pose2* t = &trial[i * kNeighbours];
      t[0] = {p.x + dxy, p.y, p.yaw}, t[1] = {p.x - dxy, p.y, p.yaw};
      t[2] = {p.x, p.y + dxy, p.yaw}, t[3] = {p.x, p.y - dxy, p.yaw};
      t[4] = {p.x, p.y, formats::wrap_angle(p.yaw + dyaw)}, t[5] = {p.x, p.y, formats::wrap_angle(p.yaw - dyaw)};
    }
    weigh_particles(sensor, z, trial, trial_ll, threads);
    for (std::size_t i = 0; i < n; ++i) {
      std::size_t best = kNeighbours;
      double best_ll = log_lik[i];
      for (std::size_t k = 0; k < kNeighbours; ++k) {
        if (trial_ll[i * kNeighbours + k] > best_ll) best = k, best_ll = trial_ll[i * kNeighbours + k];
      }
      if (best == kNeighbours) {
        scale[i] *= 0.5;
      } else {
        poses[i] = trial[i * kNeighbours + best];
        log_lik[i] = best_ll;
      }
    }
  }
}

}  // namespace texgrid::localize
