#pragma once
// What the floor tests score a floor map against: the simulated world, its ray-cast scene, the
// ground-truth scan set `texgrid simulate` wrote for it and the preset's scanner
// (floor_mesh_lab_truth.hpp's true_floor_plan takes them).
#include <filesystem>
#include <string>

#include "formats/scan_set.hpp"
#include "formats/status.hpp"
#include "render/triangle_scene.hpp"
#include "sim/simulate.hpp"
#include "sim/world_mesh.hpp"
#include "sim/world_yaml.hpp"

namespace texgrid::testing {

struct TruthScene {
  sim::World world;
  render::TriangleScene scene;
  formats::ScanSet scans;  ///< SIM_DIR/scans_groundtruth.yaml: the stations simulate scanned
  sim::SimConfig preset;
};

/// The world of `world_yaml`, its scene, SIM_DIR's ground-truth scans and the preset's config.
inline Result<TruthScene> load_truth_scene(const std::filesystem::path& world_yaml, const std::filesystem::path& sim_dir,
                                           const std::string& preset) {
  auto world = sim::load_world(world_yaml);
  if (!world) return world.error();
  auto scene = render::TriangleScene::build(sim::build_world_mesh(*world), world->materials);
  if (!scene) return scene.error();
  auto scans = formats::read_scan_set(sim_dir / "scans_groundtruth.yaml");
  if (!scans) return scans.error();
  auto config = sim::preset_config(preset);
  if (!config) return config.error();
  return TruthScene{std::move(*world), std::move(*scene), std::move(*scans), std::move(*config)};
}

}  // namespace texgrid::testing
