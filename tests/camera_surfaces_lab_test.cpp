// Surfaces inside voxels on the simulated lab, whose true surfaces are known: the voxel map drawn
// with each voxel's fitted plane (VoxelSceneInput::fitted_surfaces) lies closer to the world's
// mesh than drawn with cube faces, on the floor, on the walls and along the floor-wall line.
// Map: all 9 stations at 0.6 deg (camera_sim_test's), simulator seeds 12 and 13; views: robot
// camera poses (19 cm, the paper's webcam) every 0.5 m along the lab's loop, looking ahead and 60
// degrees to either side. The fit's settings (3 points, normals pooled over the 26 neighbours,
// 0.15 voxel overlap) were chosen on seed 11 (docs/experiments.md); these seeds were not looked at.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <stdexcept>
#include <cmath>
#include <iostream>

#include "localize/camera/camera_sensor_model.hpp"
#include "pipeline/grid/textured_grid.hpp"
#include "render/voxel_render.hpp"
#include "sim/scanner_sim.hpp"
#include "sim/world_mesh.hpp"
#include "sim/world_yaml.hpp"

namespace texgrid {
namespace {

/// Per surface class: the voxel render's hit in front of the mesh's, along the mesh's normal.
struct DepthError {
  double sum = 0, abs_sum = 0;
  std::size_t n = 0;
  double mean_abs() const { return n ? abs_sum / double(n) : 0.0; }
  double mean() const { return n ? sum / double(n) : 0.0; }
};
enum Class { kFloor = 0, kWall = 1, kFloorWallLine = 2 };
using Errors = std::array<DepthError, 3>;

struct Lab {
  render::TriangleScene mesh;
  pipeline::FrozenGrid grid;
  std::vector<formats::Pose3> views;  ///< camera poses
};

Lab build_lab(std::uint64_t seed) {
  auto world = sim::load_world(std::string(TEXGRID_SAMPLE_DATA) + "/worlds/lab.yaml");
  if (!world) throw std::runtime_error(world.error().message);
  auto mesh = render::TriangleScene::build(sim::build_world_mesh(*world), world->materials);
  if (!mesh) throw std::runtime_error(mesh.error().message);
  auto grid = pipeline::make_textured_grid(pipeline::Backend::kOpenVdb, pipeline::GridConfig{});
  sim::ScannerConfig scanner;
  scanner.angular_step_deg = 0.6;
  for (std::size_t i = 0; i < world->stations.size(); ++i) {
    const auto& s = world->stations[i];
    formats::Pose3 T = formats::Pose3::Identity();
    T.translation() = Eigen::Vector3d(s.position.x(), s.position.y(), s.height_m);
    T.linear() = Eigen::AngleAxisd(s.yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    grid->insert_scan(sim::simulate_scan(*mesh, world->lighting, T, scanner, seed, i), T);
  }
  Lab lab{std::move(*mesh), grid->freeze(), {}};
  const formats::CameraConfig camera;
  const auto& w = world->waypoints;
  for (std::size_t i = 0; i < w.size(); ++i) {  // the loop, back to the first waypoint
    const Eigen::Vector2d a = w[i], b = w[(i + 1) % w.size()];
    const double yaw = std::atan2(b.y() - a.y(), b.x() - a.x());
    for (double t = 0; t < (b - a).norm(); t += 0.5) {
      const Eigen::Vector2d p = a + t * (b - a).normalized();
      for (const double turn : {0.0, M_PI / 3, -M_PI / 3})
        lab.views.push_back(formats::to_pose3({p.x(), p.y(), yaw + turn}) * camera.T_base_camera());
    }
  }
  return lab;
}

/// Whether a floor point lies within 10 cm of a wall (a horizontal probe 2 cm up meets the mesh).
bool near_wall(const render::TriangleScene& mesh, const Eigen::Vector3f& p) {
  std::vector<render::Ray> probes;
  const Eigen::Vector3f directions[] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
  for (const Eigen::Vector3f& d : directions) probes.push_back({p + Eigen::Vector3f(0, 0, 0.02f), d, 0.0f, 0.10f});
  const auto hits = mesh.cast(probes, {.pass_transparent = true});
  return std::any_of(hits.begin(), hits.end(), [](const render::Hit& h) { return h.valid(); });
}

Errors depth_errors(const Lab& lab, const render::VoxelScene& scene, std::size_t& hits_counted) {
  const render::Pinhole cam = render::Pinhole::from_camera(formats::CameraConfig{}).scaled(80, 60);
  Errors out;
  hits_counted = 0;
  for (const formats::Pose3& T : lab.views) {
    std::vector<render::Ray> rays;
    const Eigen::Matrix3f R = T.linear().cast<float>();
    for (int r = 0; r < cam.height; ++r)
      for (int c = 0; c < cam.width; ++c) {
        const Eigen::Vector3f d(float((c + 0.5 - cam.cx) / cam.fx), float((r + 0.5 - cam.cy) / cam.fy), 1.0f);
        rays.push_back({T.translation().cast<float>(), (R * d).normalized(), 0.0f, 30.0f});
      }
    const auto truth = lab.mesh.cast(rays, {.pass_transparent = true, .coherent = true});
    const auto hits = scene.triangles().cast(rays, {.pass_transparent = false, .coherent = true});
    for (std::size_t i = 0; i < rays.size(); ++i) {
      if (!truth[i].valid() || !hits[i].valid() || scene.sample(hits[i], rays[i].direction).cls == render::PixelClass::kMissingOccupancy)
        continue;
      const double along = double(truth[i].distance) - double(hits[i].distance);
      if (std::abs(along) > 0.5) continue;  // another surface (an object the map lacks)
      const double e = along * std::abs(double(truth[i].normal.dot(rays[i].direction)));
      const Eigen::Vector3f& n = truth[i].normal;
      const Eigen::Vector3f& p = truth[i].position;
      std::vector<Class> classes;
      if (n.z() > 0.9f && p.z() < 0.05f) {
        classes.push_back(kFloor);
        if (near_wall(lab.mesh, p)) classes.push_back(kFloorWallLine);
      } else if (std::abs(n.z()) < 0.1f) {
        classes.push_back(kWall);
        if (p.z() < 0.10f) classes.push_back(kFloorWallLine);
      }
      for (const Class k : classes) out[k].sum += e, out[k].abs_sum += std::abs(e), ++out[k].n;
      ++hits_counted;
    }
  }
  return out;
}

void compare_on_seed(std::uint64_t seed) {
  SCOPED_TRACE("simulator seed " + std::to_string(seed));
  const Lab lab = build_lab(seed);
  const render::VoxelSceneInput cube = localize::scene_input(lab.grid);  // the camera model's default faces
  ASSERT_FALSE(cube.fitted_surfaces);
  render::VoxelSceneInput own_faces = cube, fitted = cube;
  own_faces.surface_depth_voxels = own_faces.double_layer_depth_voxels = 0.0;
  fitted.fitted_surfaces = true;
  const std::pair<const char*, const render::VoxelSceneInput*> variants[] = {
      {"cube faces (voxels' own)", &own_faces}, {"cube faces (default depths)", &cube}, {"fitted surfaces", &fitted}};
  std::vector<Errors> errors;
  std::vector<std::size_t> counted;
  for (const auto& [name, input] : variants) {
    const auto scene = render::VoxelScene::build(*input).value();
    std::size_t n = 0;
    errors.push_back(depth_errors(lab, scene, n));
    counted.push_back(n);
    std::cout << "seed " << seed << ", " << name << " (" << scene.stats().fitted_surfaces << " fitted voxels, " << n << " pixels): mean abs (mean) depth error [cm]";
    const char* names[] = {"floor", "walls", "floor-wall line"};
    for (int k = 0; k < 3; ++k)
      std::cout << " " << names[k] << " " << 100 * errors.back()[k].mean_abs() << " (" << 100 * errors.back()[k].mean() << ", n "
                << errors.back()[k].n << ")";
    std::cout << "\n";
  }
  for (int k = 0; k < 3; ++k) {  // floor, walls, floor-wall line
    ASSERT_GT(errors[2][k].n, 10000u) << k;
    EXPECT_LT(errors[2][k].mean_abs(), 0.3 * errors[1][k].mean_abs()) << "class " << k;
    EXPECT_LT(errors[2][k].mean_abs(), 0.3 * errors[0][k].mean_abs()) << "class " << k;
  }
  EXPECT_LT(errors[2][kFloor].mean_abs(), 0.006);
  EXPECT_LT(errors[2][kWall].mean_abs(), 0.008);
  EXPECT_LT(errors[2][kFloorWallLine].mean_abs(), 0.02);
  EXPECT_GT(double(counted[2]), 0.97 * double(counted[1]));  // the planes leave no more of the view uncovered
}

TEST(CameraSurfacesLab, FittedSurfacesLieCloserToTheTruthThanCubeFaces) {
  for (const std::uint64_t seed : {12, 13}) compare_on_seed(seed);
}

}  // namespace
}  // namespace texgrid
