// World files: the shipped worlds load, and bad files give errors naming file, line and field.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>
#include <string>

#include "sim/obstacles.hpp"
#include "sim/world_mesh.hpp"
#include "testing/sim_fixtures.hpp"

namespace texgrid::sim {
namespace {

std::string error_of(const std::string& yaml) {
  auto world = parse_world(yaml, "bad.yaml", ".");
  EXPECT_FALSE(world.ok());
  return world.ok() ? std::string() : world.error().message;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return text.replace(pos, from.size(), to);
}

TEST(WorldYaml, ShippedWorldsLoad) {
  for (const char* name : {"lab.yaml", "hallway.yaml", "hallway_changed.yaml"}) {
    auto world = load_world(std::filesystem::path(TEXGRID_SAMPLE_DATA) / "worlds" / name);
    ASSERT_TRUE(world.ok()) << world.error().message;
    EXPECT_GE(world->stations.size(), 9u) << name;
    EXPECT_GE(world->waypoints.size(), 4u) << name;
    EXPECT_GT(build_world_mesh(*world).num_triangles(), 200u) << name;
    // A floor-boundary localizer needs floor and walls of different hue.
    const auto floor = world->materials[world->material(world->floor_material)].texture.color_a;
    const auto wall = world->materials[world->material("wall")].texture.color_a;
    EXPECT_GT((floor - wall).norm(), 0.3f) << name;
    EXPECT_GT(floor.z() - floor.x(), 0.0f) << name << ": floor bluish or greenish";
    EXPECT_GT(wall.x() - wall.z(), 0.0f) << name << ": walls warm";
  }
}

TEST(WorldYaml, BoxRoomParses) {
  const World w = testing::box_room();
  ASSERT_EQ(w.walls.size(), 4u);
  ASSERT_EQ(w.walls[1].openings.size(), 1u);
  EXPECT_EQ(*w.walls[1].openings[0].panel, "glass");
  EXPECT_TRUE(w.materials[w.material("glass")].transparent);
  EXPECT_EQ(w.stations[0].yaw_deg, 20.0);
}

TEST(WorldYaml, MissingFieldNamesLineAndField) {
  const std::string msg = error_of(replaced(testing::kBoxRoomYaml, "    to: [6, 4]\n", ""));
  EXPECT_NE(msg.find("bad.yaml: line 9: walls[1].to: missing"), std::string::npos) << msg;
}

TEST(WorldYaml, UnknownMaterial) {
  const std::string msg = error_of(replaced(testing::kBoxRoomYaml, "panel: glass", "panel: brick"));
  EXPECT_NE(msg.find("line 14: walls[1].openings[0].panel: unknown material 'brick'"), std::string::npos) << msg;
}

TEST(WorldYaml, BadNumberAndBadTexture) {
  std::string msg = error_of(replaced(testing::kBoxRoomYaml, "thickness: 0.2\n", "thickness: thick\n"));
  EXPECT_NE(msg.find("line 12: walls[1].thickness: expected a number"), std::string::npos) << msg;
  msg = error_of(replaced(testing::kBoxRoomYaml, "texture: checker", "texture: plaid"));
  EXPECT_NE(msg.find("line 4: materials.floor.texture: expected solid, checker"), std::string::npos) << msg;
  msg = error_of(replaced(testing::kBoxRoomYaml, "from: [0, 0], to: [6, 0]", "from: [0, 0, 1], to: [6, 0]"));
  EXPECT_NE(msg.find("line 8: walls[0].from: expected a list of 2 numbers"), std::string::npos) << msg;
}

TEST(WorldYaml, SyntaxErrorNamesLine) {
  const std::string msg = error_of(replaced(testing::kBoxRoomYaml, "lighting: {ambient: 1.0}", "lighting: {ambient: [1"));
  EXPECT_NE(msg.find("bad.yaml: line"), std::string::npos) << msg;
}

TEST(WorldYaml, RobotPathThroughAWallIsRejected) {
  const std::string msg = error_of(replaced(testing::kBoxRoomYaml, "[4.5, 1], [4.5, 3]", "[7, 1], [4.5, 3]"));
  EXPECT_NE(msg.find("robot.waypoints[0]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("wall 1"), std::string::npos) << msg;
  // Waypoints closer than the robot radius to a wall are rejected too.
  const std::string near = error_of(replaced(testing::kBoxRoomYaml, "[[1, 1],", "[[0.2, 1],"));
  EXPECT_NE(near.find("robot.waypoints["), std::string::npos) << near;
}

TEST(WorldYaml, MissingFileAndMissingImage) {
  auto world = load_world("/nonexistent/world.yaml");
  ASSERT_FALSE(world.ok());
  EXPECT_NE(world.error().message.find("/nonexistent/world.yaml"), std::string::npos);
  const std::string msg = error_of(replaced(testing::kBoxRoomYaml, "wall: {color: [200, 180, 160]}",
                                            "wall: {texture: image, image: nope.png}"));
  EXPECT_NE(msg.find("materials.wall.image: cannot read image"), std::string::npos) << msg;
}

TEST(Obstacles, DoorwaysAreOpenWindowsAreNot) {
  World w = testing::box_room();
  w.walls[0].openings.push_back({2.0, 1.0, 0.0, 2.1, std::nullopt});  // open doorway in the south wall
  const auto obstacles = obstacle_footprints(w);
  EXPECT_FALSE(first_collision(obstacles, {2.5, 1.0}, {2.5, -1.0}, 0.17).has_value()) << "through the doorway";
  EXPECT_TRUE(first_collision(obstacles, {5.0, 2.0}, {7.0, 2.0}, 0.17).has_value()) << "under the window";
  EXPECT_TRUE(first_collision(obstacles, {1.0, 1.0}, {1.0, -1.0}, 0.17).has_value()) << "through the solid wall";
}

TEST(Obstacles, FirstCollisionIsExactAndFirstAlongTheSegment) {
  const std::vector<Footprint> boxes = {{{4.0, 0.0}, {0.5, 0.25}, 0.3, "far"},
                                        {{2.0, 0.0}, {0.2, 0.6}, -0.7, "near"},
                                        {{3.0, 2.0}, {0.3, 0.3}, 0.0, "beside"}};
  // Against the distance of points every 0.1 mm along random segments.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 6.0);
  int hits = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Vector2d a(u(rng), u(rng) * 0.5), b(u(rng), u(rng) * 0.5);
    const double r = 0.05 + 0.3 * (trial % 4);
    const int steps = std::max(1, int(std::ceil((b - a).norm() / 1e-4)));
    std::optional<std::string> sampled;
    for (int i = 0; i <= steps && !sampled; ++i)
      for (const Footprint& f : boxes)
        if (distance_to(f, a + (b - a) * (double(i) / steps)) < r) {
          sampled = f.what;
          break;
        }
    const auto exact = first_collision(boxes, a, b, r);
    ASSERT_EQ(exact.has_value(), sampled.has_value()) << "trial " << trial;
    if (exact) {
      EXPECT_EQ(exact->what, *sampled) << "trial " << trial;
    }
    hits += exact.has_value();
  }
  EXPECT_GT(hits, 50);
  EXPECT_LT(hits, 280);
  // A waypoint 100 km away (CI's fuzz input: sampled every 1 cm, this took > 10 s) is found exactly.
  const auto far = first_collision(boxes, {0.0, 0.0}, {1e5, 0.0}, 0.17);
  ASSERT_TRUE(far.has_value());
  EXPECT_EQ(far->what, "near");
  EXPECT_FALSE(first_collision(boxes, {0.0, 10.0}, {1e5, 10.0}, 0.17).has_value());
}

}  // namespace
}  // namespace texgrid::sim
