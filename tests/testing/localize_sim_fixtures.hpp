#pragma once
// Simulated robot runs for the localization targets: a sample world (lab, hallway)
// driven by the simulator (sim/robot_sim: laser, noisy odometry, ground truth), and the floor map
// the floor stage would make from perfect scans: the world mesh cut by horizontal planes through
// the floor stage's obstacle band (0.05..0.5 m), surfaces the laser passes through (glass
// without stops_laser) left out, free = reachable from the run's start, the rest unknown.
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "testing/data_paths.hpp"
#include "formats/grid2d.hpp"
#include "formats/robot_log.hpp"
#include "localize/core/motion_model.hpp"
#include "render/triangle_scene.hpp"
#include "sim/robot_sim.hpp"
#include "sim/world_mesh.hpp"
#include "sim/world_yaml.hpp"

namespace texgrid::localize::sim_fixtures {

struct SimRun {
  sim::World world;
  formats::Grid2D map;
  formats::RobotLog log;  ///< scans with odometry poses, ground truth per scan
  formats::Pose2 start() const { return formats::to_pose2(log.groundtruth.front().pose); }
};

/// Marks the cells along segment a-b occupied (steps of a quarter cell: no gaps).
inline void mark_segment(formats::Grid2D& g, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const int n = std::max(1, int(std::ceil((b - a).norm() / (0.25 * g.resolution))));
  for (int i = 0; i <= n; ++i) {
    const Eigen::Vector2i c = g.world_to_cell(a + (b - a) * (double(i) / n));
    if (g.in_bounds(c.x(), c.y())) g.at(c.x(), c.y()) = formats::Cell::kOccupied;
  }
}

/// Where the triangle crosses the plane z = h, as a segment (false when it does not).
inline bool slice_triangle(const Eigen::Vector3f (&p)[3], double h, Eigen::Vector2d& a, Eigen::Vector2d& b) {
  Eigen::Vector2d hits[3];
  int count = 0;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d u = p[k].cast<double>(), v = p[(k + 1) % 3].cast<double>();
    if ((u.z() - h) * (v.z() - h) >= 0.0 || count == 2) continue;
    const double s = (h - u.z()) / (v.z() - u.z());
    hits[count++] = (u + s * (v - u)).head<2>();
  }
  if (count < 2) return false;
  a = hits[0], b = hits[1];
  return true;
}

/// Occupied where a surface the laser stops at crosses the band; free where reachable (4-connected)
/// from `start` without crossing one; unknown elsewhere.
inline formats::Grid2D floor_map(const sim::World& world, const render::TriangleMesh& mesh,
                                 const Eigen::Vector2d& start, double resolution = 0.05) {
  const Eigen::Vector4d bounds = sim::floor_bounds(world);
  formats::Grid2D g;
  g.resolution = resolution;
  g.origin = bounds.head<2>() - Eigen::Vector2d(1.0, 1.0);
  g.width = int(std::ceil((bounds[2] - bounds[0] + 2.0) / resolution));
  g.height = int(std::ceil((bounds[3] - bounds[1] + 2.0) / resolution));
  g.cells.assign(std::size_t(g.width) * g.height, formats::Cell::kUnknown);
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    const auto& m = world.materials[mesh.material_ids[t]];
    if (m.transparent && !m.stops_laser) continue;
    const Eigen::Vector3f p[3] = {mesh.vertices[mesh.triangles[t][0]], mesh.vertices[mesh.triangles[t][1]],
                                  mesh.vertices[mesh.triangles[t][2]]};
    for (double h = 0.0501; h <= 0.5; h += 0.05) {
      Eigen::Vector2d a, b;
      if (slice_triangle(p, h, a, b)) mark_segment(g, a, b);
    }
  }
  const Eigen::Vector2i s = g.world_to_cell(start);
  if (!g.in_bounds(s.x(), s.y()) || g.at(s.x(), s.y()) != formats::Cell::kUnknown)
    throw std::logic_error("floor_map: the start is not in free space");
  std::vector<Eigen::Vector2i> stack{s};
  g.at(s.x(), s.y()) = formats::Cell::kFree;
  while (!stack.empty()) {
    const Eigen::Vector2i c = stack.back();
    stack.pop_back();
    for (const Eigen::Vector2i& d : {Eigen::Vector2i(1, 0), Eigen::Vector2i(-1, 0), Eigen::Vector2i(0, 1), Eigen::Vector2i(0, -1)}) {
      const Eigen::Vector2i n = c + d;
      if (!g.in_bounds(n.x(), n.y()) || g.at(n.x(), n.y()) != formats::Cell::kUnknown) continue;
      g.at(n.x(), n.y()) = formats::Cell::kFree;
      stack.push_back(n);
    }
  }
  return g;
}

/// The motion model calibrated for the simulated robot: sim::MotionNoise's along- and
/// cross-track noise (0.06, 0.03 m/m) plus about 20%; the turn terms keep the wide defaults.
inline EliazarParrConfig robot_motion() {
  EliazarParrConfig c;
  c.sigma_dd = 0.07;
  c.sigma_cd = 0.035;
  return c;
}

/// The world `name` (sample_data/worlds/NAME.yaml) driven for `frames` scans (0: the whole loop).
/// Camera images are rendered at 8 x 6 pixels: the laser tests do not use them.
inline SimRun simulate_run(const std::string& name, int frames, std::uint64_t seed) {
  auto world = sim::load_world(texgrid::testing::sample_data("worlds/" + name + ".yaml").string());
  if (!world.ok()) throw std::runtime_error(world.error().message);
  const render::TriangleMesh mesh = sim::build_world_mesh(*world);
  auto scene = render::TriangleScene::build(mesh, world->materials);
  if (!scene.ok()) throw std::runtime_error(scene.error().message);
  sim::RobotConfig robot;
  robot.max_frames = frames;
  robot.camera.width = 8, robot.camera.height = 6;
  SimRun run{*world, {}, sim::simulate_robot(*scene, world->lighting, world->waypoints, robot, seed).log};
  run.map = floor_map(*world, mesh, world->waypoints.front());
  return run;
}

}  // namespace texgrid::localize::sim_fixtures
