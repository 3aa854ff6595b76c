#pragma once
// The world's obstacles on the floor plane, for keeping the robot's path clear of them.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "sim/world.hpp"

namespace texgrid::sim {

/// An oriented rectangle on the floor plane.
struct Footprint {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  Eigen::Vector2d half_size = Eigen::Vector2d::Zero();  ///< along the rectangle's own axes [m]
  double yaw_rad = 0.0;
  std::string what;  ///< "wall 3", "furniture 2": for messages
};

/// Walls (minus doorways open down to the floor) and every piece of furniture.
std::vector<Footprint> obstacle_footprints(const World& world);

/// Distance from `p` to the rectangle (0 inside) [m].
double distance_to(const Footprint& footprint, const Eigen::Vector2d& p);

/// The obstacle closer than `radius_m` to the segment a-b that the segment reaches first going from a,
/// if any (exact distances: any length of segment costs the same).
std::optional<Footprint> first_collision(const std::vector<Footprint>& obstacles, const Eigen::Vector2d& a,
                                         const Eigen::Vector2d& b, double radius_m);

}  // namespace texgrid::sim
