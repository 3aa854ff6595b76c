#pragma once
// How many start draws per particle the camera's first image weighs in a tracking run
// (CameraModelConfig::tracking_candidates, ParticleFilter::weigh_start), by where the motion
// model's spreads come from.
#include <cstddef>

namespace texgrid::localize {

/// 10 when the motion spreads were calibrated to the robot (`calibrate-motion`'s motion.yaml, or
/// given by hand), else 1: under the default spreads, several times wider than a robot's odometry
/// errors, the start's precision is gone within a few updates (chosen on the lab's tuning seed 1;
/// docs/experiments.md, "The best lineage's start"). `localize --start-candidates` overrides it.
constexpr std::size_t camera_start_candidates(bool calibrated_motion) { return calibrated_motion ? 10 : 1; }

}  // namespace texgrid::localize
