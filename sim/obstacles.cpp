#include "sim/obstacles.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "sim/wall_pieces.hpp"

namespace texgrid::sim {
namespace {
constexpr double kRobotHeightM = 0.3;  // anything starting higher than this does not block the robot
}  // namespace

std::vector<Footprint> obstacle_footprints(const World& world) {
  std::vector<Footprint> out;
  for (std::size_t w = 0; w < world.walls.size(); ++w) {
    const Wall& wall = world.walls[w];
    const Eigen::Vector2d d = wall.to - wall.from;
    const double yaw = std::atan2(d.y(), d.x());
    const Eigen::Vector2d dir = d.normalized();
    for (const WallPiece& piece : wall_pieces(wall)) {
      if (piece.bottom_m > kRobotHeightM) continue;  // above a doorway or a window: the robot passes below
      const double mid = 0.5 * (piece.begin_m + piece.end_m);
      out.push_back({wall.from + mid * dir, {0.5 * (piece.end_m - piece.begin_m), 0.5 * wall.thickness_m}, yaw,
                     fmt::format("wall {}", w)});
    }
  }
  for (std::size_t i = 0; i < world.furniture.size(); ++i) {
    const Furniture& f = world.furniture[i];
    out.push_back({f.center, {0.5 * f.size.x(), 0.5 * f.size.y()}, f.yaw_deg * M_PI / 180.0,
                   fmt::format("furniture {}", i)});
  }
  return out;
}

double distance_to(const Footprint& f, const Eigen::Vector2d& p) {
  const double c = std::cos(f.yaw_rad), s = std::sin(f.yaw_rad);
  const Eigen::Vector2d d = p - f.center;
  const Eigen::Vector2d local(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  const Eigen::Vector2d outside = (local.cwiseAbs() - f.half_size).cwiseMax(0.0);
  return outside.norm();
}

std::optional<Footprint> first_collision(const std::vector<Footprint>& obstacles, const Eigen::Vector2d& a,
                                         const Eigen::Vector2d& b, double radius_m) {
  const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.01)));
  for (int i = 0; i <= steps; ++i) {
    const Eigen::Vector2d p = a + (b - a) * (double(i) / steps);
    for (const Footprint& f : obstacles)
      if (distance_to(f, p) < radius_m) return f;
  }
  return std::nullopt;
}

}  // namespace texgrid::sim
