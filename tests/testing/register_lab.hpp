#pragma once
// The simulated lab (sample_data/worlds/lab.yaml) scanned in memory from its stations, the way
// `texgrid simulate` does, with true poses and initial poses perturbed by a seeded hand-placement
// error: shared by the registration tests (--preset small) and bench (--preset full).
#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "testing/data_paths.hpp"
#include "formats/pose.hpp"
#include "pipeline/register/registration.hpp"
#include "render/triangle_scene.hpp"
#include "sim/simulate.hpp"
#include "sim/world_mesh.hpp"
#include "sim/world_yaml.hpp"

namespace texgrid::test {

/// The error of an initial pose: uniform within +- these.
struct PoseNoise {
  double xy_m = 0.3, z_m = 0.05, yaw_deg = 5.0, tilt_deg = 1.0;
};

struct Lab {
  std::vector<pipeline::ScanInput> scans;  ///< scan 0 starts at its true pose (the anchor)
  std::vector<formats::Pose3> truth;
};

/// `preset`: "small" (3 stations at 0.6 deg) or "full" (all 9 at 0.06 deg), as `texgrid simulate`.
inline Lab simulated_lab(const std::string& preset, const PoseNoise& noise, std::uint64_t seed) {
  auto world = sim::load_world(texgrid::testing::sample_data("worlds/lab.yaml").string());
  auto config = sim::preset_config(preset);
  if (!world || !config) throw std::runtime_error("cannot load the lab world or preset " + preset);
  auto scene = render::TriangleScene::build(sim::build_world_mesh(*world), world->materials);
  if (!scene) throw std::runtime_error(scene.error().message);
  const std::size_t n = config->max_stations > 0 ? std::min<std::size_t>(config->max_stations, world->stations.size())
                                                 : world->stations.size();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double deg = M_PI / 180.0;
  Lab lab;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& st = world->stations[i];
    formats::Pose3 T = formats::Pose3::Identity();
    T.translation() = Eigen::Vector3d(st.position.x(), st.position.y(), st.height_m);
    T.linear() = Eigen::AngleAxisd(st.yaw_deg * deg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    formats::Pose3 init = T;
    init.translation() += Eigen::Vector3d(noise.xy_m * u(rng), noise.xy_m * u(rng), noise.z_m * u(rng));
    const double yaw = noise.yaw_deg * deg * u(rng), pitch = noise.tilt_deg * deg * u(rng),
                 roll = noise.tilt_deg * deg * u(rng);
    init.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                        .toRotationMatrix() *
                    T.linear();
    lab.truth.push_back(T);
    lab.scans.push_back({"scan_" + std::to_string(i),
                         sim::simulate_scan(*scene, world->lighting, T, config->scanner, seed, i), i == 0 ? T : init});
  }
  return lab;
}

}  // namespace texgrid::test
