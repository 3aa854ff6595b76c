#pragma once
// Scan matching on the sensor model: move each pose uphill on log p(z | pose) by a pattern search
// (coordinate steps in x, y and yaw, halved where no neighbour is better), as the correlative
// scan-matching global localizers refine their candidate poses before weighing them.
#include <span>

#include "formats/pose.hpp"
#include "localize/core/sensor_model.hpp"

namespace texgrid::localize {

struct PoseRefineConfig {
  int iterations = 10;     ///< rounds of the pattern search (each weighs 6 neighbours per pose)
  double step_xy = 0.2;    ///< [m] first step in x and y
  double step_yaw = 0.05;  ///< [rad] first step in yaw
};

/// Refines every pose in place; log_lik[i] is the sensor's log-likelihood of poses[i] on entry
/// (as weigh_particles gives it) and of the refined pose on return. A pose only moves to a
/// neighbour that fits better, so no value decreases. Deterministic; `threads` as weigh_particles.
void refine_poses(const SensorModel& sensor, const Observation& z, std::span<formats::Pose2> poses,
                  std::span<double> log_lik, const PoseRefineConfig& config, int threads = 0);

}  // namespace texgrid::localize
