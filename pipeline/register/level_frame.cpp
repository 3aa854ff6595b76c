// Floor plane and up-vector levelling (see level_frame.hpp).
#include "pipeline/register/level_frame.hpp"

#include <spdlog/spdlog.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

#include "formats/cloud_ops.hpp"

namespace texgrid::pipeline {
namespace {

struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0.0;  ///< normal · x + offset = 0
  std::vector<std::size_t> inliers;
};

/// The plane through three random points with the most inliers among `active` (seeded, deterministic).
Plane ransac_plane(const std::vector<Eigen::Vector3d>& points, const std::vector<std::size_t>& active, double distance_m,
                   int iterations, std::mt19937_64& rng) {
  Plane best;
  if (active.size() < 3) return best;
  std::uniform_int_distribution<std::size_t> pick(0, active.size() - 1);
  std::size_t best_count = 0;
  for (int it = 0; it < iterations; ++it) {
    const Eigen::Vector3d a = points[active[pick(rng)]], b = points[active[pick(rng)]], c = points[active[pick(rng)]];
    Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() < 1e-9) continue;
    n.normalize();
    const double d = -n.dot(a);
    std::size_t count = 0;
    for (const auto i : active) count += std::abs(n.dot(points[i]) + d) < distance_m ? 1 : 0;
    if (count > best_count) best_count = count, best.normal = n, best.offset = d;
  }
  for (const auto i : active)
    if (std::abs(best.normal.dot(points[i]) + best.offset) < distance_m) best.inliers.push_back(i);
  return best;
}

}  // namespace

Eigen::Vector3d refit_plane_normal(const formats::ColorCloud& cloud, const Eigen::Vector3d& point,
                                   const Eigen::Vector3d& normal, double distance_m, std::size_t* inliers) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> near;
  for (const auto& p : cloud.points) {
    const Eigen::Vector3d q = p.cast<double>();
    if (std::abs(normal.dot(q - point)) < distance_m) near.push_back(q), mean += q;
  }
  if (inliers) *inliers = near.size();
  if (near.size() < 3) return normal;
  mean /= static_cast<double>(near.size());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (const auto& q : near) C += (q - mean) * (q - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C);
  Eigen::Vector3d n = eig.eigenvectors().col(0);
  return n.dot(normal) < 0.0 ? Eigen::Vector3d(-n) : n;
}

Eigen::Vector3d sensor_up_hint(const std::vector<formats::Pose3>& T_world_sensor, const formats::ColorCloud& map,
                               double& consistency) {
  consistency = 0.0;
  if (T_world_sensor.empty()) return Eigen::Vector3d::UnitZ();
  Eigen::Vector3d best = Eigen::Vector3d::UnitZ(), centre = Eigen::Vector3d::Zero();
  for (const auto& T : T_world_sensor) centre += T.translation();
  centre /= static_cast<double>(T_world_sensor.size());
  int up_axis = 2;
  for (const int axis : {2, 1, 0}) {  // ties (one sensor): z first, then y
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& T : T_world_sensor) mean += T.linear().col(axis);
    mean /= static_cast<double>(T_world_sensor.size());
    if (mean.norm() > consistency + 1e-6) consistency = mean.norm(), best = mean.normalized(), up_axis = axis;
  }
  // A scanner's z points up; a camera's optical y points down (x right, y down, z forward).
  if (up_axis == 2) return best;
  if (up_axis == 1) return -best;
  std::size_t below = 0, above = 0;  // x: no convention, most of the map lies below the sensors
  for (const auto& p : map.points) (best.dot(p.cast<double>() - centre) < 0.0 ? below : above) += 1;
  return below >= above ? best : Eigen::Vector3d(-best);
}

LevelFrame find_level_frame(const formats::ColorCloud& map, const std::vector<formats::Pose3>& T_world_sensor,
                            const LevelConfig& config) {
  LevelFrame out;
  const formats::ColorCloud thin = config.voxel_m > 0.0 ? formats::voxel_downsample(map, config.voxel_m) : map;
  double consistency = 0.0;
  const Eigen::Vector3d hint = sensor_up_hint(T_world_sensor, thin, consistency);
  std::vector<Eigen::Vector3d> points;
  points.reserve(thin.size());
  for (const auto& p : thin.points) points.push_back(p.cast<double>());
  std::vector<std::size_t> active(points.size());
  for (std::size_t i = 0; i < active.size(); ++i) active[i] = i;
  std::mt19937_64 rng(config.seed);
  const auto min_inliers = static_cast<std::size_t>(config.min_plane_fraction * static_cast<double>(points.size()));
  // Of the large planes near horizontal (by the hint) and below every sensor, the lowest.
  double lowest = -INFINITY;
  Plane floor;
  for (int k = 0; k < config.max_planes && active.size() >= std::max<std::size_t>(min_inliers, 3); ++k) {
    Plane plane = ransac_plane(points, active, config.plane_distance_m, config.ransac_iterations, rng);
    if (plane.inliers.size() < std::max<std::size_t>(min_inliers, 3)) break;
    if (plane.normal.dot(hint) < 0.0) plane.normal = -plane.normal, plane.offset = -plane.offset;
    double below = INFINITY;  // the least height of a sensor above the plane
    for (const auto& T : T_world_sensor) below = std::min(below, plane.normal.dot(T.translation()) + plane.offset);
    const double tilt = std::acos(std::clamp(plane.normal.dot(hint), -1.0, 1.0));
    spdlog::debug("level: plane {} of {} points, normal ({:.3f}, {:.3f}, {:.3f}), {:.1f} deg from the sensors' up, "
                  "{:.2f} m below the lowest sensor", k, plane.inliers.size(), plane.normal.x(), plane.normal.y(),
                  plane.normal.z(), tilt * 180.0 / M_PI, below);
    const double depth = T_world_sensor.empty() ? 0.0 : below;
    if (tilt < config.max_tilt_rad && (T_world_sensor.empty() || below >= config.min_below_sensors_m) && depth > lowest) {
      lowest = depth;
      floor = plane;
    }
    std::vector<bool> taken(points.size(), false);
    for (const auto i : plane.inliers) taken[i] = true;
    std::erase_if(active, [&](std::size_t i) { return taken[i]; });
  }
  Eigen::Vector3d up = hint;
  Eigen::Vector3d on_floor = Eigen::Vector3d::Zero();
  if (!floor.inliers.empty()) {
    on_floor = -floor.offset * floor.normal;
    up = refit_plane_normal(thin, on_floor, floor.normal, config.plane_distance_m, &out.floor_points);
    out.source = "floor plane";
  } else if (!T_world_sensor.empty()) {
    out.source = "camera up-vector";
  } else {
    out.source = "none";
    return out;
  }
  out.up_world = up;
  out.tilt_rad = std::acos(std::clamp(up.z(), -1.0, 1.0));
  out.T_levelled_world.linear() = Eigen::Quaterniond::FromTwoVectors(up, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  if (out.source == "floor plane") out.T_levelled_world.translation().z() = -(out.T_levelled_world.linear() * on_floor).z();
  return out;
}

}  // namespace texgrid::pipeline
