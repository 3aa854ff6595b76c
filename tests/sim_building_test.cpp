// The building world: three storeys on slabs with a lift shaft through them, each storey's
// stations and robot loop on its own floor; bad storeys give errors naming file, line and field.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "render/triangle_scene.hpp"
#include "sim/world_mesh.hpp"
#include "sim/world_yaml.hpp"

namespace texgrid::sim {
namespace {

const std::filesystem::path kBuilding = std::filesystem::path(TEXGRID_SAMPLE_DATA) / "worlds" / "building.yaml";

std::string text_of(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return pos == std::string::npos ? text : text.replace(pos, from.size(), to);
}

/// Distance to the first surface along a ray, or NaN.
float first_hit(const render::TriangleScene& scene, const Eigen::Vector3f& from, const Eigen::Vector3f& direction) {
  const std::vector<render::Ray> rays = {render::Ray{from, direction, 0.0f, 50.0f}};
  const auto hits = scene.cast(rays, {.pass_transparent = false, .coherent = false, .laser = false});
  return hits[0].valid() ? hits[0].distance : std::nanf("");
}

float hit_below(const render::TriangleScene& scene, const Eigen::Vector3f& from) {
  return from.z() - first_hit(scene, from, -Eigen::Vector3f::UnitZ());
}

TEST(BuildingWorld, ThreeStoreysOnSlabsWithAShaft) {
  auto world = load_world(kBuilding);
  ASSERT_TRUE(world.ok()) << world.error().message;
  ASSERT_EQ(world->storeys.size(), 3u);
  EXPECT_GE(world->stations.size(), 60u);
  ASSERT_EQ(world->slabs.size(), 4u);  // three floors and the roof
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_NEAR(world->storeys[k].elevation_m, 3.2 * k, 1e-9);
    EXPECT_GE(world->storeys[k].waypoints.size(), 4u);
    std::size_t on_storey = 0;
    for (const auto& s : world->stations) on_storey += s.storey == k && s.floor_z_m == world->storeys[k].elevation_m;
    EXPECT_GE(on_storey, 20u) << "storey " << k;
  }
  auto scene = render::TriangleScene::build(build_world_mesh(*world), world->materials);
  ASSERT_TRUE(scene) << scene.error().message;
  // In a room of storey 1, the floor is its slab; down the lift shaft, the ground floor.
  EXPECT_NEAR(hit_below(*scene, {3.0f, 3.0f, 5.0f}), 3.2f, 1e-4f);
  EXPECT_NEAR(hit_below(*scene, {12.0f, 9.0f, 8.0f}), 0.0f, 1e-4f);
  // Each storey has its own partitions: east from x = 4 in the south rooms, the ground floor's
  // stands at x = 8, storey 1's at x = 12, and storey 2 is open up to the outer wall at x = 24.
  const Eigen::Vector3f east = Eigen::Vector3f::UnitX();
  EXPECT_NEAR(first_hit(*scene, {4.0f, 4.5f, 1.5f}, east), 3.94f, 1e-3f);
  EXPECT_NEAR(first_hit(*scene, {4.0f, 4.5f, 4.7f}, east), 7.94f, 1e-3f);
  EXPECT_NEAR(first_hit(*scene, {4.0f, 4.5f, 7.9f}, east), 19.94f, 1e-3f);
  EXPECT_NEAR(hit_below(*scene, {8.0f, 3.0f, 6.0f}), 3.2f, 1e-4f);  // above the ground floor's partition
}

TEST(BuildingWorld, BadStoreysNameFileLineAndField) {
  const std::string text = text_of(kBuilding);
  const auto error_of = [](const std::string& yaml) {
    auto world = parse_world(yaml, "bad.yaml", kBuilding.parent_path());
    EXPECT_FALSE(world.ok());
    return world.ok() ? std::string() : world.error().message;
  };
  std::string e = error_of(replaced(text, "elevation: 3.2", "elevation: 1.0"));
  EXPECT_NE(e.find("bad.yaml: line"), std::string::npos) << e;
  EXPECT_NE(e.find("storeys[1].elevation"), std::string::npos) << e;
  e = error_of(replaced(text, "{min: [11.06, 8.06], max: [12.94, 9.94]}", "{min: [11.06, 8.06], max: [10, 9.94]}"));
  EXPECT_NE(e.find("storeys[1].slab_holes[0]"), std::string::npos) << e;
  e = error_of(replaced(text, "[[2.0, 7.0], [15.5, 7.0]", "[[2.0, 7.0], [15.5, 3.0]"));
  EXPECT_NE(e.find("storeys[1].robot.waypoints"), std::string::npos) << e;
  e = error_of(replaced(text, "slab_thickness: 0.2", "slab_thickness: 0"));
  EXPECT_NE(e.find("slab_thickness"), std::string::npos) << e;
}

}  // namespace
}  // namespace texgrid::sim
