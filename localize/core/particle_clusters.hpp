#pragma once
// The particle set split into clusters, and the filter's pose estimate: the weighted mean of the
// heaviest cluster (as ROS amcl reports it). A split belief's overall mean lies between its
// modes, where no particle is; the heaviest cluster's mean is a pose the belief supports.
#include <span>
#include <vector>

#include "formats/pose.hpp"

namespace texgrid::localize {

struct ParticleClusterConfig {
  double bin_xy = 0.5;                   ///< [m] histogram bin in x and y (KLD-sampling's)
  double bin_yaw = 10.0 * M_PI / 180.0;  ///< [rad] histogram bin in yaw
};

struct ParticleCluster {
  formats::Pose2 mean;     ///< weighted mean (circular in yaw)
  double weight = 0.0;     ///< share of the total weight
  std::size_t count = 0;   ///< particles
};

/// Connected components of the occupied (x, y, yaw) histogram bins (26-neighbourhood, yaw wrapped),
/// heaviest first. Empty for an empty set or zero total weight.
std::vector<ParticleCluster> particle_clusters(std::span<const formats::Pose2> poses, std::span<const double> weights,
                                               const ParticleClusterConfig& config = {});

/// Weighted mean of all poses (circular in yaw).
formats::Pose2 weighted_mean(std::span<const formats::Pose2> poses, std::span<const double> weights);

}  // namespace texgrid::localize
