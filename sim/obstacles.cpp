#include "sim/obstacles.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "sim/wall_pieces.hpp"

namespace texgrid::sim {
namespace {
constexpr double kRobotHeightM = 0.3;  // anything starting higher than this does not block the robot

// Distance from `p` to the segment a-b.
double point_segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// Whether the segment a-b meets the axis-aligned box |x| <= h (slab clipping).
bool segment_meets_box(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& h) {
  double t0 = 0.0, t1 = 1.0;
  const Eigen::Vector2d d = b - a;
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0.0) {
      if (std::abs(a[k]) > h[k]) return false;
      continue;
    }
    double lo = (-h[k] - a[k]) / d[k], hi = (h[k] - a[k]) / d[k];
    if (lo > hi) std::swap(lo, hi);
    t0 = std::max(t0, lo);
    t1 = std::min(t1, hi);
    if (t0 > t1) return false;
  }
  return true;
}

// Exact distance from the segment a-b to the rectangle (0 where they meet): apart, the nearest pair
// is an end of the segment against the rectangle or a corner of the rectangle against the segment.
double segment_distance(const Footprint& f, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const double c = std::cos(f.yaw_rad), s = std::sin(f.yaw_rad);
  const auto local = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2d d = p - f.center;
    return Eigen::Vector2d(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  };
  const Eigen::Vector2d la = local(a), lb = local(b), h = f.half_size;
  if (segment_meets_box(la, lb, h)) return 0.0;
  const auto to_box = [&](const Eigen::Vector2d& p) { return (p.cwiseAbs() - h).cwiseMax(0.0).norm(); };
  double best = std::min(to_box(la), to_box(lb));
  for (const double sx : {-1.0, 1.0})
    for (const double sy : {-1.0, 1.0})
      best = std::min(best, point_segment_distance({sx * h.x(), sy * h.y()}, la, lb));
  return best;
}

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
  // Of the obstacles the segment passes too close to, the one it reaches first: the distance from a
  // point moving along the segment to a convex rectangle is convex in the point's position, so the
  // prefix a-p that first comes within radius_m is found by bisection on the prefix's distance.
  std::optional<Footprint> first;
  double first_t = 2.0;
  for (const Footprint& f : obstacles) {
    if (segment_distance(f, a, b) >= radius_m) continue;
    double lo = 0.0, hi = 1.0;  // the prefix to hi comes within radius_m; to lo (if lo > 0) does not
    if (distance_to(f, a) >= radius_m)
      for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        (segment_distance(f, a, a + mid * (b - a)) < radius_m ? hi : lo) = mid;
      }
    else
      hi = 0.0;
    if (hi < first_t) {
      first_t = hi;
      first = f;
    }
  }
  return first;
}

}  // namespace texgrid::sim
