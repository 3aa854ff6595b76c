#pragma once
// Paths drawn from the smoothing distribution p(x_0:T | z_0:T, u_1:T) of a particle filter's run:
// forward filtering, backward simulation (Godsill, Doucet & West, "Monte Carlo smoothing for
// nonlinear time series", JASA 2004, algorithm 1). The last pose is drawn from the last weighted
// set; going back, step k's particle i is drawn with weight w_k^i p(x_k+1 | x_k^i, u_k+1), so each
// pose of a path is weighed by the observations after it as well as before (the filter's own
// ancestry of one particle collapses onto few early ancestors and never sees the later scans).
#include <cstdint>
#include <span>
#include <vector>

#include "formats/pose.hpp"
#include "localize/core/motion_model.hpp"
#include "localize/core/particle_filter.hpp"

namespace texgrid::localize {

/// `count` paths over `steps` (a filter's history(): the sets as weighted), one pose per step.
/// deltas[k] is the odometry increment the filter moved step k-1's set by to make step k's
/// (deltas[0] unused); deltas.size() must equal steps.size() (else empty). Deterministic for a seed.
std::vector<std::vector<formats::Pose2>> sample_smoothed_paths(std::span<const ParticleFilter::Step> steps,
                                                               std::span<const formats::Pose2> deltas,
                                                               const MotionModel& motion, std::size_t count,
                                                               std::uint64_t seed);

}  // namespace texgrid::localize
