#pragma once
// How concentrated a weighted particle set is around a pose: the reference-free convergence
// measure (no ground truth needed).
#include <span>

#include "formats/pose.hpp"

namespace texgrid::localize {

struct ParticleSpread {
  double xy = 0.0;                ///< [m] sqrt of the weighted mean squared distance to the centre
  double yaw = 0.0;               ///< [rad] circular standard deviation sqrt(-2 ln R) of the headings
  double weight_near = 0.0;       ///< weight within `radius` and `heading` of the centre
};

/// Spread of poses (weights normalized or not) around `center`; a particle counts as near when it
/// is within `radius` [m] and `heading` [rad] of it. Empty sets and zero weights give all zeros.
ParticleSpread particle_spread(std::span<const formats::Pose2> poses, std::span<const double> weights,
                               const formats::Pose2& center, double radius, double heading);

}  // namespace texgrid::localize
