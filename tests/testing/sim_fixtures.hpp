#pragma once
// A box room world for the simulator tests: inner faces at x = 0.1 / 5.9, y = 0.1 / 3.9, floor at
// z = 0, no ceiling; a glass window in the east wall (y 1..3, z 0.5..2.0); flat white light.
#include <gtest/gtest.h>

#include <string>

#include "sim/world_yaml.hpp"

namespace texgrid::sim::testing {

inline const char* kBoxRoomYaml = R"(name: box
materials:
  wall: {color: [200, 180, 160]}
  floor: {texture: checker, color: [255, 0, 0], color2: [0, 0, 255], scale: 0.5}
  glass: {color: [200, 220, 230], transparent: true, no_return: true}
floor: floor
walls:
  - {from: [0, 0], to: [6, 0], height: 2.5, thickness: 0.2, material: wall}
  - from: [6, 0]
    to: [6, 4]
    height: 2.5
    thickness: 0.2
    material: wall
    openings: [{offset: 1, width: 2, bottom: 0.5, top: 2.0, panel: glass}]
  - {from: [6, 4], to: [0, 4], height: 2.5, thickness: 0.2, material: wall}
  - {from: [0, 4], to: [0, 0], height: 2.5, thickness: 0.2, material: wall}
lighting: {ambient: 1.0}
scanner:
  height: 1.5
  stations: [{position: [2, 2], yaw: 20}]
robot:
  waypoints: [[1, 1], [4.5, 1], [4.5, 3], [1, 3]]
)";

inline World box_room() {
  auto world = parse_world(kBoxRoomYaml, "box.yaml", ".");
  EXPECT_TRUE(world.ok()) << world.error().message;
  return std::move(world).value();
}

}  // namespace texgrid::sim::testing
